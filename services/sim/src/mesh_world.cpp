#include "orcamesh/sim/mesh_world.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "orcamesh/wire/image.hpp"
#include "orcamesh/wire/twist.hpp"
#include "orcamesh/wire/world.hpp"
#include "orcamesh/world/pacing.hpp"

namespace orcamesh::sim {

namespace {

using ImageT = sensor_msgs::msg::ImagePubSubType;
using InfoT = sensor_msgs::msg::CameraInfoPubSubType;
using OdomT = nav_msgs::msg::OdometryPubSubType;
using MocapT = orcamesh_msgs::msg::MocapFramePubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;
using clock = std::chrono::steady_clock;

// SCHED_FIFO at `priority` for the calling thread; a message (not an error) when refused.
void make_realtime(int priority, const char* what) {
  if (priority <= 0) return;
  if (const std::string why = mesh::make_thread_realtime(priority); !why.empty()) {
    spdlog::warn("orcamesh_sim: --rt-priority {} not applied to the {} thread ({}): it stays time-shared", priority,
                 what, why);
  }
}

double steady_s() { return std::chrono::duration<double>(clock::now().time_since_epoch()).count(); }

struct Command {
  double stamp_s = 0.0;  // world time
  world::Vec3 v{0.0, 0.0, 0.0};
  double yaw_rate_radps = 0.0;  // twist.angular.z (the avoidance's active yaw; 0 without it)
};

// A sample for the sensor thread: its stamp (the write order) and the write itself.
struct Outgoing {
  double stamp_s = 0.0;
  std::function<void()> write;
};

}  // namespace

struct MeshWorld::Impl {
  Impl(world::World& world_, MeshWorldOptions opt)
      : w(world_), options(opt), layout(world_.size(), world_.rig().size()), outbox(layout.size()) {}

  world::World& w;
  MeshWorldOptions options;
  std::vector<mesh::Writer<ImageT>> image_writers;
  std::vector<mesh::Writer<InfoT>> info_writers;
  std::vector<mesh::Writer<OdomT>> odom_writers;
  mesh::Writer<MocapT> mocap_writer;
  // LIFETIME: the command slots and hover flags are written from the readers' DDS threads, so
  // they (and the epoch) are declared BEFORE the readers (destroyed after them), and ~MeshWorld
  // closes the readers first. (Freed while cmd_velocity samples still arrived, a handler locked
  // a freed mutex and hung, the reader's close waited for it, and the process hung after its
  // loop, where SIGTERM is no longer looked at.)
  std::vector<std::unique_ptr<mesh::Latest<Command>>> commands;
  std::vector<std::unique_ptr<std::atomic<bool>>> hover_now;
  std::atomic<double> epoch_s{mesh::wall_now_s()};  // set again when the world starts; moved on slips
  std::atomic<double> world_time_s{0.0};              // w.time() after the newest step
  std::vector<mesh::Reader<TwistT>> cmd_readers;
  std::vector<sensor_msgs::msg::CameraInfo> infos;
  std::vector<sensor_msgs::msg::Image> images;
  std::vector<std::string> body_names;

  world::OutboxLayout layout;
  std::vector<world::SlotRing> image_ring, odom_ring;
  world::SlotRing mocap_ring;
  mesh::LatestPerSlot<Outgoing> outbox;
  std::vector<std::uint64_t> frames_taken;  // physics thread: frame index per camera stream
  std::vector<std::uint64_t> info_every;    // per rig camera: camera_info once per this many frames (1 s)
  std::thread sensor_thread;
  world::SimReport report;

  void sensor_loop();
  // Camera stream k = drone * rig size + camera (the writers, messages, rings and counts below).
  void send_frame(std::size_t k, double stamp_s, cv::Mat image);
  void apply_commands();
  void send_samples(const world::StepReport& r);
  void join_sensor() {
    outbox.close();
    if (sensor_thread.joinable()) sensor_thread.join();
  }
};

MeshWorld::MeshWorld(world::World& w, mesh::Participant& participant, MeshWorldOptions options)
    : impl_(std::make_unique<Impl>(w, options)) {
  if (!(options.cmd_deadline_s >= 0.1)) throw std::invalid_argument("--cmd-deadline: must be >= 0.1 s (writers offer 0.1 s)");
  Impl& m = *impl_;
  const world::Scenario& sc = w.scenario();
  const std::size_t n = w.size();
  const std::vector<world::RigCamera>& rig = w.rig();
  m.images.resize(n * rig.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& d = w.name(i);
    for (std::size_t c = 0; c < rig.size(); ++c) {
      const std::string image_topic = mesh::topics::rig_camera_image(c, rig[c].name);
      const std::string info_topic = mesh::topics::rig_camera_info(c, rig[c].name);
      m.image_writers.push_back(participant.make_writer<ImageT>(image_topic, mesh::QosKind::sensor, {}, {}, d));
      m.info_writers.push_back(participant.make_writer<InfoT>(info_topic, mesh::QosKind::status, {}, {}, d));
      m.infos.push_back(wire::encode_camera_info(w.camera_intrinsics(c), 0.0, d));  // stamped per write
      m.image_ring.push_back(m.layout.image_ring(i * rig.size() + c));
    }
    m.odom_writers.push_back(participant.make_writer<OdomT>(mesh::topics::odometry, mesh::QosKind::sensor, {}, {}, d));
    m.commands.push_back(std::make_unique<mesh::Latest<Command>>());
    m.hover_now.push_back(std::make_unique<std::atomic<bool>>(false));
    mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
    mesh::Latest<Command>* slot = m.commands.back().get();
    std::atomic<bool>* hover = m.hover_now.back().get();
    std::atomic<double>* epoch_s = &m.epoch_s;
    h.on_sample = [slot, epoch_s](const geometry_msgs::msg::TwistStamped& t, const mesh::SampleMeta&) {
      // validate (below) refused what either decode refuses: both hold a value here.
      const auto v = wire::decode_velocity(t);
      const auto yaw_rate = wire::decode_yaw_rate(t);
      if (!v || !yaw_rate) return;
      Command c;
      c.stamp_s = v->stamp_s - epoch_s->load();
      c.v = v->v_world_mps;
      c.yaw_rate_radps = *yaw_rate;
      slot->put(c);
    };
    h.events.on_deadline_missed = [hover](const mesh::DeadlineMissed&) { hover->store(true); };
    // World::set_command's rule (a command further ahead than the vehicle's timeout comes from
    // another clock) at reception, on the world's stamp clock: a command stamped ahead never
    // displaces a genuine one from the latest-only slot. Counted by the reader.
    std::atomic<double>* world_time_s = &m.world_time_s;
    // A command that is not a velocity and a yaw rate (angular.x/y set, a non-finite value) is
    // refused and counted by the reader as well, never applied in part.
    auto stamp_ok = mesh::stamp_guard<geometry_msgs::msg::TwistStamped>(
        sc.dynamics.command_timeout_s, std::numeric_limits<double>::infinity(),
        [epoch_s, world_time_s] { return epoch_s->load() + world_time_s->load(); });
    h.validate = [stamp_ok](const geometry_msgs::msg::TwistStamped& t) -> std::optional<std::string> {
      if (auto why = stamp_ok(t)) return why;  // a malformed stamp too: decode_velocity's one refusal
      if (const auto r = wire::decode_yaw_rate(t); !r) return r.reason();
      return std::nullopt;
    };
    mesh::EndpointOptions opt;
    opt.deadline_s = options.cmd_deadline_s;
    const std::string_view cmd_topic =
        sc.drones[i].cooperative ? mesh::topics::cmd_velocity : mesh::topics::preferred_velocity;
    m.cmd_readers.push_back(participant.make_reader<TwistT>(cmd_topic, mesh::QosKind::control, std::move(h), opt, d));
    m.body_names.push_back(d);
    m.odom_ring.push_back(m.layout.odometry_ring(i));
  }
  m.mocap_writer = participant.make_writer<MocapT>(mesh::topics::mocap, mesh::QosKind::control, {}, {}, mesh::topics::world);
  m.mocap_ring = m.layout.mocap_ring();
  m.frames_taken.assign(n * rig.size(), 0);
  for (const world::RigCamera& c : rig) {
    m.info_every.push_back(static_cast<std::uint64_t>(std::max(1.0, std::round(c.rate_hz))));
  }
}

MeshWorld::~MeshWorld() {
  if (!impl_) return;
  impl_->join_sensor();
  // Stop deliveries (each Reader's destructor waits for a handler in progress) while the slots
  // they write still exist; the slots die after the readers.
  impl_->cmd_readers.clear();
  for (auto& c : impl_->commands) c->close();
}

void MeshWorld::Impl::sensor_loop() {
  if (options.rt_priority > 0) make_realtime(std::max(1, options.rt_priority - 1), "sensor");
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
      if (slot < layout.images_end()) report.camera_write_late_s.add(mesh::wall_now_s() - out.stamp_s);
    }
  }
}

void MeshWorld::Impl::send_frame(std::size_t k, double stamp_s, cv::Mat image) {
  const std::size_t i = k / w.rig().size();
  outbox.put(image_ring[k].take(), {stamp_s, [this, i, k, stamp_s, image] {
               wire::encode_image(image, stamp_s, w.name(i), images[k]);  // reuses the message's buffer
               image_writers[k].write(images[k]);
             }});
  if (frames_taken[k]++ % info_every[k % w.rig().size()] == 0) {  // by frame index: on the 1 s grid
    // The same stamp sorts it right after its image.
    outbox.put(layout.camera_info_slot(k), {stamp_s, [this, k, stamp_s] {
                 infos[k].header().stamp(mesh::from_seconds(stamp_s));
                 info_writers[k].write(infos[k]);
               }});
  }
}

void MeshWorld::Impl::apply_commands() {
  const world::Scenario& sc = w.scenario();
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (std::optional<Command> c = commands[i]->try_take()) {
      // Control-path latency as the vehicle sees it: the command takes effect at this step, and
      // its stamp is the image's (the avoidance copies the estimator's, the estimator the
      // detection's), so age = image capture -> actuation, in world time, no observer involved.
      if (sc.drones[i].cooperative) report.command_age_s.add(w.time() - c->stamp_s);
      w.set_command(i, c->stamp_s, c->v);  // a refused one is counted by the world
      // A zero yaw rate holds the yaw exactly as no command does (world::YawLoop).
      if (sc.drones[i].cooperative) w.set_yaw_rate_command(i, c->stamp_s, c->yaw_rate_radps);
    }
    if (hover_now[i]->exchange(false)) {
      w.set_command(i, w.time(), world::Vec3::Zero());
      w.set_yaw_rate_command(i, w.time(), 0.0);
      ++report.deadline_hovers;
    }
  }
}

void MeshWorld::Impl::send_samples(const world::StepReport& r) {
  const double epoch = epoch_s.load();
  const double stamp = epoch + w.time();
  if (r.odometry_ticks > 0) {
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double odom_stamp = epoch + w.odometry(i).stamp_s;
      outbox.put(odom_ring[i].take(),
                 {odom_stamp, [this, i, msg = wire::encode_odometry(w.odometry(i), w.name(i), odom_stamp,
                                                                    w.scenario().odometry, w.truth()[i].omega_body_radps)] {
                    odom_writers[i].write(msg);
                  }});
    }
  }
  if (r.mocap_ticks > 0) {
    const world::MocapFrame& m = w.mocap();
    outbox.put(mocap_ring.take(), {epoch + m.stamp_s, [this, msg = wire::encode_mocap(m, body_names, "sim", epoch)] {
                                     mocap_writer.write(msg);
                                   }});
  }
  if (r.camera_ticks > 0) {
    // Lateness of these frames against the schedule (wall now minus their stamp): how far the
    // physics itself runs behind, before any rendering or DDS.
    report.frame_late_s.add(mesh::wall_now_s() - stamp);
    const auto tick0 = clock::now();
    const std::size_t cameras = w.rig().size();
    for (std::size_t k = 0; k < w.size() * cameras; ++k) {
      if (!w.camera_due(k / cameras, k % cameras)) continue;
      cv::Mat image;
      w.render_camera(k / cameras, k % cameras, image);
      send_frame(k, stamp, std::move(image));
    }
    report.camera_render_s.add(std::chrono::duration<double>(clock::now() - tick0).count());
  }
}

world::SimReport MeshWorld::run(const mesh::ShutdownSignal& stop) {
  Impl& m = *impl_;
  world::World& w = m.w;
  make_realtime(m.options.rt_priority, "physics");  // this thread from here on; every DDS thread exists already
  const double h = 1.0 / w.scenario().physics_rate_hz;
  world::Pacer pacer({m.options.rate_factor, 0.25, h}, steady_s(), w.time());
  m.epoch_s.store(mesh::wall_now_s() - w.time());
  m.sensor_thread = std::thread([&m] { m.sensor_loop(); });
  // Joined on every way out of this scope, and explicitly after the loop, before the report
  // reads what the sensor thread counted.
  struct OnExit {
    Impl& m;
    ~OnExit() { m.join_sensor(); }
  } sensor_joined{m};
  std::size_t collisions_reported = 0;
  const double duration_s = m.options.duration_s;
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
        spdlog::warn("orcamesh_sim: slip {} at t={:.3f} s: {:.3f} s behind, not caught up", pacer.slips(), w.time(),
                     next.slipped_s);
      }
      m.epoch_s.store(m.epoch_s.load() + next.slipped_s);  // where the stamps would be without the slip
    }
    m.apply_commands();
    m.send_samples(w.step(h));
    m.world_time_s.store(w.time());
    for (; collisions_reported < w.collisions().size(); ++collisions_reported) {
      const world::CollisionEvent& e = w.collisions()[collisions_reported];
      spdlog::warn("orcamesh_sim: COLLISION {}-{} at t={:.3f} s", w.name(e.a), w.name(e.b), e.start_s);
    }
  }
  std::thread([] {
    std::this_thread::sleep_for(std::chrono::seconds(10));
    spdlog::error("orcamesh_sim: teardown stalled for 10 s; exiting with code 3");
    spdlog::default_logger()->flush();
    std::_Exit(3);
  }).detach();
  m.join_sensor();  // writes what it holds (each sensor's newest sample), then ends
  world::SimReport r = std::move(m.report);
  r.sim_time_s = w.time();
  r.collisions = w.collisions().size();
  r.slips = pacer.slips();
  r.rejected_commands = w.rejected_commands();
  r.late_commands = w.late_commands();
  r.rejected_yaw_rate_commands = w.rejected_yaw_rate_commands();
  r.late_yaw_rate_commands = w.late_yaw_rate_commands();
  std::vector<mesh::EndpointStats> readers;
  for (const auto& c : m.cmd_readers) readers.push_back(c.stats());
  r.rejected_samples = mesh::rejected_samples(readers);
  const world::OutboxLayout& l = m.layout;
  r.camera_frames_dropped = m.outbox.overwritten(0, l.images_end());
  r.odometry_dropped = m.outbox.overwritten(l.images_end(), l.odometry_end());
  r.mocap_dropped = m.outbox.overwritten(l.odometry_end(), l.mocap_end());
  return r;
}

}  // namespace orcamesh::sim
