#pragma once
// Every on-board core's parameters for one drone (detector, estimator, avoidance), derived from
// the scenario and the pipeline settings: what the drone services and the in-process trial
// runner both build their cores from, so the mesh and the runner fly identical parameters.

#include <cstddef>
#include <string>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/drone/pipeline_config.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::drone {

/// Every core's parameters for one drone.
struct PipelineParams {
  std::string drone;
  vision::TagDetectorParams detector;
  estimation::EstimatorParams estimator;
  avoidance::Params avoidance;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The parameters of drone `index` of `scenario`: camera intrinsics and mount, tag ids and
/// sizes of every drone, the vehicle's velocity gain, from the scenario; the rest from config.
/// Throws std::out_of_range for a bad index, std::invalid_argument for a bad config.
PipelineParams make_pipeline_params(const world::Scenario& scenario, std::size_t index, const PipelineConfig& config);

}  // namespace orcamesh::drone
