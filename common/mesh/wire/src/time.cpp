#include "orcamesh/wire/time.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace orcamesh::wire {

double to_seconds(const builtin_interfaces::msg::Time& t) noexcept {
  // Both fields fit a double exactly; the sum is rounded once.
  return static_cast<double>(t.sec()) + static_cast<double>(t.nanosec()) * 1e-9;
}

std::optional<builtin_interfaces::msg::Time> try_from_seconds(double t_s) noexcept {
  if (!std::isfinite(t_s) || t_s < 0.0 || t_s >= 2147483648.0) return std::nullopt;
  double whole = std::floor(t_s);
  auto ns = static_cast<std::int64_t>(std::llround((t_s - whole) * 1e9));
  if (ns >= 1000000000LL) {  // rounded up across the second
    whole += 1.0;
    ns -= 1000000000LL;
  }
  builtin_interfaces::msg::Time out;
  if (whole > 2147483647.0) {  // only t_s within 0.5 ns of 2^31 (not representable there): clamp
    out.sec(2147483647);
    out.nanosec(999999999u);
    return out;
  }
  out.sec(static_cast<std::int32_t>(whole));
  out.nanosec(static_cast<std::uint32_t>(ns));
  return out;
}

builtin_interfaces::msg::Time from_seconds(double t_s) {
  if (auto t = try_from_seconds(t_s)) return *t;
  throw std::invalid_argument("from_seconds: time " + std::to_string(t_s) + " s is not finite or outside [0, 2^31)");
}

Rejection check_stamp(const builtin_interfaces::msg::Time& t, const char* what) {
  if (t.sec() < 0) return std::string(what) + ".sec negative";
  if (t.nanosec() >= 1000000000u) return std::string(what) + ".nanosec >= 1e9";
  return std::nullopt;
}

std::optional<double> decode_stamp(const builtin_interfaces::msg::Time& t) noexcept {
  if (t.sec() < 0 || t.nanosec() >= 1000000000u) return std::nullopt;
  return to_seconds(t);
}

Rejection check_stamp_against_clock(const builtin_interfaces::msg::Time& stamp, double now_s, double max_ahead_s,
                                    double max_age_s) {
  if (auto r = check_stamp(stamp)) return r;
  if (!std::isfinite(now_s) || !(max_ahead_s >= 0.0) || !(max_age_s >= 0.0)) {
    return std::string("receiver clock or stamp bounds not finite and >= 0");
  }
  const double d = to_seconds(stamp) - now_s;
  if (d > max_ahead_s) return "stamp " + std::to_string(d) + " s ahead of the receiver's clock (bound " + std::to_string(max_ahead_s) + " s)";
  if (-d > max_age_s) return "stamp " + std::to_string(-d) + " s behind the receiver's clock (bound " + std::to_string(max_age_s) + " s)";
  return std::nullopt;
}

}  // namespace orcamesh::wire
