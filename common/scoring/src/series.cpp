#include "orcamesh/scoring/series.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orcamesh::scoring {

Trajectory::Trajectory(std::vector<TruthSample> samples) {
  std::vector<TruthSample> ok;
  ok.reserve(samples.size());
  for (const TruthSample& s : samples) {
    if (std::isfinite(s.stamp_s) && s.p_world_m.allFinite() && s.v_world_mps.allFinite()) {
      ok.push_back(s);
    } else {
      ++rejected_;
    }
  }
  std::stable_sort(ok.begin(), ok.end(),
                   [](const TruthSample& x, const TruthSample& y) { return x.stamp_s < y.stamp_s; });
  samples_.reserve(ok.size());
  for (const TruthSample& s : ok) {
    if (!samples_.empty() && s.stamp_s <= samples_.back().stamp_s) {
      ++rejected_;
      continue;
    }
    samples_.push_back(s);
  }
}

double Trajectory::start_s() const {
  if (samples_.empty()) throw std::logic_error("Trajectory::start_s: empty trajectory");
  return samples_.front().stamp_s;
}

double Trajectory::end_s() const {
  if (samples_.empty()) throw std::logic_error("Trajectory::end_s: empty trajectory");
  return samples_.back().stamp_s;
}

std::optional<TruthSample> Trajectory::at(double t_s) const {
  if (samples_.empty() || !std::isfinite(t_s) || t_s < samples_.front().stamp_s ||
      t_s > samples_.back().stamp_s) {
    return std::nullopt;
  }
  const auto hi = std::lower_bound(samples_.begin(), samples_.end(), t_s,
                                   [](const TruthSample& s, double t) { return s.stamp_s < t; });
  if (hi->stamp_s == t_s || hi == samples_.begin()) return *hi;
  const TruthSample& b = *hi;
  const TruthSample& a = *(hi - 1);
  const double w = (t_s - a.stamp_s) / (b.stamp_s - a.stamp_s);
  TruthSample out;
  out.stamp_s = t_s;
  out.p_world_m = a.p_world_m + w * (b.p_world_m - a.p_world_m);
  out.v_world_mps = a.v_world_mps + w * (b.v_world_mps - a.v_world_mps);
  return out;
}

Vec3 correction_push(const Vec3& plane_point_mps, const Vec3& plane_normal, const Vec3& v_preferred_mps) {
  if (!plane_point_mps.allFinite() || !plane_normal.allFinite() || !v_preferred_mps.allFinite()) {
    return Vec3::Zero();
  }
  const double depth = plane_normal.dot(plane_point_mps - v_preferred_mps);
  return depth > 0.0 ? Vec3(depth * plane_normal) : Vec3::Zero();
}

const DroneRecord& TrialRecord::drone(const std::string& name) const {
  for (const DroneRecord& d : drones) {
    if (d.name == name) return d;
  }
  throw std::out_of_range("TrialRecord: no drone named '" + name + "'");
}

}  // namespace orcamesh::scoring
