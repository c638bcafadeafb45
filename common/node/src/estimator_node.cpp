#include "orcamesh/node/estimator_node.hpp"

#include <stdexcept>
#include <utility>

namespace orcamesh::node {

void EstimatorNodeParams::validate() const {
  core.validate();
  timing.validate();
}

EstimatorNode::EstimatorNode(EstimatorNodeParams params)
    : params_((params.validate(), std::move(params))), core_(params_.core) {}

double EstimatorNode::clock(double now_s) { return clock_.advance(now_s); }

bool EstimatorNode::stamp_ok(double stamp_s, double now_s) {
  return timing::admit_stamp(stamp_s, now_s, params_.timing, counters_.dropped_stamp_ahead, counters_.dropped_stamp_old);
}

bool EstimatorNode::odometry_lost(double now_s) const {
  return !odometry_at_s_ || now_s - *odometry_at_s_ > params_.timing.control_deadline_s;
}

std::optional<EstimatorOutput> EstimatorNode::publish(PublishCause cause, double now_s) {
  if (odometry_lost(now_s)) {
    ++counters_.withheld;
    return std::nullopt;
  }
  ++(cause == PublishCause::kFrame ? counters_.published_on_frames : counters_.published_on_odometry);
  return EstimatorOutput{cause, core_.snapshot()};
}

std::optional<EstimatorOutput> EstimatorNode::on_detections(const vision::DetectionFrame& frame, double now_s) {
  const double now = clock(now_s);
  ++counters_.frames_in;
  std::optional<EstimatorOutput> out;
  if (stamp_ok(frame.stamp_s, now) && core_.add_detections(frame).frame == estimation::Outcome::kApplied) {
    frame_at_s_ = now;
    out = publish(PublishCause::kFrame, now);
  }
  track_lost(now);
  return out;
}

std::optional<EstimatorOutput> EstimatorNode::on_odometry(const estimation::OdometrySample& s, double now_s) {
  const double now = clock(now_s);
  ++counters_.odometry_in;
  std::optional<EstimatorOutput> out;
  if (stamp_ok(s.stamp_s, now)) {
    const estimation::Outcome o = core_.add_odometry(s);
    // A sample the filter could place in time (applied, or gated as an outlier) proves the
    // odometry stream is alive; non-finite or stale ones do not.
    if (o != estimation::Outcome::kRejectedNonFinite && o != estimation::Outcome::kRejectedStale) odometry_at_s_ = now;
    const bool frames_missing = !frame_at_s_ || now - *frame_at_s_ > params_.timing.frames_missing_after_s;
    if (o == estimation::Outcome::kApplied && frames_missing) ++counters_.odometry_applied_frames_missing;
    if (o == estimation::Outcome::kApplied && (params_.states_on == StatesOn::kInputs || frames_missing)) {
      out = publish(PublishCause::kOdometry, now);
    }
  }
  track_lost(now);
  return out;
}

void EstimatorNode::on_command(const estimation::CommandSample& c, double now_s) {
  const double now = clock(now_s);
  ++counters_.commands_in;
  if (stamp_ok(c.stamp_s, now)) core_.add_command(c);
}

void EstimatorNode::poll(double now_s) { track_lost(clock(now_s)); }

void EstimatorNode::track_lost(double now_s) {
  const std::optional<double>* at[2] = {&odometry_at_s_, &frame_at_s_};
  for (EstimatorInput input : {EstimatorInput::kOdometry, EstimatorInput::kDetections}) {
    const auto k = static_cast<std::size_t>(input);
    const double since = *at[k] ? **at[k] : clock_.first_s().value_or(now_s);
    const bool lost = now_s - since > params_.timing.control_deadline_s;
    if (lost != lost_[k]) {
      lost_[k] = lost;
      if (lost) ++(input == EstimatorInput::kOdometry ? counters_.odometry_lost_episodes : counters_.detections_lost_episodes);
      changes_.push_back({input, lost});
    }
  }
}

std::vector<EstimatorInputChange> EstimatorNode::take_input_changes() { return std::exchange(changes_, {}); }

EstimatorNodeCounters EstimatorNode::counters() const {
  EstimatorNodeCounters c = counters_;
  c.core = core_.counters();
  return c;
}

const char* to_string(EstimatorInput input) {
  switch (input) {
    case EstimatorInput::kOdometry: return "odometry";
    case EstimatorInput::kDetections: return "detections";
  }
  return "?";
}

const char* to_string(StatesOn states_on) { return states_on == StatesOn::kFrames ? "frames" : "inputs"; }

}  // namespace orcamesh::node
