#include "orcamesh/node/avoidance_node.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace orcamesh::node {

namespace {
std::size_t index(AvoidanceInput input) { return static_cast<std::size_t>(input); }
}  // namespace

void AvoidanceNodeParams::validate() const {
  core.validate();
  gaze.validate();
  timing.validate();
  if (!(timing.decide_alone_after_s < core.relative_deadline_s)) {
    throw std::invalid_argument(
        "AvoidanceNodeParams.timing.decide_alone_after_s: must be below core.relative_deadline_s (the node "
        "decides before its states go stale)");
  }
}

AvoidanceNode::AvoidanceNode(AvoidanceNodeParams params)
    : params_((params.validate(), std::move(params))), core_(params_.core), gaze_(params_.gaze) {}

double AvoidanceNode::clock(double now_s) { return clock_.advance(now_s); }

bool AvoidanceNode::stamp_ok(double stamp_s, double now_s) {
  return timing::admit_stamp(stamp_s, now_s, params_.timing, counters_.dropped_stamp_ahead, counters_.dropped_stamp_old);
}

bool AvoidanceNode::on_odometry(const avoidance::VelocitySample& own, double now_s, std::optional<double> yaw_rad) {
  const double now = clock(now_s);
  ++counters_.odometry_in;
  if (!stamp_ok(own.stamp_s, now)) return false;
  if (!core_.on_odometry(own)) {
    ++counters_.dropped_by_core;
    return false;
  }
  arrived_s_[index(AvoidanceInput::kOdometry)] = now;
  if (yaw_rad && std::isfinite(*yaw_rad)) yaw_rad_ = yaw_rad;
  track_lost(now);
  return true;
}

bool AvoidanceNode::on_preferred(const avoidance::VelocitySample& preferred, double now_s) {
  const double now = clock(now_s);
  ++counters_.preferred_in;
  if (!stamp_ok(preferred.stamp_s, now)) return false;
  if (!core_.on_preferred(preferred)) {
    ++counters_.dropped_by_core;
    return false;
  }
  arrived_s_[index(AvoidanceInput::kPreferred)] = now;
  track_lost(now);
  return true;
}

std::optional<AvoidanceOutput> AvoidanceNode::on_relative_states(const avoidance::RelativeStates& states,
                                                                 double now_s) {
  const double now = clock(now_s);
  ++counters_.states_in;
  if (!stamp_ok(states.stamp_s, now)) return std::nullopt;
  if (!core_.on_relative_states(states)) {
    ++counters_.dropped_by_core;
    return std::nullopt;
  }
  arrived_s_[index(AvoidanceInput::kRelativeStates)] = now;
  if (params_.gaze.enabled) states_ = states;
  track_lost(now);
  ++counters_.decisions_on_states;
  if (counters_.decisions_on_states > 1) counters_.decisions_alone_between_states += alone_since_states_;
  alone_since_states_ = 0;
  return decide(DecisionCause::kRelativeStates, now, std::min(states.stamp_s, now));
}

std::optional<double> AvoidanceNode::next_decision_due_s() const {
  if (!clock_.first_s()) return std::nullopt;
  return last_decision_s_.value_or(*clock_.first_s()) + params_.timing.decide_alone_after_s;
}

std::optional<AvoidanceOutput> AvoidanceNode::poll(double now_s) {
  const double now = clock(now_s);
  track_lost(now);
  const std::optional<double> due = next_decision_due_s();
  if (!due || now < *due) return std::nullopt;
  ++counters_.decisions_alone;
  ++alone_since_states_;
  return decide(DecisionCause::kAlone, now, now);
}

AvoidanceOutput AvoidanceNode::decide(DecisionCause cause, double now_s, double data_stamp_s) {
  last_decision_s_ = now_s;
  AvoidanceOutput out;
  out.cause = cause;
  out.stamp_s = data_stamp_s;
  out.decision = core_.update(now_s);
  if (params_.gaze.enabled && yaw_rad_ && !lost_[index(AvoidanceInput::kOdometry)]) {
    const avoidance::GazeDecision g = gaze_.decide(now_s, *yaw_rad_, out.decision.preferred_velocity_mps, states_);
    out.yaw_rate_radps = g.yaw_rate_radps;
    out.gaze = g.mode;
  }
  return out;
}

void AvoidanceNode::track_lost(double now_s) {
  for (AvoidanceInput input : {AvoidanceInput::kOdometry, AvoidanceInput::kPreferred, AvoidanceInput::kRelativeStates}) {
    const std::size_t k = index(input);
    // Never seen counts as lost only once the node has run for a deadline (start-up order).
    const double since = arrived_s_[k] ? *arrived_s_[k] : clock_.first_s().value_or(now_s);
    const bool lost = now_s - since > params_.timing.control_deadline_s;
    if (lost != lost_[k]) {
      lost_[k] = lost;
      if (lost) ++counters_.lost_episodes;
      // Stale states must not steer the gaze: with none for a deadline it scans again, about the
      // course, every camera taken as seeing.
      if (lost && input == AvoidanceInput::kRelativeStates) {
        states_.tracks.clear();
        states_.blind_cameras = 0;
      }
      changes_.push_back({input, lost});
    }
  }
}

std::vector<InputChange> AvoidanceNode::take_input_changes() { return std::exchange(changes_, {}); }

AvoidanceNodeCounters AvoidanceNode::counters() const {
  AvoidanceNodeCounters c = counters_;
  c.core = core_.counters();
  return c;
}

const char* to_string(AvoidanceInput input) {
  switch (input) {
    case AvoidanceInput::kOdometry: return "odometry";
    case AvoidanceInput::kPreferred: return "preferred_velocity";
    case AvoidanceInput::kRelativeStates: return "relative_states";
  }
  return "?";
}

const char* to_string(DecisionCause cause) {
  switch (cause) {
    case DecisionCause::kRelativeStates: return "relative_states";
    case DecisionCause::kAlone: return "alone";
  }
  return "?";
}

}  // namespace orcamesh::node
