// orcamesh_liveview: the flight in a browser. A shell: options, participant, the monitor's
// meters (monitor::Monitor), the scene's readers (LiveReaders into observe::LiveScene), the web
// server (HttpServer, civetweb), the loop (run_liveview), the counters line.
//
//   reads  rt/world/mocap                      truth: top and side view of every drone
//          rt/<drone>/relative_states          each drone's estimates of the others (covariance)
//          rt/<drone>/cmd_velocity             its command
//          rt/<drone>/avoidance/status         its ORCA corrections, failsafe hovers
//          every other rt/ topic, mesh/stats   rates, deadline misses, isolation (as the monitor)
//   writes nothing on DDS (its permissions allow none: identity world.liveview)
//   serves http://--listen/ (the page, its script and style, all from the binary), /ws
//          (WebSocket: the scene every --scene-period s, the mesh every --mesh-period s) and
//          /state.json (the newest of both)
// stderr: spdlog; stdout: the page's address at start, the counters line at a clean stop:
//   counters liveview world: scenes=N mesh_reports=N http_requests=N websocket_clients=N
//                            messages_sent=N send_failures=N rejected_samples=N
#include <cstdio>
#include <mutex>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/liveview/http_server.hpp"
#include "orcamesh/liveview/live_readers.hpp"
#include "orcamesh/liveview/liveview_loop.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/monitor/monitor.hpp"
#include "orcamesh/world/scenario.hpp"

namespace mesh = orcamesh::mesh;
namespace observe = orcamesh::observe;
namespace liveview = orcamesh::liveview;

namespace {
/// civetweb's worker threads: every open WebSocket holds one, so up to 7 browsers at once.
constexpr int kServerThreads = 8;
}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("liveview"));
  CLI::App app{
      "orcamesh_liveview: the flight live in a browser (top and side view from motion capture, each drone's\n"
      "estimates with their covariance, commands and ORCA corrections, failsafe hovers and collisions, the mesh's\n"
      "rates, deadline misses and isolation). Reads rt/world/mocap, rt/<drone>/{relative_states,cmd_velocity,\n"
      "avoidance/status} and, as the monitor, every rt/ topic; writes nothing. Participant: world/liveview.\n"
      "Serves the page, all of it from this binary, on --listen (loopback unless told otherwise)."};
  std::string listen_text = "127.0.0.1:8090";
  std::string scenario_path;
  liveview::LoopParams loop;
  observe::LiveParams live;
  app.add_option("--listen", listen_text,
                 "HOST:PORT to serve the page on (dotted IPv4; 0.0.0.0 serves every interface of the host)")
      ->capture_default_str();
  app.add_option("--scenario", scenario_path,
                 "scenario file: the drones' contact ellipsoid (body.contact) for the collision alarm; default 0.3 x "
                 "0.15 m")
      ->check(CLI::ExistingFile);
  app.add_option("--scene-period", loop.scene_period_s, "s between scene messages")
      ->check(CLI::Range(0.02, 10.0))
      ->capture_default_str();
  app.add_option("--mesh-period", loop.mesh_period_s, "s between mesh messages")
      ->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  app.add_option("--stale-after", live.stale_after_s, "a drone whose truth is older than this (s) is shown stale")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--duration", loop.duration_s, "stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);

  try {
    observe::ListenAddress listen;
    try {
      listen = observe::parse_listen_address(listen_text);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--listen: ") + e.what());
    }
    if (!scenario_path.empty()) live.contact = orcamesh::world::load_scenario_file(scenario_path).body.contact;
    auto& stop = mesh::ShutdownSignal::install();
    // As the monitor's: the world's namespace, a SUPER_CLIENT against a discovery server.
    const mesh::MeshConfig cfg = orcamesh::monitor::observer_config(mesh_options, app.count("--drone") > 0);

    observe::LiveScene scene(live);
    std::mutex scene_mutex;
    std::unique_ptr<liveview::HttpServer> server;
    try {
      server = std::make_unique<liveview::HttpServer>(listen, kServerThreads);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string("--listen: ") + e.what());
    }
    mesh::Participant participant(cfg, "liveview");
    orcamesh::monitor::Monitor monitor(participant, true);
    liveview::LiveReaders readers(participant, scene, scene_mutex);
    std::printf("liveview: http://%s/\n", listen.text().c_str());
    std::fflush(stdout);
    spdlog::info("orcamesh_liveview: serving http://{}/ (domain {}, discovery {})", listen.text(), cfg.domain_id,
                 mesh::to_string(cfg.discovery));

    const liveview::LoopCounters c = liveview::run_liveview(stop, loop, monitor, readers, scene, scene_mutex, *server);
    const std::uint64_t rejected = readers.rejected_samples();
    const liveview::ServerCounters sc = server->counters();
    server.reset();  // no browser is served from here on
    std::printf("%s\n", orcamesh::node::format_counters_line(liveview::counters_line(c, sc, rejected)).c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_liveview: {}", e.what());
    return 1;
  }
}
