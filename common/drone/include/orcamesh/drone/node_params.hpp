#pragma once
// The parameters of one drone's three nodes (detector, estimator, avoidance) from its
// pipeline parameters: what the services and the in-process runner both construct, so the
// two run one control path.

#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/node/avoidance_node.hpp"
#include "orcamesh/node/detector_node.hpp"
#include "orcamesh/node/estimator_node.hpp"

namespace orcamesh::drone {

struct NodeParams {
  node::DetectorNodeParams detector;
  node::EstimatorNodeParams estimator;
  node::AvoidanceNodeParams avoidance;
};

/// The cores' parameters from `p`, the timing contract's defaults (node/timing.hpp) with the
/// estimator's frames fallback at three camera periods (capped at the contract's 0.1 s so that
/// the order holds for any camera rate), and `states_on` for the estimator. Validates.
NodeParams make_node_params(const PipelineParams& p, node::StatesOn states_on, double camera_rate_hz);

}  // namespace orcamesh::drone
