#include "orcamesh/avoidance/avoidance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "checks.hpp"

namespace orcamesh::avoidance {

namespace {

using detail::in_range;

void require(bool ok, const char* field, const std::string& rule, double value) {
  detail::require(ok, "avoidance::Params", field, rule, value);
}

bool fresh(double now_s, double stamp_s, double deadline_s) { return std::abs(now_s - stamp_s) <= deadline_s; }

}  // namespace

void Params::validate() const {
  require(in_range(shape.radius_xy_m, 0.0, 1e3), "shape.radius_xy_m", "in (0, 1000]", shape.radius_xy_m);
  require(in_range(shape.half_height_m, 0.0, 1e3), "shape.half_height_m", "in (0, 1000]", shape.half_height_m);
  require(in_range(other_shape.radius_xy_m, 0.0, 1e3), "other_shape.radius_xy_m", "in (0, 1000]",
          other_shape.radius_xy_m);
  require(in_range(other_shape.half_height_m, 0.0, 1e3), "other_shape.half_height_m", "in (0, 1000]",
          other_shape.half_height_m);
  require(in_range(max_speed_mps, 0.0, 50.0), "max_speed_mps", "in (0, 50]", max_speed_mps);
  require(in_range(time_horizon_s, 0.0, 60.0), "time_horizon_s", "in (0, 60]", time_horizon_s);
  require(in_range(time_step_s, 0.0, 1.0), "time_step_s", "in (0, 1]", time_step_s);
  require(in_range(responsibility, 0.0, 1.0), "responsibility", "in (0, 1]", responsibility);
  require(in_range(preferred_deadline_s, 0.0, 10.0), "preferred_deadline_s", "in (0, 10]", preferred_deadline_s);
  require(in_range(odometry_deadline_s, 0.0, 10.0), "odometry_deadline_s", "in (0, 10]", odometry_deadline_s);
  require(in_range(relative_deadline_s, 0.0, 10.0), "relative_deadline_s", "in (0, 10]", relative_deadline_s);
  require(in_range(max_abs_velocity_mps, 0.0, 1e6), "max_abs_velocity_mps", "in (0, 1e6]", max_abs_velocity_mps);
  require(in_range(max_abs_position_m, 0.0, 1e9), "max_abs_position_m", "in (0, 1e9]", max_abs_position_m);
  require(actuation_delay_s >= 0.0 && actuation_delay_s <= 1.0, "actuation_delay_s", "in [0, 1]", actuation_delay_s);
  require(coasting_margin_sigmas >= 0.0 && coasting_margin_sigmas <= 10.0, "coasting_margin_sigmas", "in [0, 10]",
          coasting_margin_sigmas);
  require(coasting_margin_max_m >= 0.0 && coasting_margin_max_m <= 10.0, "coasting_margin_max_m", "in [0, 10]",
          coasting_margin_max_m);
  if (passing_rule != PassingRule::kPlain && passing_rule != PassingRule::kKeepRight) {
    throw std::invalid_argument("avoidance::Params.passing_rule: must be plain or keep_right");
  }
  keep_right.validate();
}

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::kAvoiding: return "avoiding";
    case Mode::kHoverNoPreferred: return "hover_no_preferred";
    case Mode::kHoverNoOdometry: return "hover_no_odometry";
    case Mode::kHoverStaleRelative: return "hover_stale_relative";
    case Mode::kHoverSolverRefused: return "hover_solver_refused";
  }
  return "unknown";
}

AvoidanceCore::AvoidanceCore(Params params)
    : params_((params.validate(), params)), solver_(orca::SolverParams{params.time_step_s, 1e-9}) {
  if (params_.passing_rule == PassingRule::kKeepRight) {
    keep_right_.emplace(params_.keep_right, params_.shape, params_.other_shape);
  }
}

bool AvoidanceCore::velocity_ok(const VelocitySample& s) const {
  return std::isfinite(s.stamp_s) && s.v_world_mps.allFinite() && s.v_world_mps.norm() <= params_.max_abs_velocity_mps;
}

bool AvoidanceCore::track_ok(const RelativeTrack& t) const {
  if (!t.p_rel_world_m.allFinite() || !t.v_rel_world_mps.allFinite() || !t.covariance.allFinite()) return false;
  if (t.p_rel_world_m.norm() > params_.max_abs_position_m) return false;
  // v_rel = v_j - v_i: up to twice an absurd single speed.
  if (t.v_rel_world_mps.norm() > 2.0 * params_.max_abs_velocity_mps) return false;
  if (!std::isfinite(t.age_s) || t.age_s < 0.0) return false;
  if ((t.covariance.diagonal().array() < 0.0).any()) return false;
  return true;
}

Ellipsoid AvoidanceCore::neighbor_shape(const RelativeTrack& t, const Vec3& p_rel_m) const {
  const Ellipsoid& fixed = params_.other_shape;
  if (!t.coasting || params_.coasting_margin_sigmas <= 0.0 || params_.coasting_margin_max_m <= 0.0) return fixed;
  // Standard deviations of the predicted position: the larger principal axis of the horizontal
  // block, and the vertical (the diagonal is >= 0, track_ok).
  const double a = t.covariance(0, 0), b = t.covariance(1, 1), c = t.covariance(0, 1);
  const double var_xy = 0.5 * (a + b) + std::sqrt(0.25 * (a - b) * (a - b) + c * c);
  const double k = params_.coasting_margin_sigmas, cap = params_.coasting_margin_max_m;
  const double grow_xy = std::min(cap, k * std::sqrt(std::max(0.0, var_xy)));
  const double grow_z = std::min(cap, k * std::sqrt(t.covariance(2, 2)));
  auto grown = [&](double s) { return Ellipsoid{fixed.radius_xy_m + s * grow_xy, fixed.half_height_m + s * grow_z}; };
  auto outside = [&](double s) {
    return geometry::normalized_distance(p_rel_m, geometry::minkowski_bound(params_.shape, grown(s))) >= 1.0;
  };
  if (outside(1.0)) return grown(1.0);
  if (!outside(0.0)) return fixed;
  // The normalised distance falls as the shape grows: the largest s in [0, 1) left outside.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (outside(mid) ? lo : hi) = mid;
  }
  return grown(lo);
}

bool AvoidanceCore::on_odometry(const VelocitySample& own) {
  if (!velocity_ok(own)) {
    ++counters_.dropped_bad_odometry;
    return false;
  }
  if (own_ && own.stamp_s < own_->stamp_s) {
    ++counters_.dropped_out_of_order;
    return false;
  }
  own_ = own;
  ++counters_.odometry_accepted;
  return true;
}

bool AvoidanceCore::on_preferred(const VelocitySample& preferred) {
  if (!velocity_ok(preferred)) {
    ++counters_.dropped_bad_preferred;
    return false;
  }
  if (preferred_ && preferred.stamp_s < preferred_->stamp_s) {
    ++counters_.dropped_out_of_order;
    return false;
  }
  preferred_ = preferred;
  ++counters_.preferred_accepted;
  return true;
}

bool AvoidanceCore::on_relative_states(const RelativeStates& states) {
  if (!std::isfinite(states.stamp_s)) {
    ++counters_.dropped_bad_relative;
    return false;
  }
  if (relative_ && states.stamp_s < relative_->stamp_s) {
    ++counters_.dropped_out_of_order;
    return false;
  }
  std::uint64_t bad_tracks = 0;
  for (const RelativeTrack& t : states.tracks) {
    if (!track_ok(t)) ++bad_tracks;
  }
  if (bad_tracks > 0) {  // refuse the whole set: see the header
    counters_.dropped_bad_tracks += bad_tracks;
    ++counters_.dropped_bad_relative;
    return false;
  }
  relative_ = states;
  ++counters_.relative_accepted;
  return true;
}

Decision AvoidanceCore::update(double now_s) {
  ++counters_.updates;
  Decision d;
  d.stamp_s = now_s;
  if (preferred_) d.preferred_velocity_mps = preferred_->v_world_mps;

  auto hover = [&](Mode m) {
    d.mode = m;
    d.cmd_velocity_mps = Vec3::Zero();
    d.feasible = false;
    d.neighbors.clear();
    ++counters_.hovers;
    return d;
  };
  if (!std::isfinite(now_s)) return hover(Mode::kHoverNoPreferred);
  if (!preferred_ || !fresh(now_s, preferred_->stamp_s, params_.preferred_deadline_s)) {
    return hover(Mode::kHoverNoPreferred);
  }
  if (!own_ || !fresh(now_s, own_->stamp_s, params_.odometry_deadline_s)) return hover(Mode::kHoverNoOdometry);
  if (!relative_ || !fresh(now_s, relative_->stamp_s, params_.relative_deadline_s)) {
    return hover(Mode::kHoverStaleRelative);
  }

  orca::AgentState self;
  self.velocity_mps = own_->v_world_mps;
  self.preferred_velocity_mps = preferred_->v_world_mps;
  self.shape = params_.shape;
  self.max_speed_mps = params_.max_speed_mps;
  self.time_horizon_s = params_.time_horizon_s;
  self.hold_vertical_velocity = params_.avoid_in_plane || params_.avoid_in_plane_always;
  self.hold_vertical_always = params_.avoid_in_plane_always;

  // When this command takes effect at the earliest (see the header): the data's time plus
  // the actuation delay, or now if the decision is later than that.
  const double act_s = std::max(relative_->stamp_s + params_.actuation_delay_s, now_s);
  const double lead_s = act_s - relative_->stamp_s;
  scratch_.clear();
  for (std::size_t k = 0; k < relative_->tracks.size(); ++k) {
    const RelativeTrack& t = relative_->tracks[k];
    orca::Neighbor nb;
    nb.p_rel_m = t.p_rel_world_m + t.v_rel_world_mps * lead_s;
    nb.v_rel_mps = t.v_rel_world_mps;
    nb.shape = neighbor_shape(t, nb.p_rel_m);
    nb.responsibility = params_.responsibility;
    nb.id = k;
    scratch_.push_back(nb);
  }
  std::vector<bool> keep_right_engaged;
  if (keep_right_) {
    encounter_scratch_.clear();
    for (std::size_t k = 0; k < scratch_.size(); ++k) {
      const RelativeTrack& t = relative_->tracks[k];
      encounter_scratch_.push_back({&t.drone, scratch_[k].p_rel_m, scratch_[k].v_rel_mps, &t.covariance});
    }
    KeepRightOutput kr = keep_right_->update(act_s, encounter_scratch_);
    counters_.keep_right_engagements += kr.new_engagements;
    keep_right_engaged = std::move(kr.engaged);
    self.preferred_velocity_mps += kr.bias_mps;
  }
  solver_.compute(self, scratch_, outcome_);
  if (outcome_.status == orca::Status::kInfeasible && self.preferred_velocity_mps != preferred_->v_world_mps) {
    // The ORCA set is empty whatever the objective: plain ORCA's least-violation command.
    self.preferred_velocity_mps = preferred_->v_world_mps;
    solver_.compute(self, scratch_, outcome_);
  }
  if (outcome_.status == orca::Status::kRefused || !outcome_.new_velocity_mps.allFinite()) {
    return hover(Mode::kHoverSolverRefused);
  }
  d.mode = Mode::kAvoiding;
  d.orca_preferred_velocity_mps = self.preferred_velocity_mps;
  d.cmd_velocity_mps = outcome_.new_velocity_mps;
  d.feasible = outcome_.feasible;
  d.vertical_held = outcome_.vertical_held;
  if (self.hold_vertical_velocity && !outcome_.vertical_held && !scratch_.empty()) ++counters_.vertical_released;
  d.largest_violation_mps = outcome_.largest_violation_mps;
  if (!d.feasible) ++counters_.infeasible;
  for (const orca::Constraint& c : outcome_.constraints) {
    const RelativeTrack& t = relative_->tracks[c.id];
    d.neighbors.push_back({t.drone, t.coasting, c, !keep_right_engaged.empty() && keep_right_engaged[c.id],
                           scratch_[c.id].shape.radius_xy_m - params_.other_shape.radius_xy_m});
  }
  return d;
}

}  // namespace orcamesh::avoidance
