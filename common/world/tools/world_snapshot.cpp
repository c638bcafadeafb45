// world_snapshot: flies a scenario's scripted pilots (no avoidance) to a time and writes each
// drone's camera image as PNG, plus one line of truth per drone. For looking at the world.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "orcamesh/config/config.hpp"
#include "orcamesh/world/pilot.hpp"
#include "orcamesh/world/world.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Render every drone's camera of a scenario at a given time (pilots fly, nobody avoids)"};
  std::string scenario_path;
  double at_s = 2.0;
  std::string out_dir = ".";
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--time", at_s, "simulated time of the snapshot (s)")->check(CLI::NonNegativeNumber);
  app.add_option("--out", out_dir, "folder for <drone>.png")->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);
  try {
    using namespace orcamesh::world;
    World w(load_scenario_file(scenario_path));
    std::vector<std::unique_ptr<Pilot>> pilots;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const bool gamepad = w.scenario().drones[i].pilot.type == PilotSpec::Type::gamepad;
      pilots.push_back(gamepad ? std::make_unique<StationaryPilot>() : make_scripted_pilot(w.scenario(), i));
    }
    while (w.time() + 1e-9 < at_s) {
      for (std::size_t i = 0; i < w.size(); ++i) {
        w.set_command(i, w.time(), pilots[i]->preferred_velocity({w.time(), &w.mocap().bodies}));
      }
      w.step(std::min(1.0 / 60.0, at_s - w.time()));
    }
    cv::Mat img;
    for (std::size_t i = 0; i < w.size(); ++i) {
      w.render_camera(i, img);
      const std::string path = out_dir + "/" + w.name(i) + ".png";
      cv::imwrite(path, img);
      const DroneTruth& t = w.truth()[i];
      std::printf("%s t=%.3f p=[%.3f %.3f %.3f] v=[%.3f %.3f %.3f] -> %s\n", w.name(i).c_str(), w.time(),
                  t.p_world_m.x(), t.p_world_m.y(), t.p_world_m.z(), t.v_world_mps.x(), t.v_world_mps.y(),
                  t.v_world_mps.z(), path.c_str());
    }
    for (const CollisionEvent& e : w.collisions()) {
      std::printf("collision %s-%s at %.3f s, depth %.3f m\n", w.name(e.a).c_str(), w.name(e.b).c_str(), e.start_s,
                  e.max_depth_m);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "world_snapshot: %s\n", e.what());
    return 1;
  }
  return 0;
}
