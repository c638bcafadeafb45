#pragma once
// What the relative_states topic carries from the estimator node to the avoidance node, as
// core values: the in-process runner hands this over directly, the mesh encodes it to
// orcamesh_msgs/RelativeStates and decodes it back to the same values (tested by the wire
// conversions' round trip against this function).

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"

namespace orcamesh::node {

/// Per track: drone, p_rel, v_rel, covariance, coasting (status kCoasting), age; the
/// snapshot's stamp and blind cameras.
avoidance::RelativeStates to_relative_states(const estimation::Snapshot& estimate);

}  // namespace orcamesh::node
