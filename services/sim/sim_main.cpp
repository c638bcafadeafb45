// orcamesh_sim: the physical world of the mesh (thin shell over orcamesh::world).
//
// Steps the world of a scenario in real time (or at --rate-factor times real time) and gives
// each drone only what its own sensors would give:
//   writes rt/<drone>/camera/image        sensor_msgs/Image (mono8, 640x360)   30 Hz  sensor
//          rt/<drone>/camera/camera_info  sensor_msgs/CameraInfo (latched: 1st frame, then 1 Hz) status
//          rt/<drone>/odometry            nav_msgs/Odometry (on-board estimate) 60 Hz sensor
//          rt/world/mocap                 orcamesh_msgs/MocapFrame (truth)     100 Hz control
//   reads  rt/<drone>/cmd_velocity        geometry_msgs/TwistStamped                  control
// A non-cooperative drone (scenario `cooperative: false`) runs no avoidance: its operator flies
// it directly, so for it the sim reads rt/<drone>/preferred_velocity in place of cmd_velocity.
// A drone whose cmd_velocity misses its deadline (--cmd-deadline, default the scenario's
// dynamics.command_timeout_s) hovers at once; the world also hovers a vehicle whose newest
// command is older than command_timeout_s in its own time.
//
// Time: every published stamp is epoch + world time, where epoch is the wall clock when the
// world starts to run (after every endpoint exists, so set-up time is not in the stamps); with
// --rate-factor 1 the stamps are wall time. When the machine is too busy and the world falls
// more than 0.25 s behind (a slip: it does not try to catch up), the epoch moves forward by the
// time lost, so stamps stay the wall time of the measurement and a reader's age (reception -
// stamp) stays the true latency. Commands are mapped back with the current epoch, so services
// that stamp their output with their input's stamp work at any rate factor (a command computed
// before a slip is older by the slip, as it is).
//
// Threads: the physics thread steps the world, samples odometry and mocap and renders each
// camera's frame at its tick (optionally SCHED_FIFO, --rt-priority); a sensor thread does every
// DDS write of them, so that DDS never holds the world's clock. It sends each sensor's newest
// sample (older unwritten ones are dropped and counted, as a sensor driver drops what it could
// not send); stamps are the measurement times.
//
// --scenario is a plain scenario file; trial K of an experiment is flown from the file
// `orcamesh_experiments EXPERIMENT --write-trial K --out FILE` writes (trial::trial_scenario():
// its seed, start offsets and pilot speeds, and the pipeline: section the drone services read
// through drone::load_drone_setup; the world passes over that section).
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/wire/image.hpp"
#include "orcamesh/wire/world.hpp"
#include "orcamesh/world/pacing.hpp"
#include "orcamesh/world/world.hpp"

namespace mesh = orcamesh::mesh;
namespace world = orcamesh::world;
namespace wire = orcamesh::wire;

namespace {

// SCHED_FIFO at `priority` for the calling thread; a message (not an error) when refused.
void make_realtime(int priority, const char* what) {
  if (priority <= 0) return;
  if (const std::string why = mesh::make_thread_realtime(priority); !why.empty()) {
    std::fprintf(stderr, "orcamesh_sim: --rt-priority %d not applied to the %s thread (%s): it stays time-shared\n",
                 priority, what, why.c_str());
  }
}

using ImageT = sensor_msgs::msg::ImagePubSubType;
using InfoT = sensor_msgs::msg::CameraInfoPubSubType;
using OdomT = nav_msgs::msg::OdometryPubSubType;
using MocapT = orcamesh_msgs::msg::MocapFramePubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;

struct Command {
  double stamp_s = 0.0;
  world::Vec3 v{0.0, 0.0, 0.0};
};


}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "orcamesh_sim: the simulated physical world (quadrotors, cameras with AprilTags, odometry, motion capture)\n"
      "Per drone <d> of the scenario it writes rt/<d>/camera/image (30 Hz, sensor), rt/<d>/camera/camera_info "
      "(status: latched, with the first frame and then once a second), rt/<d>/odometry (60 Hz, sensor) and reads rt/<d>/cmd_velocity (control, deadline => hover); "
      "it writes rt/world/mocap (100 Hz, control). A drone with 'cooperative: false' in the scenario is flown "
      "directly by its pilot: for it rt/<d>/preferred_velocity is read instead of cmd_velocity. The participant is "
      "always in namespace 'world'."};
  std::string scenario_path;
  double rate_factor = 1.0;
  double duration_s = -1.0;
  double cmd_deadline_s = -1.0;
  app.add_option("--scenario", scenario_path,
                 "scenario YAML file (see deploy/scenarios/; trial K of an experiment: orcamesh_experiments EXP "
                 "--write-trial K --out FILE)")
      ->required();
  app.add_option("--rate-factor", rate_factor, "simulated seconds per wall second (1 = real time)")
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--duration", duration_s, "stop after this simulated time, s (default: the scenario's; 0: run until "
                                           "SIGINT/SIGTERM)");
  app.add_option("--cmd-deadline", cmd_deadline_s, "cmd_velocity deadline, s (>= 0.1; default: the scenario's "
                                                   "dynamics.command_timeout_s)");
  int nice_value = 0;
  app.add_option("--nice", nice_value,
                 "scheduling priority of the whole simulator, -20..19 (default 0). The simulator stands in for "
                 "physics and sensors, which never wait for a CPU: world.yaml gives it -5 so that on a busy machine "
                 "the services under test, not the world, are the ones that wait. Needs CAP_SYS_NICE for < 0; "
                 "without it the simulator says so and runs at 0")
      ->check(CLI::Range(-20, 19));
  int rt_priority = 0;
  app.add_option("--rt-priority", rt_priority,
                 "real-time priority (SCHED_FIFO, 1..98) of the physics thread and, one below it (at least 1), the "
                 "sensor thread (every DDS write of the world's sensors); 0 (default) leaves them time-shared. They sleep between ticks and use a few percent of "
                 "a core, so the world keeps its clock however busy the services under test are (ignored above rate "
                 "factor 1, where the world is busy by design). Set after the DDS "
                 "participant exists, so Fast DDS's own threads stay time-shared. Needs CAP_SYS_NICE; without it "
                 "the simulator says so and runs time-shared")
      ->check(CLI::Range(0, 98));
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  if (rt_priority > 0 && rate_factor > 1.0) {
    // Faster than real time the world is busy by design: at real-time priority it would take a
    // core from the services it is testing.
    std::fprintf(stderr, "orcamesh_sim: --rt-priority ignored at --rate-factor %.2f > 1: time-shared\n", rate_factor);
    rt_priority = 0;
  }
  // Before any thread exists (DDS threads inherit it; on Linux the nice value is per thread).
  if (nice_value != 0 && ::setpriority(PRIO_PROCESS, 0, nice_value) != 0) {
    std::fprintf(stderr, "orcamesh_sim: --nice %d not applied (%s): running at the default priority\n", nice_value,
                 std::strerror(errno));
  }

  try {
    auto& stop = mesh::ShutdownSignal::install();
    world::World w(world::load_scenario_file(scenario_path));
    const world::Scenario& sc = w.scenario();
    if (duration_s < 0.0) duration_s = sc.duration_s;
    if (cmd_deadline_s < 0.0) cmd_deadline_s = std::max(0.1, sc.dynamics.command_timeout_s);
    if (cmd_deadline_s < 0.1) throw std::invalid_argument("--cmd-deadline: must be >= 0.1 s (writers offer 0.1 s)");

    mesh::MeshConfig cfg = mesh_options.resolve();
    cfg.drone = std::string(mesh::topics::world);
    mesh::Participant participant(cfg, "sim");

    const std::size_t n = w.size();
    std::vector<mesh::Writer<ImageT>> image_writers;
    std::vector<mesh::Writer<InfoT>> info_writers;
    std::vector<mesh::Writer<OdomT>> odom_writers;
    // LIFETIME: the command slots and hover flags are written from the readers' DDS threads, so
    // they (and the epoch) are declared BEFORE the readers (destroyed after them) and the readers are closed
    // explicitly after the loop. (They used to be declared after the readers: at the end of a
    // run they were freed while cmd_velocity samples still arrived, a handler locked a freed
    // mutex and hung, the reader's close waited for that handler, and the process hung after
    // its loop, where SIGTERM is no longer looked at.)
    std::vector<std::unique_ptr<mesh::Latest<Command>>> commands;
    std::vector<std::unique_ptr<std::atomic<bool>>> hover_now;
    std::atomic<double> epoch_s{mesh::wall_now_s()};  // set again when the world starts; moved on slips
    std::vector<mesh::Reader<TwistT>> cmd_readers;
    std::vector<sensor_msgs::msg::CameraInfo> infos;
    std::vector<sensor_msgs::msg::Image> images(n);

    for (std::size_t i = 0; i < n; ++i) {
      const std::string& d = w.name(i);
      image_writers.push_back(participant.make_writer<ImageT>(mesh::topics::camera_image, mesh::QosKind::sensor, {}, {}, d));
      info_writers.push_back(participant.make_writer<InfoT>(mesh::topics::camera_info, mesh::QosKind::status, {}, {}, d));
      odom_writers.push_back(participant.make_writer<OdomT>(mesh::topics::odometry, mesh::QosKind::sensor, {}, {}, d));
      commands.push_back(std::make_unique<mesh::Latest<Command>>());
      hover_now.push_back(std::make_unique<std::atomic<bool>>(false));
      infos.push_back(wire::encode_camera_info(w.camera_intrinsics(), 0.0, d));  // stamped per write
      mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
      mesh::Latest<Command>* slot = commands.back().get();
      std::atomic<bool>* hover = hover_now.back().get();
      h.on_sample = [slot, &epoch_s](const geometry_msgs::msg::TwistStamped& t, const mesh::SampleMeta&) {
        Command c;
        c.stamp_s = mesh::to_seconds(t.header().stamp()) - epoch_s.load();
        c.v = world::Vec3(t.twist().linear().x(), t.twist().linear().y(), t.twist().linear().z());
        slot->put(c);
      };
      h.events.on_deadline_missed = [hover](const mesh::DeadlineMissed&) { hover->store(true); };
      mesh::EndpointOptions opt;
      opt.deadline_s = cmd_deadline_s;
      const std::string_view cmd_topic =
          sc.drones[i].cooperative ? mesh::topics::cmd_velocity : mesh::topics::preferred_velocity;
      cmd_readers.push_back(participant.make_reader<TwistT>(cmd_topic, mesh::QosKind::control, std::move(h), opt, d));
    }
    auto mocap_writer = participant.make_writer<MocapT>(mesh::topics::mocap, mesh::QosKind::control, {}, {},
                                                        mesh::topics::world);
    orcamesh_msgs::msg::MocapFrame mocap_msg;
    std::vector<std::string> body_names;
    for (std::size_t i = 0; i < n; ++i) body_names.push_back(w.name(i));

    std::fprintf(stderr, "orcamesh_sim: %zu drones from %s (seed %llu), rate factor %.2f, %s\n", n,
                 scenario_path.c_str(), static_cast<unsigned long long>(sc.seed), rate_factor, duration_s > 0.0 ? ("duration " + std::to_string(duration_s) + " s").c_str()
                                                : "until stopped");

    make_realtime(rt_priority, "physics");  // this thread from here on; every DDS thread exists already
    using clock = std::chrono::steady_clock;
    const double h = 1.0 / sc.physics_rate_hz;
    auto steady_s = [] { return std::chrono::duration<double>(clock::now().time_since_epoch()).count(); };
    world::Pacer pacer({rate_factor, 0.25, h}, steady_s(), w.time());
    epoch_s.store(mesh::wall_now_s() - w.time());
    std::uint64_t deadline_hovers = 0;
    std::vector<double> command_ages_s;  // cooperative drones' cmd_velocity, at the step that applies it
    std::vector<double> frame_lateness_s, camera_render_s;  // per camera tick: physics behind schedule; render the due
    std::size_t collisions_reported = 0;

    // The sensor thread does every DDS write of the world's sensors (images, camera_info,
    // odometry, mocap) while the physics thread only steps, samples and renders. A DDS write can
    // wait for a writer's lock that a time-shared Fast DDS thread holds (discovery of a late
    // joiner, acknowledgements), and writing 8 images of 230 KB takes milliseconds, tens of them
    // on a busy machine; on the physics thread either held the world's clock. Like a sensor's
    // driver, the thread sends each sensor's newest sample: one not yet written when that
    // sensor's next sample is ready is dropped (counted per kind in the final line). The
    // samples keep the stamps of their measurement, so a late write shows as latency.
    // camera_info is latched (status QoS: reliable, transient local) and static, so it goes with
    // a camera's first frame and then once a second (every camera.rate_hz frames), with that
    // frame's stamp, rather than as a reliable sample with every image.
    struct Outgoing {
      double stamp_s = 0.0;
      std::function<void()> write;
    };
    // Each sensor has `depth` slots used in turn: its newest `depth` samples wait, an older one
    // is dropped. Images and odometry: 100 ms of them (3 and 6), so a stall of the sensor thread
    // up to that long delays samples (their stamps stay) but loses none; mocap: 32, so the
    // truth the logger records survives 320 ms whole; camera_info: its own slot per camera, so a
    // dropped frame does not take the second's camera_info with it. (On the 2-core VM here the
    // machine itself stops for 5-130 ms tens of times in 10 s, and single DDS writes were seen
    // to take 15-50 ms. With one slot per image and two per odometry, a host-per-drone flight
    // lost 11 % of both.)
    constexpr std::size_t kImageDepth = 3, kOdometryDepth = 6, kMocapDepth = 32;
    std::vector<world::SlotRing> image_ring(n), odom_ring(n);
    for (std::size_t i = 0; i < n; ++i) {
      image_ring[i] = {i * kImageDepth, kImageDepth};
      odom_ring[i] = {n * kImageDepth + i * kOdometryDepth, kOdometryDepth};
    }
    const std::size_t images_end = n * kImageDepth, odom_end = images_end + n * kOdometryDepth;
    world::SlotRing mocap_ring{odom_end, kMocapDepth};
    const std::size_t info_slot = odom_end + kMocapDepth;  // + drone index
    mesh::LatestPerSlot<Outgoing> outbox(info_slot + n);
    std::vector<std::uint64_t> frames_taken(n, 0);  // physics thread: frame index per camera
    std::vector<double> camera_write_late_s;  // per written frame: wall time after its write - stamp
    const auto info_every = static_cast<std::uint64_t>(std::max(1.0, std::round(sc.camera.rate_hz)));
    std::thread sensor_thread([&] {
      if (rt_priority > 0) make_realtime(std::max(1, rt_priority - 1), "sensor");
      for (;;) {
        std::vector<std::pair<std::size_t, Outgoing>> due = outbox.wait_take_all(std::chrono::milliseconds(100));
        if (due.empty()) {
          if (outbox.closed()) return;
          continue;
        }
        std::stable_sort(due.begin(), due.end(),
                         [](const auto& x, const auto& y) { return x.second.stamp_s < y.second.stamp_s; });
        for (const auto& [slot, out] : due) {
          out.write();
          if (slot < images_end && camera_write_late_s.size() < 100000) camera_write_late_s.push_back(mesh::wall_now_s() - out.stamp_s);
        }
      }
    });
    auto send_frame = [&](std::size_t i, double stamp_s, cv::Mat image) {
      outbox.put(image_ring[i].take(), {stamp_s, [&, i, stamp_s, image] {
                   wire::encode_image(image, stamp_s, w.name(i), images[i]);  // reuses the message's buffer
                   image_writers[i].write(images[i]);
                 }});
      if (frames_taken[i]++ % info_every == 0) {  // by frame index: on the 1 s grid
        // The same stamp sorts it right after its image.
        outbox.put(info_slot + i, {stamp_s, [&, i, stamp_s] {
                     infos[i].header().stamp(mesh::from_seconds(stamp_s));
                     info_writers[i].write(infos[i]);
                   }});
      }
    };
    // Joined on every way out of this scope (the writers, messages and vectors it uses outlive it),
    // and explicitly after the loop, before the final line reads camera_write_late_s.
    auto join_sensor = [&] {
      outbox.close();
      if (sensor_thread.joinable()) sensor_thread.join();
    };
    struct OnExit {
      std::function<void()> f;
      ~OnExit() { f(); }
    } sensor_joined{join_sensor};
    while (!stop.requested() && (duration_s <= 0.0 || w.time() + 0.5 * h < duration_s)) {
      // Real-time pacing (world::Pacer): wait for the next step, or note a slip and go on.
      const world::Pacer::Next next = pacer.next(steady_s(), w.time());
      if (!next.step) {
        std::this_thread::sleep_until(
            clock::time_point(std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(next.wake_s))));
        continue;
      }
      if (next.slipped_s > 0.0) {  // fell behind (machine too busy): not caught up
        if (pacer.slips() <= 10) {  // when and how much: a slip at start-up is not one in flight
          std::fprintf(stderr, "orcamesh_sim: slip %llu at t=%.3f s: %.3f s behind, not caught up\n",
                       static_cast<unsigned long long>(pacer.slips()), w.time(), next.slipped_s);
        }
        epoch_s.store(epoch_s.load() + next.slipped_s);  // where the stamps would be without the slip
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (std::optional<Command> c = commands[i]->try_take()) {
          // Control-path latency as the vehicle sees it: the command takes effect at this step,
          // and its stamp is the image's (the avoidance copies the estimator's, the estimator the
          // detection's), so age = image capture -> actuation, in world time, no observer involved.
          if (sc.drones[i].cooperative && command_ages_s.size() < 1000000) command_ages_s.push_back(w.time() - c->stamp_s);
          w.set_command(i, c->stamp_s, c->v);  // a refused one is counted by the world
        }
        if (hover_now[i]->exchange(false)) {
          w.set_command(i, w.time(), world::Vec3::Zero());
          ++deadline_hovers;
        }
      }
      const world::StepReport r = w.step(h);
      const double epoch = epoch_s.load();
      const double stamp = epoch + w.time();
      if (r.odometry_ticks > 0) {
        for (std::size_t i = 0; i < n; ++i) {
          const double odom_stamp = epoch + w.odometry(i).stamp_s;
          outbox.put(odom_ring[i].take(), {odom_stamp, [&, i, m = wire::encode_odometry(w.odometry(i), w.name(i), odom_stamp, sc.odometry,
                                                                        w.truth()[i].omega_body_radps)] {
                                       odom_writers[i].write(m);
                                     }});
        }
      }
      if (r.mocap_ticks > 0) {
        const world::MocapFrame& m = w.mocap();
        mocap_msg = wire::encode_mocap(m, body_names, "sim", epoch);
        outbox.put(mocap_ring.take(),
                   {epoch + m.stamp_s, [&, msg = mocap_msg] { mocap_writer.write(msg); }});
      }
      if (r.camera_ticks > 0) {
        // Lateness of these frames against the schedule (wall now minus their stamp): how far
        // the physics itself runs behind, before any rendering or DDS.
        if (frame_lateness_s.size() < 100000) frame_lateness_s.push_back(mesh::wall_now_s() - stamp);
        const auto tick0 = clock::now();
        for (std::size_t i = 0; i < n; ++i) {
          if (!w.camera_due(i)) continue;
          cv::Mat image;
          w.render_camera(i, image);
          send_frame(i, stamp, std::move(image));
        }
        if (camera_render_s.size() < 100000) camera_render_s.push_back(std::chrono::duration<double>(clock::now() - tick0).count());
      }
      for (; collisions_reported < w.collisions().size(); ++collisions_reported) {
        const world::CollisionEvent& e = w.collisions()[collisions_reported];
        std::fprintf(stderr, "orcamesh_sim: COLLISION %s-%s at t=%.3f s\n", w.name(e.a).c_str(), w.name(e.b).c_str(),
                     e.start_s);
      }
    }
    // Past the loop SIGTERM is no longer looked at, so teardown gets a bound of its own: a
    // stall of DDS teardown (whatever its cause) ends the process with code 3 and a message
    // instead of a silent hang until the launcher's SIGKILL. The result is printed first.
    std::thread([] {
      std::this_thread::sleep_for(std::chrono::seconds(10));
      std::fprintf(stderr, "orcamesh_sim: teardown stalled for 10 s; exiting with code 3\n");
      std::_Exit(3);
    }).detach();
    join_sensor();  // writes what it holds (each sensor's newest sample), then ends
    for (const world::CollisionEvent& e : w.collisions()) {
      std::printf("collision %s %s start_s=%.3f end_s=%.3f max_depth_m=%.3f\n", w.name(e.a).c_str(),
                  w.name(e.b).c_str(), e.start_s, e.end_s, e.max_depth_m);
    }
    auto pct_ms = [](std::vector<double> v, double q) {
      if (v.empty()) return -1.0;
      const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
      std::nth_element(v.begin(), v.begin() + k, v.end());
      return 1e3 * v[static_cast<std::size_t>(k)];
    };
    std::printf("sim_time_s=%.3f collisions=%zu slips=%llu rejected_commands=%llu deadline_hovers=%llu "
                "commands_applied=%zu cmd_age_median_ms=%.1f cmd_age_p99_ms=%.1f frame_late_median_ms=%.1f "
                "frame_late_p99_ms=%.1f camera_render_median_ms=%.1f camera_render_p99_ms=%.1f "
                "camera_write_late_median_ms=%.1f camera_write_late_p99_ms=%.1f camera_frames_dropped=%zu odometry_dropped=%zu mocap_dropped=%zu\n",
                w.time(), w.collisions().size(), static_cast<unsigned long long>(pacer.slips()),
                static_cast<unsigned long long>(w.rejected_commands()), static_cast<unsigned long long>(deadline_hovers),
                command_ages_s.size(), pct_ms(command_ages_s, 0.5), pct_ms(command_ages_s, 0.99),
                pct_ms(frame_lateness_s, 0.5), pct_ms(frame_lateness_s, 0.99), pct_ms(camera_render_s, 0.5),
                pct_ms(camera_render_s, 0.99), pct_ms(camera_write_late_s, 0.5), pct_ms(camera_write_late_s, 0.99),
                outbox.overwritten(0, images_end), outbox.overwritten(images_end, odom_end),
                outbox.overwritten(odom_end, odom_end + kMocapDepth));
    std::fflush(stdout);  // the result is on record even if DDS teardown were to stall
    // Stop deliveries (each Reader's destructor waits for a handler in progress) while the
    // slots they write still exist; the slots die after the readers.
    cmd_readers.clear();
    for (auto& c : commands) c->close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orcamesh_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
