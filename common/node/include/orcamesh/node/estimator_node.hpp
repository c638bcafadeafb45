#pragma once
// The estimator service's decisions about time, DDS-free: when to publish relative states,
// when to withhold them, which samples to refuse for their stamps. The service shell
// (orcamesh_estimator) and the in-process trial runner both run this node around one
// estimation::RelativeEstimator (the paper's Kalman filter).
//
// When it publishes (returns a snapshot):
//   StatesOn::kInputs  after every applied detection frame and every applied odometry sample
//                      (30 + 60 = 90 Hz with the paper's sensors);
//   StatesOn::kFrames  after every applied frame, and after an applied odometry sample only
//                      while no frame was applied for timing.frames_missing_after_s (0.1 s),
//                      so a drone whose detector is gone still gets states (30 Hz otherwise).
// When it withholds: while odometry is lost (the newest accepted odometry arrived more than
// timing.control_deadline_s ago, or none yet) own velocity and attitude are unknown, so the
// estimate cannot be trusted: nothing is published (counted) and the avoidance hovers on its
// own stale bound ("never fly blind").
// Samples refused before the core (counted): stamps too far ahead of or behind now_s
// (timing.hpp). The core itself refuses stale (behind its filter time), non-finite and
// time-jumping samples and counts them.
// Lost / back changes of odometry and detections are reported once per episode for the log.
//
// Thread-compatible. now_s is the caller's clock (wall time in the service, simulated time in
// the runner); it never comes from an input's stamp.

#include <cstdint>
#include <optional>
#include <vector>

#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/node/timing.hpp"

namespace orcamesh::node {

enum class StatesOn { kInputs, kFrames };

struct EstimatorNodeParams {
  estimation::EstimatorParams core;
  StatesOn states_on = StatesOn::kInputs;
  timing::NodeTiming timing;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

enum class EstimatorInput { kOdometry, kDetections };

struct EstimatorInputChange {
  EstimatorInput input;
  bool lost = false;
};

enum class PublishCause { kFrame, kOdometry };

struct EstimatorOutput {
  PublishCause cause = PublishCause::kFrame;
  estimation::Snapshot states;  ///< what relative_states carries
};

struct EstimatorNodeCounters {
  std::uint64_t frames_in = 0, odometry_in = 0, commands_in = 0;  ///< every call, taken or not
  std::uint64_t published_on_frames = 0;    ///< states returned after an applied frame
  std::uint64_t published_on_odometry = 0;  ///< states returned after an applied odometry sample
  std::uint64_t withheld = 0;               ///< would have been published, odometry lost
  /// Odometry samples applied while frames were missing (no frame applied for
  /// frames_missing_after_s): with states on frames, the only odometry samples that publish.
  std::uint64_t odometry_applied_frames_missing = 0;
  std::uint64_t dropped_stamp_ahead = 0;
  std::uint64_t dropped_stamp_old = 0;
  std::uint64_t odometry_lost_episodes = 0;    ///< odometry became lost (states withheld)
  std::uint64_t detections_lost_episodes = 0;  ///< detections became lost (tracks coast)
  estimation::Counters core;
};

class EstimatorNode {
 public:
  /// Throws std::invalid_argument for bad params.
  explicit EstimatorNode(EstimatorNodeParams params);

  std::optional<EstimatorOutput> on_detections(const vision::DetectionFrame& frame, double now_s);
  std::optional<EstimatorOutput> on_odometry(const estimation::OdometrySample& s, double now_s);
  /// The drone's own command v_i* (the avoidance's output), received at now_s.
  void on_command(const estimation::CommandSample& c, double now_s);
  /// Updates the lost / back reports (call on deadline misses and now and then).
  void poll(double now_s);

  std::vector<EstimatorInputChange> take_input_changes();
  bool odometry_lost(double now_s) const;

  const estimation::RelativeEstimator& estimator() const { return core_; }
  const EstimatorNodeParams& params() const { return params_; }
  EstimatorNodeCounters counters() const;

 private:
  double clock(double now_s);
  bool stamp_ok(double stamp_s, double now_s);
  std::optional<EstimatorOutput> publish(PublishCause cause, double now_s);
  void track_lost(double now_s);

  EstimatorNodeParams params_;
  estimation::RelativeEstimator core_;
  EstimatorNodeCounters counters_;
  timing::NodeClock clock_;
  std::optional<double> odometry_at_s_, frame_at_s_;
  bool lost_[2] = {false, false};
  std::vector<EstimatorInputChange> changes_;
};

const char* to_string(EstimatorInput input);
const char* to_string(StatesOn states_on);

}  // namespace orcamesh::node
