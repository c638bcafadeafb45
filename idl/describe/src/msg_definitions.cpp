#include "orcamesh/msg_definitions/msg_definitions.hpp"

namespace orcamesh::msg_definitions {

const Definition* find(std::string_view ros2_type) {
  for (const Definition& d : all()) {
    if (d.type == ros2_type) return &d;
  }
  return nullptr;
}

}  // namespace orcamesh::msg_definitions
