#include "orcamesh/drone/node_params.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orcamesh::drone {

std::vector<node::DetectorNodeParams> NodeParams::detectors() const {
  std::vector<node::DetectorNodeParams> all{detector};
  all.insert(all.end(), more_detectors.begin(), more_detectors.end());
  return all;
}

NodeParams make_node_params(const PipelineParams& p, node::StatesOn states_on, double camera_rate_hz) {
  if (!std::isfinite(camera_rate_hz) || camera_rate_hz <= 0.0) {
    throw std::invalid_argument("make_node_params: camera_rate_hz must be finite and > 0");
  }
  node::timing::NodeTiming timing;
  timing.frames_missing_after_s = std::min(3.0 / camera_rate_hz, node::timing::kFramesMissingAfter_s);
  timing.relative_stale_hover_s = p.avoidance.relative_deadline_s;
  NodeParams n;
  n.detector.core = p.detector;
  n.detector.timing = timing;
  n.estimator.core = p.estimator;
  n.estimator.states_on = states_on;
  n.estimator.timing = timing;
  n.avoidance.core = p.avoidance;
  n.avoidance.gaze = p.gaze;
  n.avoidance.timing = timing;
  for (std::size_t c = 0; c < p.more_detectors.size(); ++c) {
    n.more_detectors.push_back(n.detector);
    n.more_detectors.back().core = p.more_detectors[c];
    n.more_detectors.back().camera = static_cast<int>(c + 1);
    n.more_detectors.back().validate();
  }
  n.detector.validate();
  n.estimator.validate();
  n.avoidance.validate();
  return n;
}

}  // namespace orcamesh::drone
