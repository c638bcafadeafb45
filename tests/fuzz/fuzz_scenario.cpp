// A scenario file (deploy/scenarios/*.yaml) as the simulator, the pilots and the logger read it:
// world::parse_scenario; a scenario it accepts is written back (scenario_to_yaml) and must read
// back equal to itself (scenario.hpp: "reads back bit for bit").
#include "orcamesh/world/scenario.hpp"
#include "yaml_harness.hpp"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const std::string text = fuzz::text_of(data, size);
  fuzz::expect_only_documented_errors([&] {
    const world::Scenario s = world::parse_scenario(text, "fuzz.yaml");
    const std::string written = world::scenario_to_yaml(s);
    const std::string again = world::scenario_to_yaml(world::parse_scenario(written, "written.yaml"));
    if (again != written) {
      std::fprintf(stderr, "scenario_to_yaml does not read back:\n%s\n---\n%s\n", written.c_str(), again.c_str());
      std::abort();
    }
  });
  return 0;
}
