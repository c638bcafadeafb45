#pragma once
// The parameters of one drone's three nodes (detector, estimator, avoidance) from its
// pipeline parameters: what the services and the in-process runner both construct, so the
// two run one control path.

#include <vector>

#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/node/avoidance_node.hpp"
#include "orcamesh/node/detector_node.hpp"
#include "orcamesh/node/estimator_node.hpp"

namespace orcamesh::drone {

struct NodeParams {
  node::DetectorNodeParams detector;  ///< camera 0 of the rig
  /// Cameras 1, 2, ... of the rig (their camera index set): a drone detects every camera.
  std::vector<node::DetectorNodeParams> more_detectors;
  /// Every camera's detector node, camera c at index c.
  std::vector<node::DetectorNodeParams> detectors() const;
  node::EstimatorNodeParams estimator;
  node::AvoidanceNodeParams avoidance;
};

/// The cores' parameters from `p`, the timing contract's defaults (node/timing.hpp) with the
/// estimator's frames fallback at three camera periods (capped at the contract's 0.1 s so that
/// the order holds for any camera rate), and `states_on` for the estimator. Validates.
NodeParams make_node_params(const PipelineParams& p, node::StatesOn states_on, double camera_rate_hz);

}  // namespace orcamesh::drone
