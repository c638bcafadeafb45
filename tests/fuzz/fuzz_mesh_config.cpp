// A mesh configuration file (deploy/mesh/*.yaml, --config) as every service reads it
// (mesh::MeshOptions::resolve): the `mesh:` section through mesh::mesh_config_from_yaml,
// validated, then the whole file's unknown keys refused (what a mesh-only service does).
#include "orcamesh/mesh/config.hpp"
#include "yaml_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const std::string text = fuzz::text_of(data, size);
  fuzz::expect_only_documented_errors([&] {
    const config::Node file = config::Node::parse(text, "fuzz.yaml");
    if (auto section = file.optional_child("mesh")) mesh::mesh_config_from_yaml(*section).validate();
    file.reject_unknown_keys();
  });
  return 0;
}
