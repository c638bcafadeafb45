#include "orcamesh/world/pilot_node.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace orcamesh::world {

void PilotNodeParams::validate() const {
  if (!std::isfinite(view_timeout_s) || view_timeout_s <= 0.0 || view_timeout_s > 1e6) {
    throw std::invalid_argument("PilotNodeParams.view_timeout_s: must be in (0, 1e6] s");
  }
  if (!std::isfinite(period_s) || period_s <= 0.0 || period_s > 1.0) {
    throw std::invalid_argument("PilotNodeParams.period_s: must be in (0, 1] s");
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

namespace {
// A view this close before a point of the grid is on it: stamps cross the wire as integer
// nanoseconds but are doubles of wall-clock epochs (~1.8e9 s, a resolution of ~0.24 us).
constexpr double kOnGrid_s = 1e-4;
}  // namespace

bool PilotNode::follows(const View& earlier, double stamp_s, double received_s) {
  const double ahead_s = stamp_s - earlier.stamp_s;
  return ahead_s > 0.0 && ahead_s <= std::max(0.0, received_s - earlier.received_s) * kMaxRateFactor + 1.0;
}

void PilotNode::take(View v) {
  view_ = std::move(v);
  last_blind_s_.reset();
  candidate_.reset();
  candidate_run_ = 0;
}

std::optional<PilotSample> PilotNode::on_view(double stamp_s, const std::vector<std::string>& names,
                                              const std::vector<MocapFrame::Body>& bodies, double received_s) {
  if (!std::isfinite(stamp_s) || !std::isfinite(received_s)) {
    ++counters_.refused_views;
    return std::nullopt;
  }
  View v;
  v.stamp_s = stamp_s;
  v.received_s = received_s;
  v.bodies.resize(drones_.size());
  for (std::size_t k = 0; k < names.size() && k < bodies.size(); ++k) {
    for (std::size_t i = 0; i < drones_.size(); ++i) {
      if (drones_[i] == names[k]) v.bodies[i] = bodies[k];
    }
  }
  if (view_ && !follows(*view_, stamp_s, received_s)) {
    ++counters_.refused_views;
    candidate_run_ = (candidate_ && follows(*candidate_, stamp_s, received_s)) ? candidate_run_ + 1 : 1;
    candidate_ = std::move(v);
    if (candidate_run_ < kReanchorAfter) return std::nullopt;
    // The world's clock is the refused views' now: start again on it.
    ++counters_.clock_resets;
    v = std::move(*candidate_);
    first_stamp_s_.reset();
  }
  take(std::move(v));
  if (!first_stamp_s_) {
    first_stamp_s_ = stamp_s;
    next_due_s_ = 0.0;
  }
  const double t = stamp_s - *first_stamp_s_;  // the pilot's time: world time since its first view
  if (t < next_due_s_ - kOnGrid_s) return std::nullopt;
  // The next point after this view (views may skip points: a lost frame, a slow reader).
  next_due_s_ = (std::floor((t + kOnGrid_s) / params_.period_s) + 1.0) * params_.period_s;
  PilotSample out;
  out.v_world_mps = pilot_->preferred_velocity({t, watches_ ? &view_->bodies : nullptr});
  out.stamp_s = stamp_s;
  if (!out.v_world_mps.allFinite()) out.v_world_mps = Vec3::Zero();
  ++counters_.samples;
  return out;
}

std::optional<PilotSample> PilotNode::tick(double now_s) {
  if (!view_) {
    ++counters_.no_clock;
    return std::nullopt;
  }
  const double since_view_s = now_s - view_->received_s;
  if (since_view_s <= params_.view_timeout_s) return std::nullopt;
  if (last_blind_s_ && now_s - *last_blind_s_ < params_.period_s - kOnGrid_s) return std::nullopt;
  last_blind_s_ = now_s;
  PilotSample out;
  out.blind = true;
  out.stamp_s = view_->stamp_s + since_view_s;  // the world's time now
  ++counters_.blind;
  ++counters_.samples;
  return out;
}

}  // namespace orcamesh::world
