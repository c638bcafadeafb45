#pragma once
// One drone's control path, as the paper's block diagram and the mesh's three services:
//
//   camera image --detector--> detections --estimator--> relative states --avoidance--> command
//                                  odometry ----^  ^---- command (v_i*)      ^-- preferred velocity
//
// DronePipeline owns one instance of each core (vision::TagDetector,
// estimation::RelativeEstimator, avoidance::AvoidanceCore) and calls them in the order the
// mesh's data flows; the service shells call the same core functions, one core per process:
//   detector service   : TagDetector::detect(image, stamp)                       (on_image)
//   estimator service  : RelativeEstimator::add_detections / add_odometry / add_command,
//                        snapshot() published as relative states at every update
//   avoidance service  : AvoidanceCore::on_odometry / on_preferred / on_relative_states,
//                        update(stamp) on every relative-states sample -> cmd_velocity, status
//   flight controller  : the command, fed back to the estimator (add_command) as v_i*
// The only code of its own is the conversion estimation::Snapshot -> avoidance::RelativeStates
// (to_relative_states, what the relative_states topic carries) and the status' push.
// Thread-compatible: one pipeline per drone per trial; pipelines share nothing.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/drone/pipeline_config.hpp"
#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/orca/orca.hpp"
#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::trial {

// The on-board setup lives in common/drone (the services read it too); the runner uses it as is.
using drone::make_pipeline_params;
using drone::PipelineConfig;
using drone::PipelineParams;

/// What the avoidance decided for one neighbour (what the status topic carries).
struct NeighbourDecision {
  std::string drone;
  orca::Constraint constraint;  ///< u, plane, branch, active, in_velocity_obstacle
  geometry::Vec3 push_mps = geometry::Vec3::Zero();  ///< scoring::correction_push of the plane
};

/// One avoidance step (the avoidance service's cmd_velocity + status).
struct AvoidanceDecision {
  double stamp_s = 0.0;
  avoidance::Mode mode = avoidance::Mode::kHoverNoPreferred;
  geometry::Vec3 v_preferred_mps = geometry::Vec3::Zero();
  geometry::Vec3 v_command_mps = geometry::Vec3::Zero();
  bool feasible = false;
  std::vector<NeighbourDecision> neighbours;
};

/// The estimator's snapshot as the relative_states topic carries it to the avoidance.
avoidance::RelativeStates to_relative_states(const estimation::Snapshot& estimate);

/// Result of one input sample through the rest of the path (the estimator publishes relative
/// states at every update, and the avoidance service decides on every relative-states sample).
struct PipelineUpdate {
  std::optional<vision::DetectionFrame> detections;  ///< for camera frames
  estimation::FrameOutcome frame_outcome;            ///< for camera frames
  estimation::Outcome odometry_outcome = estimation::Outcome::kApplied;  ///< for odometry
  estimation::Snapshot estimate;
  /// Per track of `estimate`: true when this sample's detections updated it.
  std::vector<bool> measured;
  /// Present when the estimator has started (the avoidance service runs on its output).
  std::optional<AvoidanceDecision> decision;
};

class DronePipeline {
 public:
  explicit DronePipeline(PipelineParams params);

  /// Camera frame: detect, estimate, avoid. The returned decision's command is what the
  /// drone flies (also fed back to the estimator as v_i*).
  PipelineUpdate on_image(const cv::Mat& grey, double stamp_s);
  /// On-board odometry (velocity in world-aligned axes with the drone's yaw estimate):
  /// estimate, avoid.
  PipelineUpdate on_odometry(const estimation::OdometrySample& s);
  /// The pilot's preferred velocity.
  void on_preferred(const geometry::Vec3& v_world_mps, double stamp_s);

  const PipelineParams& params() const { return params_; }
  const estimation::RelativeEstimator& estimator() const { return estimator_; }
  const avoidance::AvoidanceCore& avoidance() const { return avoidance_; }

 private:
  PipelineParams params_;
  vision::TagDetector detector_;
  estimation::RelativeEstimator estimator_;
  avoidance::AvoidanceCore avoidance_;
  std::vector<std::pair<std::string, std::uint64_t>> updates_;  // per drone: last seen update count
  PipelineUpdate finish(PipelineUpdate u, double stamp_s);
};

}  // namespace orcamesh::trial
