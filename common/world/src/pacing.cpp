#include "orcamesh/world/pacing.hpp"

#include <cmath>
#include <stdexcept>

namespace orcamesh::world {

void PacingParams::validate() const {
  if (!std::isfinite(rate_factor) || rate_factor <= 0.0 || rate_factor > 100.0) {
    throw std::invalid_argument("PacingParams.rate_factor: must be in (0, 100]");
  }
  if (!std::isfinite(max_behind_s) || max_behind_s <= 0.0) {
    throw std::invalid_argument("PacingParams.max_behind_s: must be finite and > 0");
  }
  if (!std::isfinite(step_s) || step_s <= 0.0 || step_s > 1.0) {
    throw std::invalid_argument("PacingParams.step_s: must be in (0, 1]");
  }
}

Pacer::Pacer(PacingParams params, double start_s, double world_time_s)
    : params_((params.validate(), params)), start_s_(start_s - world_time_s / params.rate_factor) {}

Pacer::Next Pacer::next(double now_s, double world_time_s) {
  Next n;
  const double target = (now_s - start_s_) * params_.rate_factor;  // world time due now
  if (world_time_s + params_.step_s > target + 1e-12) {
    n.wake_s = start_s_ + (world_time_s + params_.step_s) / params_.rate_factor;
    return n;
  }
  if (target - world_time_s > params_.max_behind_s) {
    n.slipped_s = target - world_time_s;
    ++slips_;
    lost_s_ += n.slipped_s;
    start_s_ = now_s - world_time_s / params_.rate_factor;  // on schedule again from here
  }
  n.step = true;
  return n;
}

SlotRing::SlotRing(std::size_t first, std::size_t depth) : first_(first), depth_(depth) {
  if (depth == 0) throw std::invalid_argument("SlotRing: depth must be >= 1");
}

std::size_t SlotRing::take() { return first_ + static_cast<std::size_t>(next_++ % depth_); }

}  // namespace orcamesh::world
