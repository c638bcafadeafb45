#include "orcamesh/mesh/time.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace orcamesh::mesh {

double to_seconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<double>(t.sec()) + static_cast<double>(t.nanosec()) * 1e-9;
}

builtin_interfaces::msg::Time from_seconds(double t_s) {
  if (!std::isfinite(t_s) || t_s < 0.0 || t_s >= 2147483648.0) {
    throw std::invalid_argument("from_seconds: time " + std::to_string(t_s) +
                                " s is not finite or outside [0, 2^31)");
  }
  double whole = std::floor(t_s);
  auto ns = static_cast<long long>(std::llround((t_s - whole) * 1e9));
  if (ns >= 1000000000LL) {
    whole += 1.0;
    ns -= 1000000000LL;
  }
  builtin_interfaces::msg::Time out;
  out.sec(static_cast<int32_t>(whole));
  out.nanosec(static_cast<uint32_t>(ns));
  return out;
}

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
