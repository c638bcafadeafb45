// orcamesh_monitor: the operator's view of the mesh, like the ROS 2 topic tools. A shell:
// options, participant, monitor::Monitor (what it reads, orcamesh/monitor/monitor.hpp), a mode
// (run_once / run_live), the report (observe::make_report and its text, observe/report.hpp).
//
// Modes:
//   live (default)    a table refreshed every --period s in the terminal (--plain: appended
//                     text, for logs)
//   --once            count for --duration s, print the report, write --json FILE, exit
//                     (after --warmup S the window also waits, --settle-max s at most
//                     (10), until every reader has matched its topic's writers)
//   --check-isolation after --duration s (default 3), prove from discovery that no
//                     control-path reader of a drone matches a writer of another drone;
//                     exit 3 naming every offending pair
//   --expect P=HZ     with --once: every topic matching P (relative "odometry" or full
//                     "rt/drone1/odometry") must run within --rate-tolerance of HZ; exit 4
//                     otherwise
//   --stalls FILE     with --expect: the machine's own stalls (machine_stall_probe --out, read
//                     at the report): a topic passes when the range from its mean rate to its
//                     rate outside them meets the tolerance band (observe::check_rates)
// Readers: one per topic of a known type; the report says how many of the writers discovery
// shows on its topic each matched (reader_matched; a text line for one short of its writers).
// Discovery: in server mode the monitor is always a discovery-server SUPER_CLIENT
// (MeshConfig::discovery_super_client), so it learns every endpoint, not only matching ones.
// stdout: the report; stderr: spdlog. Exit codes: 0 ok, 1 bad arguments or DDS error,
// 3 isolation violated (or nothing to check), 4 a rate expectation failed.
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/monitor/monitor.hpp"

namespace mesh = orcamesh::mesh;
namespace observe = orcamesh::observe;
namespace monitor = orcamesh::monitor;

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("monitor"));  // stdout: the report only
  CLI::App app{
      "orcamesh_monitor: participants, topics, rates, latency, deadline misses, liveliness and who reads whom\n"
      "in the orcamesh DDS mesh; live view, one-shot report (--once) and the isolation check.\n"
      "Reads: every rt/<ns>/<topic> of a known type (best effort, keep last 1) and rt/<ns>/mesh/stats.\n"
      "Writes: nothing but its own rt/world/mesh/stats. Participant: world/monitor."};
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  bool once = false, check_isolation = false, no_subscribe = false, no_images = false;
  monitor::RunOptions ro;
  observe::ReportChecks checks;
  std::vector<std::string> expectations_text;
  std::vector<std::string> control_services = {"detector", "estimator", "avoidance"};
  app.add_flag("--once", once, "count for --duration s, print one report, exit");
  app.add_option("--duration", ro.duration_s, "seconds to observe (--once: default 10; --check-isolation: default 3)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--warmup", ro.warmup_s, "discard the counts of the first S seconds (start-up); then wait (--settle-max) for every reader to match")->check(CLI::NonNegativeNumber);
  app.add_option("--settle-max", ro.settle_max_s, "after --warmup, wait at most S more seconds for every reader to match (default 10)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--period", ro.period_s, "live view refresh period, s")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--plain", ro.plain, "live view as appended plain text (no screen control), for logs");
  app.add_option("--json", ro.json_path, "write the report as JSON here (--once: at the end; live: every period)");
  app.add_flag("--check-isolation", check_isolation,
               "exit 3 unless discovery shows no control-path reader of a drone matching a writer of another drone");
  app.add_option("--control-services", control_services, "services forming a drone's control path")->capture_default_str();
  app.add_option("--expect", expectations_text, "PATTERN=HZ: with --once, exit 4 unless matching topics run at HZ");
  app.add_option("--rate-tolerance", checks.tolerance, "relative tolerance of --expect")->capture_default_str();
  app.add_option("--stalls", ro.stalls_path,
                 "machine stalls, one 'start_s end_s' line each (machine_stall_probe --out), read at the report: "
                 "an --expect topic passes when the range from its mean rate to its rate outside them meets the "
                 "tolerance band")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-subscribe", no_subscribe, "discovery only: do not subscribe to data topics");
  app.add_flag("--no-images", no_images,
               "do not take camera image payloads (every frame copied to the monitor); their rates come from the "
               "writers' and readers' own counters (the sent column, own_counters in --json)");
  // A monitor that judges rates must not be starved by what it measures: on a machine whose
  // control path runs SCHED_FIFO, a time-shared monitor loses best-effort samples (its receive
  // thread is not scheduled, the transport's queue overflows) and reports the writers too slow.
  // Below the control path (10 in the compose files) it never delays a detector, estimator or
  // avoidance; it does preempt every time-shared process (the pilots, the logger).
  int rt_priority = 0;
  mesh::add_rt_priority_option(app, rt_priority);
  CLI11_PARSE(app, argc, argv);

  try {
    for (const auto& e : expectations_text) checks.expectations.push_back(observe::parse_rate_expectation(e));
    checks.isolation.control_services = std::set<std::string>(control_services.begin(), control_services.end());
    auto& stop = mesh::ShutdownSignal::install();
    // In the world's namespace; against a discovery server a SUPER_CLIENT (monitor::observer_config).
    const mesh::MeshConfig cfg = monitor::observer_config(mesh_options, app.count("--drone") > 0);
    mesh::apply_rt_priority(rt_priority, "monitor");  // before any DDS thread exists
    mesh::Participant participant(cfg, "monitor");
    monitor::Monitor m(participant, !no_subscribe, !no_images);
    if (once || check_isolation) {
      const int rc = monitor::run_once(m, stop, ro, checks, once, check_isolation, std::cout);
      std::cout.flush();
      // The report is out. Fast DDS 2.9 can deadlock in a secured participant's teardown when
      // remote participants leave at the same moment (SecurityManager::remove_participant, taken
      // by the event thread and a receive thread; seen at the end of a 6-host secured bench): a
      // stalled teardown ends the process with the run's own exit code after 10 s. The stall
      // can be in the exit handlers (static objects of libfastrtps), after spdlog's registry is
      // gone: the watchdog owns its message and writes it with write(2), touching nothing that
      // static destruction frees (the sanitized secured flight once reported a use-after-free here).
      std::thread([rc, message = fmt::format("[monitor] [error] orcamesh_monitor: teardown stalled for 10 s; "
                                             "exiting with the run's code {}\n", rc)] {
        std::this_thread::sleep_for(std::chrono::seconds(10));
        [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message.data(), message.size());
        std::_Exit(rc);
      }).detach();
      return rc;
    }
    const std::string title = "orcamesh_monitor  domain " + std::to_string(cfg.domain_id) + "  discovery " +
                              std::string(mesh::to_string(cfg.discovery));
    return monitor::run_live(m, stop, ro, checks, title, std::cout);
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_monitor: {}", e.what());
    return 1;
  }
}
