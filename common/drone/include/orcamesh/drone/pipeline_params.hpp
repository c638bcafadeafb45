#pragma once
// Every on-board core's parameters for one drone (detector, estimator, avoidance), derived from
// the scenario and the pipeline settings: what the drone services and the in-process trial
// runner both build their cores from, so the mesh and the runner fly identical parameters.

#include <cstddef>
#include <string>
#include <vector>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/avoidance/gaze.hpp"
#include "orcamesh/drone/pipeline_config.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::drone {

/// Every core's parameters for one drone.
struct PipelineParams {
  std::string drone;
  /// The detector of camera 0 of the drone's rig (world::rig_of; the forward camera by default).
  vision::TagDetectorParams detector;
  /// The detectors of cameras 1, 2, ... of the rig: `detector` with that camera's intrinsics.
  std::vector<vision::TagDetectorParams> more_detectors;
  estimation::EstimatorParams estimator;
  avoidance::Params avoidance;
  /// Active perception (config active_yaw*), its cameras the rig's mounting yaws.
  avoidance::GazeParams gaze;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The parameters of drone `index` of `scenario`: every rig camera's intrinsics and mount, tag ids and
/// sizes of every drone, the vehicle's velocity gain, from the scenario; the rest from config.
/// Throws std::out_of_range for a bad index, std::invalid_argument for a bad config.
PipelineParams make_pipeline_params(const world::Scenario& scenario, std::size_t index, const PipelineConfig& config);

}  // namespace orcamesh::drone
