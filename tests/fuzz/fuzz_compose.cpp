// A docker-compose file as the local launcher reads it (orcamesh_launch): parse_compose with
// the variables of a small .env, then what the launcher does next with the services:
// select_services (no profile, every profile) and start_order. Documented errors:
// launcher::ComposeError and config::ConfigError (compose.hpp).
#include <set>
#include <string>

#include "orcamesh/launcher/compose.hpp"
#include "yaml_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  static const launcher::VariableMap vars{{"DRONE", "drone1"}, {"DOMAIN", "7"}, {"EMPTY", ""}};
  const std::string text = fuzz::text_of(data, size);
  try {
    const launcher::ComposeFile file = launcher::parse_compose(text, "fuzz.yaml", vars, ORCAMESH_COMPOSE_DIR);
    std::set<std::string> all_profiles;
    for (const auto& s : file.services) all_profiles.insert(s.profiles.begin(), s.profiles.end());
    for (const auto& profiles : {std::set<std::string>{}, all_profiles}) {
      (void)launcher::start_order(launcher::select_services(file, profiles));
    }
  } catch (const launcher::ComposeError&) {
  } catch (const config::ConfigError&) {
  }
  return 0;
}
