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
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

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
    mesh::Participant participant(cfg, "groundtruth_logger");
    auto recorder = std::make_unique<gtl::Recorder>(participant, log, recording);
    std::printf("groundtruth_logger: recording %zu drone(s) into %s\n", recording.drones.size(), db_path.c_str());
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
    recorder.reset();  // readers first (no more callbacks), then the log
    const logdb::WriterCounters c = log.close();
    std::printf("groundtruth_logger: closed %s\n", db_path.c_str());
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
