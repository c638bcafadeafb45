#include "orcamesh/mesh/time.hpp"

#include <chrono>

namespace orcamesh::mesh {

double wall_now_s() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return static_cast<double>(ns) * 1e-9;
}

builtin_interfaces::msg::Time wall_now() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  builtin_interfaces::msg::Time out;
  out.sec(static_cast<int32_t>(ns / 1000000000LL));
  out.nanosec(static_cast<uint32_t>(ns % 1000000000LL));
  return out;
}

}  // namespace orcamesh::mesh
