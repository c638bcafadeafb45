#include "orcamesh/node/timing.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace orcamesh::node::timing {

namespace {
void require_positive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string("NodeTiming.") + field + ": must be finite and > 0");
  }
}
void require_below(double a, const char* fa, double b, const char* fb) {
  if (!(a < b)) throw std::invalid_argument(std::string("NodeTiming.") + fa + ": must be below " + fb);
}
}  // namespace

void NodeTiming::validate() const {
  require_positive(frames_missing_after_s, "frames_missing_after_s");
  require_positive(decide_alone_after_s, "decide_alone_after_s");
  require_positive(control_deadline_s, "control_deadline_s");
  require_positive(relative_stale_hover_s, "relative_stale_hover_s");
  require_positive(vehicle_command_timeout_s, "vehicle_command_timeout_s");
  require_positive(max_stamp_ahead_s, "max_stamp_ahead_s");
  require_positive(max_stamp_age_s, "max_stamp_age_s");
  require_below(frames_missing_after_s, "frames_missing_after_s", decide_alone_after_s, "decide_alone_after_s");
  require_below(decide_alone_after_s, "decide_alone_after_s", control_deadline_s, "control_deadline_s");
  if (!(control_deadline_s <= relative_stale_hover_s)) {
    throw std::invalid_argument("NodeTiming.control_deadline_s: must not exceed relative_stale_hover_s");
  }
  require_below(relative_stale_hover_s, "relative_stale_hover_s", vehicle_command_timeout_s,
                "vehicle_command_timeout_s");
}

StampCheck check_stamp(double stamp_s, double now_s, double max_ahead_s, double max_age_s) {
  if (!std::isfinite(stamp_s)) return StampCheck::kNotFinite;
  if (stamp_s > now_s + max_ahead_s) return StampCheck::kAhead;
  if (stamp_s < now_s - max_age_s) return StampCheck::kTooOld;
  return StampCheck::kOk;
}

bool admit_stamp(double stamp_s, double now_s, const NodeTiming& t, std::uint64_t& ahead, std::uint64_t& old) {
  switch (check_stamp(stamp_s, now_s, t.max_stamp_ahead_s, t.max_stamp_age_s)) {
    case StampCheck::kOk: return true;
    case StampCheck::kAhead: ++ahead; return false;
    case StampCheck::kTooOld:
    case StampCheck::kNotFinite: ++old; return false;
  }
  return false;
}

double NodeClock::advance(double now_s) {
  if (!now_s_ || now_s > *now_s_) now_s_ = now_s;
  if (!first_s_) first_s_ = *now_s_;
  return *now_s_;
}

}  // namespace orcamesh::node::timing
