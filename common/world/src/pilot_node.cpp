#include "orcamesh/world/pilot_node.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace orcamesh::world {

void PilotNodeParams::validate() const {
  if (!std::isfinite(view_timeout_s) || view_timeout_s <= 0.0 || view_timeout_s > 1e6) {
    throw std::invalid_argument("PilotNodeParams.view_timeout_s: must be in (0, 1e6] s");
  }
}

bool watches_scene(PilotSpec::Type type) {
  return type == PilotSpec::Type::straight || type == PilotSpec::Type::malicious;
}

PilotNode::PilotNode(std::unique_ptr<Pilot> pilot, bool watches, std::vector<std::string> drones,
                     PilotNodeParams params)
    : pilot_(std::move(pilot)), watches_(watches), drones_(std::move(drones)), params_(params) {
  if (!pilot_) throw std::invalid_argument("PilotNode: no pilot");
  params_.validate();
}

void PilotNode::on_view(double stamp_s, const std::vector<std::string>& names,
                        const std::vector<MocapFrame::Body>& bodies, double received_s) {
  View v;
  v.stamp_s = stamp_s;
  v.received_s = received_s;
  v.bodies.resize(drones_.size());
  for (std::size_t k = 0; k < names.size() && k < bodies.size(); ++k) {
    for (std::size_t i = 0; i < drones_.size(); ++i) {
      if (drones_[i] == names[k]) v.bodies[i] = bodies[k];
    }
  }
  view_ = std::move(v);
}

std::optional<PilotSample> PilotNode::tick(double now_s) {
  if (!view_) {
    ++counters_.no_clock;
    return std::nullopt;
  }
  PilotSample out;
  const double since_view_s = now_s - view_->received_s;
  if (since_view_s <= params_.view_timeout_s) {
    if (!first_stamp_s_) first_stamp_s_ = view_->stamp_s;
    out.v_world_mps =
        pilot_->preferred_velocity({view_->stamp_s - *first_stamp_s_, watches_ ? &view_->bodies : nullptr});
    out.stamp_s = view_->stamp_s;
  } else {
    out.blind = true;
    out.stamp_s = view_->stamp_s + since_view_s;  // the world's time now
    ++counters_.blind;
  }
  if (!out.v_world_mps.allFinite()) out.v_world_mps = Vec3::Zero();
  ++counters_.samples;
  return out;
}

}  // namespace orcamesh::world
