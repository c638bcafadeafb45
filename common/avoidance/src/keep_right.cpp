#include "orcamesh/avoidance/keep_right.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "checks.hpp"

namespace orcamesh::avoidance {

using geometry::Vec3;

const char* to_string(PassingRule rule) {
  switch (rule) {
    case PassingRule::kPlain: return "plain";
    case PassingRule::kKeepRight: return "keep_right";
  }
  return "unknown";
}

std::optional<PassingRule> passing_rule_from_string(const std::string& name) {
  for (PassingRule r : {PassingRule::kPlain, PassingRule::kKeepRight}) {
    if (name == to_string(r)) return r;
  }
  return std::nullopt;
}

void KeepRightParams::validate() const {
  struct Range {
    const char* field;
    double value, lo, hi;
    bool lo_open;
  };
  const Range ranges[] = {
      {"bias_speed_mps", bias_speed_mps, 0.0, 2.0, true},   {"engage_time_s", engage_time_s, 0.0, 60.0, true},
      {"engage_miss", engage_miss, 1.0, 10.0, false},       {"target_miss", target_miss, 1.0, 10.0, false},
      {"bias_ramp", bias_ramp, 0.0, 5.0, true},
      {"min_closing_mps", min_closing_mps, 0.0, 10.0, true}, {"clear_side_m", clear_side_m, 0.0, 5.0, false},
      {"clear_side_sigmas", clear_side_sigmas, 0.0, 10.0, false}, {"release_hold_s", release_hold_s, 0.0, 10.0, true},
      {"closing_ref_mps", closing_ref_mps, 0.0, 10.0, false},   {"max_bias_scale", max_bias_scale, 1.0, 5.0, false},
  };
  for (const Range& r : ranges) {
    const bool ok = r.lo_open ? detail::in_range(r.value, r.lo, r.hi) : detail::in_closed(r.value, r.lo, r.hi);
    std::ostringstream rule;
    rule << "in " << (r.lo_open ? "(" : "[") << r.lo << ", " << r.hi << "]";
    detail::require(ok, "avoidance::KeepRightParams", r.field, rule.str(), r.value);
  }
  // The bias aims at a pass no wider than the conflict bound that engages it.
  detail::require(target_miss <= engage_miss, "avoidance::KeepRightParams", "target_miss",
                  "at most engage_miss", target_miss);
  // The largest bias, bias_speed_mps grown by max_bias_scale, stays within the bias's own range.
  detail::require(bias_speed_mps * max_bias_scale <= 2.0, "avoidance::KeepRightParams", "max_bias_scale",
                  "such that bias_speed_mps * max_bias_scale <= 2 m/s", max_bias_scale);
}

KeepRightRule::KeepRightRule(KeepRightParams params, geometry::Ellipsoid own_shape, geometry::Ellipsoid other_shape)
    : params_((params.validate(), params)), bound_(geometry::minkowski_bound(own_shape, other_shape)) {}

Vec3 KeepRightRule::right_of(const Vec3& p_rel_m) {
  const Vec3 horizontal(p_rel_m.x(), p_rel_m.y(), 0.0);
  const double len = horizontal.norm();
  if (!(len >= kMinHorizontalRange_m)) return Vec3::Zero();
  return (horizontal / len).cross(Vec3::UnitZ());
}

namespace {

// Where j is relative to i at the predicted closest approach (constant velocities), and when.
struct ClosestApproach {
  double t_s;
  Vec3 miss_m;
};

ClosestApproach closest_approach(const Vec3& p, const Vec3& v) {
  const double v_sq = v.squaredNorm();
  const double t = v_sq > 0.0 ? std::max(0.0, -p.dot(v) / v_sq) : 0.0;
  return {t, p + v * t};
}

}  // namespace

double KeepRightRule::weight(const EncounterEstimate& e) const {
  const Vec3 right = right_of(e.p_rel_m);
  const ClosestApproach ca = closest_approach(e.p_rel_m, e.v_rel_mps);
  if (ca.miss_m.dot(right) > 0.0) return 1.0;  // would pass on my right: veer
  const double n = geometry::normalized_distance(ca.miss_m, bound_);
  return std::clamp((params_.target_miss - n) / params_.bias_ramp, 0.0, 1.0);
}

bool KeepRightRule::engages(const EncounterEstimate& e) const {
  const Vec3 right = right_of(e.p_rel_m);
  if (right.isZero()) return false;  // 1. no horizontal line of sight
  const Vec3& p = e.p_rel_m;
  const Vec3& v = e.v_rel_mps;
  const double range = p.norm();
  if (-v.dot(p) < params_.min_closing_mps * range) return false;  // 2. not closing fast enough
  const auto [t_star, miss] = closest_approach(p, v);            // t_star > 0 after 2.
  if (t_star > params_.engage_time_s) return false;               // 3. too far ahead
  if (geometry::normalized_distance(miss, bound_) >= params_.engage_miss) return false;  // 4. no conflict
  // 5. Not clearly passing on this drone's right.
  const Mat6& P = *e.covariance;
  const double var = right.dot((P.block<3, 3>(0, 0) + t_star * (P.block<3, 3>(0, 3) + P.block<3, 3>(3, 0)) +
                                t_star * t_star * P.block<3, 3>(3, 3)) *
                               right);
  const double sigma = std::sqrt(std::max(0.0, var));
  return miss.dot(right) <= params_.clear_side_m + params_.clear_side_sigmas * sigma;
}

double KeepRightRule::bias_scale(const EncounterEstimate& e) const {
  if (params_.closing_ref_mps <= 0.0) return 1.0;
  const double range = e.p_rel_m.norm();
  if (!(range > 0.0)) return 1.0;
  const double closing = -e.v_rel_mps.dot(e.p_rel_m) / range;
  return std::clamp(closing / params_.closing_ref_mps, 1.0, params_.max_bias_scale);
}

KeepRightRule::Encounter& KeepRightRule::encounter(const std::string& drone) {
  for (Encounter& e : encounters_) {
    if (e.drone == drone) return e;
  }
  encounters_.push_back({drone, false, std::nullopt, false});
  return encounters_.back();
}

KeepRightOutput KeepRightRule::update(double now_s, std::span<const EncounterEstimate> estimates) {
  KeepRightOutput out;
  out.engaged.reserve(estimates.size());
  for (Encounter& e : encounters_) e.seen = false;
  Vec3 sum = Vec3::Zero();
  double largest_scale = 1.0;
  for (const EncounterEstimate& est : estimates) {
    Encounter& enc = encounter(*est.drone);
    enc.seen = true;
    if (!enc.engaged) {
      if (engages(est)) {
        enc.engaged = true;
        enc.separating_since_s.reset();
        ++out.new_engagements;
      }
    } else if (est.v_rel_mps.dot(est.p_rel_m) >= 0.0) {  // separating (or at the closest approach)
      if (!enc.separating_since_s) enc.separating_since_s = now_s;
      if (now_s - *enc.separating_since_s >= params_.release_hold_s) {
        enc.engaged = false;
        enc.separating_since_s.reset();
      }
    } else {
      enc.separating_since_s.reset();  // closing again: the encounter goes on
    }
    out.engaged.push_back(enc.engaged);
    if (enc.engaged) {
      const double wg = weight(est) * bias_scale(est);
      largest_scale = std::max(largest_scale, wg);
      sum += wg * right_of(est.p_rel_m);
    }
  }
  // Tracks the estimator no longer reports: their encounters are over.
  std::erase_if(encounters_, [](const Encounter& e) { return !e.seen; });
  out.bias_mps = params_.bias_speed_mps * sum / std::max(1.0, sum.norm() / largest_scale);
  return out;
}

bool KeepRightRule::engaged(const std::string& drone) const {
  for (const Encounter& e : encounters_) {
    if (e.drone == drone) return e.engaged;
  }
  return false;
}

}  // namespace orcamesh::avoidance
