// orcamesh_groundtruth_logger: records a run of the mesh into one SQLite database for scoring.
// A shell: options, groundtruth_logger::make_recording (recording.hpp), participant,
// groundtruth_logger::Recorder (every topic it reads, recorder.hpp) into a logdb::LogWriter
// (schema and drop accounting in common/scoring/include/orcamesh/scoring/logdb.hpp), report.
//
// stdout: `groundtruth_logger: recording N drone(s) into DB` once subscribed, every 5 s
// `groundtruth_logger: status <counters line>`, `groundtruth_logger: closed DB`, and as the
// last line at a stop the final counters line (orcamesh/node/counters.hpp) of
// logdb::counter_fields:
//   counters groundtruth_logger <--drone>: mocap_accepted=N mocap_written=N mocap_dropped=N
//            mocap_write_failed=N ... transactions_failed=N closing_row_written=1 ... rejected_samples=N
// (samples refused by the readers: malformed, or stamped more than 0.5 s ahead of the wall clock)
// stderr (spdlog): a line whenever transactions failed since the last status (their rows are
// dropped, with SQLite's reason), and one if the closing row could not be written.
// SIGINT/SIGTERM: flush, close, exit 0; exit 1 when the closing row (closed_unix_s) could not
// be written (the file holds every committed transaction; the final line is the account).
// Score the database afterwards with `orcamesh_score_log DB`.
//
// Beside it (unless --no-bag) a ROS 2 bag of the run in rosbag2's sqlite3 format: folder
// <DB without .db>_bag (or --bag-dir) with <folder name>_0.db3 and metadata.yaml, holding the
// --bag-topics (bag_topics.hpp) of every recorded drone, the camera topics of every camera of the
// scenario's rig (`rig:`) among them; `ros2 bag info`/`play` open it, and
// `orcamesh_bag_to_log BAG --db OUT.db` gives back the database it was written beside.
// stdout then also says `groundtruth_logger: ROS 2 bag BAG` and, at the stop,
// `groundtruth_logger: bag BAG messages=N dropped=N metadata=1`.
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/bag/writer.hpp"
#include "orcamesh/groundtruth_logger/bag_topics.hpp"
#include "orcamesh/groundtruth_logger/recorder.hpp"
#include "orcamesh/mesh/mesh.hpp"

namespace mesh = orcamesh::mesh;
namespace logdb = orcamesh::scoring::logdb;
namespace gtl = orcamesh::groundtruth_logger;

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("groundtruth_logger"));
  CLI::App app{
      "groundtruth_logger: records world/mocap and every drone's detections, relative states, preferred and "
      "commanded velocities and avoidance status into one SQLite database per run"};
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  std::string db_path;
  gtl::RecordingOptions ro;
  std::size_t queue_capacity = 200000;
  app.add_option("--db", db_path,
                 "database file to create (must not exist; default a new groundtruth_<utc ms>Z_<pid>.db in the "
                 "working folder)");
  app.add_option("--scenario", ro.scenario_path,
                 "scenario file (a mesh trial's: orcamesh_experiments EXP --write-trial K --out FILE): drone names, "
                 "contact shapes, tag ids and the seed");
  app.add_option("--drones", ro.drones, "drone names to record (default: the scenario's)")->delimiter(',');
  app.add_option("--seed", ro.seed, "seed of the run (metadata; default: the scenario's)");
  app.add_option("--notes", ro.notes, "free text stored with the run");
  app.add_option("--queue", queue_capacity, "rows that may wait for the disk before rows are dropped");
  std::string bag_dir;
  bool no_bag = false;
  std::vector<std::string> bag_topics = {};
  app.add_option("--bag-dir", bag_dir, "the ROS 2 bag's folder (must not exist; default <database without .db>_bag)");
  app.add_flag("--no-bag", no_bag, "write no ROS 2 bag");
  app.add_option("--bag-topics", bag_topics,
                 std::string("topics of each drone in the bag, or all (adds camera/image); camera/camera_info and "
                             "camera/image cover every camera of the scenario's rig; default ") +
                     gtl::kDefaultBagTopics)
      ->delimiter(',');
  CLI11_PARSE(app, argc, argv);

  try {
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    const gtl::Recording recording = gtl::make_recording(ro);
    logdb::WriterParams wp;
    wp.queue_capacity = queue_capacity;
    logdb::LogWriter log = db_path.empty() ? logdb::LogWriter(logdb::UniqueFileIn{".", "groundtruth_"}, recording.meta, wp)
                                           : logdb::LogWriter(db_path, recording.meta, wp);
    db_path = log.path();
    std::unique_ptr<orcamesh::bag::BagWriter> bag;
    std::unique_ptr<gtl::BagSink> bag_sink;
    if (!no_bag) {
      if (bag_topics.empty()) bag_topics = gtl::default_bag_topics();
      const auto topics = gtl::select_bag_topics(bag_topics, recording.drones, recording.rig_cameras);
      if (bag_dir.empty()) bag_dir = (db_path.size() > 3 && db_path.ends_with(".db") ? db_path.substr(0, db_path.size() - 3) : db_path) + "_bag";
      std::vector<orcamesh::bag::TopicInfo> infos;
      for (const auto& t : topics) infos.push_back(t.info);
      bag = std::make_unique<orcamesh::bag::BagWriter>(bag_dir, std::move(infos), gtl::bag_custom_data(recording),
                                                       gtl::bag_definitions(topics));
      bag_sink = std::make_unique<gtl::BagSink>(*bag, topics);
    }
    mesh::Participant participant(cfg, "groundtruth_logger");
    auto recorder = std::make_unique<gtl::Recorder>(participant, log, recording, bag_sink.get());
    std::printf("groundtruth_logger: recording %zu drone(s) into %s\n", recording.drones.size(), db_path.c_str());
    if (bag) std::printf("groundtruth_logger: ROS 2 bag %s\n", bag->dir().c_str());
    std::fflush(stdout);

    std::uint64_t failed_before = 0;
    while (!stop.requested()) {
      stop.wait_for(std::chrono::seconds(5));
      const logdb::WriterCounters c = log.counters();
      std::printf("groundtruth_logger: status %s\n", gtl::counters_line(cfg.drone, c, recorder->rejected_samples()).c_str());
      std::fflush(stdout);
      if (c.transactions_failed > failed_before) {
        spdlog::error("groundtruth_logger: {} transaction(s) failed writing {} since the last status; their rows "
                      "are counted as dropped (write_failed): {}",
                      c.transactions_failed - failed_before, db_path, c.last_error);
        failed_before = c.transactions_failed;
      }
    }
    const std::uint64_t rejected = recorder->rejected_samples();
    recorder.reset();  // readers first (no more callbacks), then the log and the bag
    const logdb::WriterCounters c = log.close();
    std::printf("groundtruth_logger: closed %s\n", db_path.c_str());
    if (bag) {
      const orcamesh::bag::BagCounters b = bag->close();
      std::uint64_t written = 0, dropped = 0;
      for (std::size_t i = 0; i < b.written.size(); ++i) {
        written += b.written[i];
        dropped += b.dropped[i];
      }
      std::printf("groundtruth_logger: bag %s messages=%llu dropped=%llu metadata=%d\n", bag->dir().c_str(),
                  static_cast<unsigned long long>(written), static_cast<unsigned long long>(dropped),
                  b.metadata_written ? 1 : 0);
      if (!b.metadata_written || b.transactions_failed > 0) {
        spdlog::error("groundtruth_logger: the ROS 2 bag {} is incomplete: {}", bag->dir(), b.last_error);
      }
    }
    if (!c.closing_row_written) {
      spdlog::error("groundtruth_logger: could NOT write the closing row (closed_unix_s) and the final counts to {} "
                    "after {} attempts: {}. The file holds every committed transaction; the counters line on "
                    "stdout is the true account.",
                    db_path, c.close_attempts, c.last_error);
    } else if (c.transactions_failed > failed_before) {
      spdlog::error("groundtruth_logger: {} transaction(s) failed since the last status: {}",
                    c.transactions_failed - failed_before, c.last_error);
    }
    std::printf("%s\n", gtl::counters_line(cfg.drone, c, rejected).c_str());
    std::fflush(stdout);
    return c.closing_row_written ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("groundtruth_logger: {}", e.what());
    return 1;
  }
}
