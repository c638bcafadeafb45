#include "orcamesh/world/yaw.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orcamesh::world {

void YawParams::validate() const {
  if (!std::isfinite(max_rate_radps) || max_rate_radps <= 0.0 || max_rate_radps > 6.0) {
    throw std::invalid_argument("yaw.max_rate_radps: must be in (0, 6]");
  }
  if (!std::isfinite(time_constant_s) || time_constant_s <= 0.0 || time_constant_s > 2.0) {
    throw std::invalid_argument("yaw.time_constant_s: must be in (0, 2]");
  }
}

bool YawLoop::command(double stamp_s, double yaw_rate_radps) {
  if (!std::isfinite(stamp_s) || !std::isfinite(yaw_rate_radps)) return false;
  engaged_ = true;
  cmd_radps_ = yaw_rate_radps;
  cmd_stamp_s_ = stamp_s;
  return true;
}

double YawLoop::step(const YawParams& p, double command_timeout_s, double t_s, double h, double& yaw_rad) {
  if (!engaged_) return 0.0;
  const bool fresh = std::abs(t_s - cmd_stamp_s_) <= command_timeout_s;
  const double target = fresh ? std::clamp(cmd_radps_, -p.max_rate_radps, p.max_rate_radps) : 0.0;
  rate_radps_ += (target - rate_radps_) * -std::expm1(-h / p.time_constant_s);
  yaw_rad = std::remainder(yaw_rad + rate_radps_ * h, 2.0 * M_PI);
  return rate_radps_;
}

}  // namespace orcamesh::world
