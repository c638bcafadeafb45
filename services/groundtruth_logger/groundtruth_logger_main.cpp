// orcamesh_groundtruth_logger: records a run of the mesh into one SQLite database for scoring
// (thin shell over orcamesh::scoring::logdb; schema in common/scoring/include/orcamesh/scoring/logdb.hpp).
//
//   reads  rt/world/mocap                 orcamesh_msgs/MocapFrame       control
//   and for every drone D of --drones (or of the --scenario file):
//          rt/D/detections                orcamesh_msgs/Detections       control
//          rt/D/relative_states           orcamesh_msgs/RelativeStates   control
//          rt/D/preferred_velocity        geometry_msgs/TwistStamped     control
//          rt/D/cmd_velocity              geometry_msgs/TwistStamped     control
//          rt/D/avoidance/status          orcamesh_msgs/AvoidanceStatus  status
//   writes nothing (an observer: no drone reads anything of it).
//
// Reader callbacks only convert a sample to rows and push them into the writer's bounded
// queue (never waiting for the disk); the writer thread commits them. Deadline misses and
// liveliness changes of every reader become `event` rows (stamped with the wall clock), so a
// crashed service shows in the log, and the logger keeps running. Rows lost because the disk
// is too slow, full or locked are counted per table in `drops` (logdb.hpp says how).
//
// stdout: every 5 s `groundtruth_logger: status <line>`, and as the last line at a stop the
// final counters line (orcamesh/node/counters.hpp) of logdb::counter_fields:
//   counters groundtruth_logger <--drone>: mocap_accepted=N mocap_written=N mocap_dropped=N
//            mocap_write_failed=N ... transactions_failed=N closing_row_written=1 ...
// stderr: a line whenever transactions failed since the last status (their rows are dropped,
// with SQLite's reason), and one if the closing row could not be written.
// SIGINT/SIGTERM: flush, close, exit 0; exit 1 when the closing row (closed_unix_s) could not
// be written (the file holds every committed transaction; the final line is the account).
// Score the database afterwards with `orcamesh_score_log DB`.

#include <chrono>
#include <cstdio>
#include <algorithm>
#include <map>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/counters.hpp"
#include "orcamesh/scoring/logdb.hpp"
#include "orcamesh/world/scenario.hpp"

namespace mesh = orcamesh::mesh;
namespace logdb = orcamesh::scoring::logdb;
using orcamesh::geometry::Quat;
using orcamesh::geometry::Vec3;

namespace {

Vec3 vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 vec(const geometry_msgs::msg::Point& v) { return {v.x(), v.y(), v.z()}; }

// Events of one reader -> event rows.
mesh::EndpointEvents events_for(logdb::LogWriter& log, const std::string& drone, const std::string& topic) {
  mesh::EndpointEvents ev;
  ev.on_deadline_missed = [&log, drone, topic](const mesh::DeadlineMissed& d) {
    log.push(logdb::EventRow{mesh::wall_now_s(), drone, topic, "deadline_missed",
                             "total " + std::to_string(d.total_count)});
  };
  ev.on_liveliness_changed = [&log, drone, topic](const mesh::LivelinessChanged& l) {
    log.push(logdb::EventRow{mesh::wall_now_s(), drone, topic, "liveliness_changed",
                             "alive " + std::to_string(l.alive_count) + " not_alive " +
                                 std::to_string(l.not_alive_count)});
  };
  ev.on_matched = [&log, drone, topic](const mesh::MatchChanged& m) {
    log.push(logdb::EventRow{mesh::wall_now_s(), drone, topic, "matched", "writers " + std::to_string(m.current_count)});
  };
  return ev;
}

// The writer's counters as the project's counters line.
std::string counters_line(const std::string& ns, const logdb::WriterCounters& c) {
  orcamesh::node::CountersLine line;
  line.service = "groundtruth_logger";
  line.drone = ns;
  for (auto& [key, value] : logdb::counter_fields(c)) line.add(std::move(key), value);
  return orcamesh::node::format_counters_line(line);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "groundtruth_logger: records world/mocap and every drone's detections, relative states, preferred and "
      "commanded velocities and avoidance status into one SQLite database per run"};
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  std::string db_path, scenario_path, notes;
  std::vector<std::string> drones;
  std::uint64_t seed = 0;
  std::size_t queue_capacity = 200000;
  app.add_option("--db", db_path,
                 "database file to create (must not exist; default a new groundtruth_<utc ms>Z_<pid>.db in the "
                 "working folder)");
  app.add_option("--scenario", scenario_path,
                 "scenario file (a mesh trial's: orcamesh_experiments EXP --write-trial K --out FILE): drone names, "
                 "contact shapes, tag ids and the seed");
  app.add_option("--drones", drones, "drone names to record (default: the scenario's)")->delimiter(',');
  app.add_option("--seed", seed, "seed of the run (metadata; default: the scenario's)");
  app.add_option("--notes", notes, "free text stored with the run");
  app.add_option("--queue", queue_capacity, "rows that may wait for the disk before rows are dropped");
  CLI11_PARSE(app, argc, argv);

  try {
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    logdb::RunMetadata meta;
    meta.scenario = scenario_path;
    meta.seed = seed;
    meta.notes = notes;
    meta.versions = "orcamesh groundtruth_logger";
    std::map<int, std::string> tag_to_drone;
    if (!scenario_path.empty()) {
      // The same plain scenario file the sim and the pilots fly (a mesh trial's carries its seed).
      const orcamesh::world::Scenario sc = orcamesh::world::load_scenario_file(scenario_path);
      if (seed == 0) meta.seed = sc.seed;
      for (std::size_t i = 0; i < sc.drones.size(); ++i) {
        const auto& d = sc.drones[i];
        if (drones.empty() || std::find(drones.begin(), drones.end(), d.name) != drones.end()) {
          meta.drones.emplace_back(d.name, sc.body.contact);
        }
        for (const auto& t : d.tags.empty() ? orcamesh::world::default_tags(i) : d.tags) tag_to_drone[t.id] = d.name;
      }
      if (drones.empty()) {
        for (const auto& [name, shape] : meta.drones) drones.push_back(name);
      }
    } else {
      for (const std::string& d : drones) meta.drones.emplace_back(d, orcamesh::world::BodyParams{}.contact);
    }
    if (drones.empty()) throw std::invalid_argument("--drones or --scenario must name at least one drone");
    logdb::WriterParams wp;
    wp.queue_capacity = queue_capacity;
    logdb::LogWriter log = db_path.empty() ? logdb::LogWriter(logdb::UniqueFileIn{".", "groundtruth_"}, meta, wp)
                                           : logdb::LogWriter(db_path, meta, wp);
    db_path = log.path();

    mesh::Participant participant(cfg, "groundtruth_logger");
    mesh::EndpointOptions control_opt;
    control_opt.deadline_s = 0.5;  // >= every writer's offer; a miss means a service stalled

    mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> mocap_h;
    mocap_h.on_sample = [&log](const orcamesh_msgs::msg::MocapFrame& f, const mesh::SampleMeta&) {
      const double t = mesh::to_seconds(f.header().stamp());
      for (const auto& b : f.bodies()) {
        const auto& q = b.pose_world_body().orientation();
        log.push(logdb::MocapRow{t, b.name(), vec(b.pose_world_body().position()), vec(b.v_world()),
                                 Quat(q.w(), q.x(), q.y(), q.z())});
      }
    };
    mocap_h.events = events_for(log, "world", "mocap");
    auto mocap_reader = participant.make_reader<orcamesh_msgs::msg::MocapFramePubSubType>(
        mesh::topics::mocap, mesh::QosKind::control, std::move(mocap_h), control_opt, mesh::topics::world);

    std::vector<mesh::Reader<orcamesh_msgs::msg::DetectionsPubSubType>> det_readers;
    std::vector<mesh::Reader<orcamesh_msgs::msg::RelativeStatesPubSubType>> rel_readers;
    std::vector<mesh::Reader<geometry_msgs::msg::TwistStampedPubSubType>> vel_readers;
    std::vector<mesh::Reader<orcamesh_msgs::msg::AvoidanceStatusPubSubType>> status_readers;
    for (const std::string& d : drones) {
      mesh::ReaderHandlers<orcamesh_msgs::msg::Detections> det_h;
      det_h.on_sample = [&log, d, &tag_to_drone](const orcamesh_msgs::msg::Detections& m, const mesh::SampleMeta&) {
        const double t = mesh::to_seconds(m.header().stamp());
        for (const auto& x : m.detections()) {
          // The detector names the drone (other_drone); older writers left it empty: then the map.
          const auto it = tag_to_drone.find(x.tag_id());
          const std::string target = !x.other_drone().empty() ? x.other_drone()
                                     : it == tag_to_drone.end() ? std::string() : it->second;
          log.push(logdb::DetectionRow{t, d, target, x.tag_id(),
                                       x.center().x_px(), x.center().y_px(), x.distance_m(), x.decision_margin()});
        }
      };
      det_h.events = events_for(log, d, "detections");
      det_readers.push_back(participant.make_reader<orcamesh_msgs::msg::DetectionsPubSubType>(
          mesh::topics::detections, mesh::QosKind::control, std::move(det_h), control_opt, d));

      mesh::ReaderHandlers<orcamesh_msgs::msg::RelativeStates> rel_h;
      rel_h.on_sample = [&log, d](const orcamesh_msgs::msg::RelativeStates& m, const mesh::SampleMeta&) {
        const double t = mesh::to_seconds(m.header().stamp());
        for (const auto& s : m.states()) {
          log.push(logdb::RelativeStateRow{t, d, s.other_drone(), vec(s.p_rel_world()), vec(s.v_rel_world()),
                                           s.tracked(), s.age_s()});
        }
      };
      rel_h.events = events_for(log, d, "relative_states");
      rel_readers.push_back(participant.make_reader<orcamesh_msgs::msg::RelativeStatesPubSubType>(
          mesh::topics::relative_states, mesh::QosKind::control, std::move(rel_h), control_opt, d));

      for (const auto kind : {logdb::VelocityRow::Kind::Preferred, logdb::VelocityRow::Kind::Command}) {
        const bool pref = kind == logdb::VelocityRow::Kind::Preferred;
        mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
        h.on_sample = [&log, d, kind](const geometry_msgs::msg::TwistStamped& m, const mesh::SampleMeta&) {
          log.push(logdb::VelocityRow{mesh::to_seconds(m.header().stamp()), d, kind, vec(m.twist().linear())});
        };
        h.events = events_for(log, d, pref ? "preferred_velocity" : "cmd_velocity");
        vel_readers.push_back(participant.make_reader<geometry_msgs::msg::TwistStampedPubSubType>(
            pref ? mesh::topics::preferred_velocity : mesh::topics::cmd_velocity, mesh::QosKind::control,
            std::move(h), control_opt, d));
      }

      mesh::ReaderHandlers<orcamesh_msgs::msg::AvoidanceStatus> st_h;
      st_h.on_sample = [&log, d](const orcamesh_msgs::msg::AvoidanceStatus& s, const mesh::SampleMeta&) {
        const double t = mesh::to_seconds(s.header().stamp());
        const Vec3 pref = vec(s.v_pref_world());
        log.push(logdb::AvoidanceRow{t, d, s.mode(), s.mode_reason(), pref, vec(s.v_cmd_world()), s.feasible(),
                                     s.largest_violation_mps()});
        for (const auto& n : s.neighbours()) {
          log.push(logdb::correction_row(t, d, n.other_drone(), vec(n.u()), vec(n.plane_point()), vec(n.plane_normal()),
                                         n.active(), pref));
        }
      };
      st_h.events = events_for(log, d, "avoidance/status");
      status_readers.push_back(participant.make_reader<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(
          mesh::topics::avoidance_status, mesh::QosKind::status, std::move(st_h), {}, d));
    }
    std::printf("groundtruth_logger: recording %zu drone(s) into %s\n", drones.size(), db_path.c_str());
    std::fflush(stdout);

    std::uint64_t failed_before = 0;
    while (!stop.requested()) {
      stop.wait_for(std::chrono::seconds(5));
      const logdb::WriterCounters c = log.counters();
      std::printf("groundtruth_logger: status %s\n", counters_line(cfg.drone, c).c_str());
      std::fflush(stdout);
      if (c.transactions_failed > failed_before) {
        std::fprintf(stderr,
                     "groundtruth_logger: %llu transaction(s) failed writing %s since the last status; their rows "
                     "are counted as dropped (write_failed): %s\n",
                     static_cast<unsigned long long>(c.transactions_failed - failed_before), db_path.c_str(),
                     c.last_error.c_str());
        failed_before = c.transactions_failed;
      }
    }
    // Readers first (no more callbacks), then the log.
    status_readers.clear();
    vel_readers.clear();
    rel_readers.clear();
    det_readers.clear();
    mocap_reader = {};
    const logdb::WriterCounters c = log.close();
    std::printf("groundtruth_logger: closed %s\n", db_path.c_str());
    if (!c.closing_row_written) {
      std::fprintf(stderr,
                   "groundtruth_logger: could NOT write the closing row (closed_unix_s) and the final counts to %s "
                   "after %d attempts: %s. The file holds every committed transaction; the counters line on "
                   "stdout is the true account.\n",
                   db_path.c_str(), c.close_attempts, c.last_error.c_str());
    } else if (c.transactions_failed > failed_before) {
      std::fprintf(stderr, "groundtruth_logger: %llu transaction(s) failed since the last status: %s\n",
                   static_cast<unsigned long long>(c.transactions_failed - failed_before), c.last_error.c_str());
    }
    std::printf("%s\n", counters_line(cfg.drone, c).c_str());
    std::fflush(stdout);
    return c.closing_row_written ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "groundtruth_logger: %s\n", e.what());
    return 1;
  }
}
