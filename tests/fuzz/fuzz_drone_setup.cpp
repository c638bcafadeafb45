// A plain scenario file with a `pipeline:` section as the drone services read it
// (drone::load_drone_setup of drone1's file; drone_setup_from_yaml is its body), then the node
// parameters every drone service builds from it (drone::make_node_params).
#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/drone/node_params.hpp"
#include "yaml_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const std::string text = fuzz::text_of(data, size);
  fuzz::expect_only_documented_errors([&] {
    const drone::DroneSetup s = drone::drone_setup_from_yaml(config::Node::parse(text, "fuzz.yaml"), "drone1");
    (void)drone::make_node_params(s.params, s.pipeline.states_on, s.scenario.camera.rate_hz);
  });
  return 0;
}
