// The compose values the launcher interprets itself: interpolate (with a few set, empty and
// unset variables), split_command of the result, parse_duration_s, parse_restart (and
// to_string of it reads back equal) and parse_mapping. Documented errors: ComposeError.
#include <cstdlib>
#include <set>
#include <string>

#include "orcamesh/launcher/compose.hpp"
#include "yaml_harness.hpp"

namespace {
template <class F>
void refusing_only_with_compose_errors(F&& f) {
  try {
    f();
  } catch (const orcamesh::launcher::ComposeError&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh::launcher;
  static const VariableMap vars{{"DRONE", "drone1"}, {"ARGS", "--rate 30 'a b'"}, {"EMPTY", ""}};
  const std::string text = orcamesh::fuzz::text_of(data, size);
  refusing_only_with_compose_errors([&] {
    std::set<std::string> unset;
    (void)split_command(interpolate(text, vars, &unset));
  });
  refusing_only_with_compose_errors([&] { (void)split_command(text); });
  refusing_only_with_compose_errors([&] {
    const double s = parse_duration_s(text);
    if (!(s >= 0.0)) std::abort();  // compose.hpp: negative is refused
  });
  refusing_only_with_compose_errors([&] {
    const RestartSpec r = parse_restart(text);
    if (!(parse_restart(to_string(r)) == r)) std::abort();
  });
  refusing_only_with_compose_errors([&] { (void)parse_mapping(text); });
  return 0;
}
