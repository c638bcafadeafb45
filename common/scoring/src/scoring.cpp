#include "orcamesh/scoring/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace orcamesh::scoring {
namespace {

// Durations are differences of sample stamps (1/30 s is not exact in binary): a run of exactly
// the minimum duration must count.
constexpr double kStampTolerance_s = 1e-9;

[[noreturn]] void bad(const char* where, const char* field, const std::string& why) {
  throw std::invalid_argument(std::string(where) + "." + field + ": " + why);
}

// Offset d scaled so that the Minkowski bound becomes the unit sphere.
Vec3 scaled(const Vec3& d, const Ellipsoid& m) {
  return Vec3(d.x() / m.radius_xy_m, d.y() / m.radius_xy_m, d.z() / m.half_height_m);
}

// Radial depth of offset d inside Minkowski bound m (<= 0 outside).
double radial_depth(const Vec3& d, const Ellipsoid& m) {
  const double len = d.norm();
  if (len < 1e-12) return std::min(m.radius_xy_m, m.half_height_m);
  const Vec3 dir = d / len;
  return 1.0 / scaled(dir, m).norm() - len;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void ErrorBinParams::validate() const {
  if (!std::isfinite(min_distance_m) || min_distance_m < 0.0) {
    bad("ErrorBinParams", "min_distance_m", "must be finite and >= 0");
  }
  if (!std::isfinite(bin_width_m) || bin_width_m <= 0.0) bad("ErrorBinParams", "bin_width_m", "must be finite and > 0");
  if (bin_count < 1) bad("ErrorBinParams", "bin_count", "must be >= 1");
}

EstimateErrorReport score_estimate_error(const std::vector<TrialRecord>& trials, const ErrorBinParams& params) {
  params.validate();
  EstimateErrorReport rep;
  for (const TrialRecord& trial : trials) {
    for (const DroneRecord& obs : trial.drones) {
      for (const RelativeEstimate& est : obs.estimates) {
        if (!std::isfinite(est.stamp_s) || !est.p_rel_m.allFinite()) {
          ++rep.non_finite;
          continue;
        }
        if (!est.measured && !params.include_coasting) {
          ++rep.coasting_skipped;
          continue;
        }
        const DroneRecord* tgt = nullptr;
        for (const DroneRecord& d : trial.drones) {
          if (d.name == est.target) tgt = &d;
        }
        if (tgt == nullptr || tgt == &obs) {
          ++rep.unknown_target;
          continue;
        }
        const auto pa = obs.truth.at(est.stamp_s);
        const auto pb = tgt->truth.at(est.stamp_s);
        if (!pa || !pb) {
          ++rep.outside_truth;
          continue;
        }
        const Vec3 p_true = pb->p_world_m - pa->p_world_m;
        const double dist = p_true.norm();
        if (!error_bin_of(dist, params)) {
          ++rep.beyond_bins;
          continue;
        }
        const Vec3 e = est.p_rel_m - p_true;
        ++rep.used;
        rep.samples.push_back({obs.name, est.target, est.stamp_s, dist, e.dot(p_true / dist), e});
      }
    }
  }
  bin_estimate_errors(rep, params);
  return rep;
}

std::optional<std::size_t> error_bin_of(double true_distance_m, const ErrorBinParams& params) {
  const double rel = (true_distance_m - params.min_distance_m) / params.bin_width_m;
  if (!(true_distance_m >= 1e-9) || rel < 0.0 || rel >= static_cast<double>(params.bin_count)) return std::nullopt;
  return static_cast<std::size_t>(rel);
}

void bin_estimate_errors(EstimateErrorReport& rep, const ErrorBinParams& params) {
  params.validate();
  struct Acc {
    std::size_t n = 0;
    double sum_los = 0.0, sum_los2 = 0.0, sum_norm = 0.0;
    Vec3 sum_e = Vec3::Zero();
    double sum_e2 = 0.0;
  };
  std::vector<Acc> acc(params.bin_count);
  for (const ErrorSample& s : rep.samples) {
    const auto k = error_bin_of(s.true_distance_m, params);
    if (!k) throw std::invalid_argument("bin_estimate_errors: a sample's true distance is outside the bins");
    Acc& a = acc[*k];
    ++a.n;
    a.sum_los += s.los_error_m;
    a.sum_los2 += s.los_error_m * s.los_error_m;
    a.sum_norm += s.error_m.norm();
    a.sum_e += s.error_m;
    a.sum_e2 += s.error_m.squaredNorm();
  }
  rep.bins.assign(params.bin_count, ErrorBin{});
  for (std::size_t k = 0; k < params.bin_count; ++k) {
    ErrorBin& b = rep.bins[k];
    b.lo_m = params.min_distance_m + static_cast<double>(k) * params.bin_width_m;
    b.hi_m = b.lo_m + params.bin_width_m;
    const Acc& a = acc[k];
    b.count = a.n;
    if (a.n == 0) continue;
    const double n = static_cast<double>(a.n);
    b.mean_los_m = a.sum_los / n;
    b.std_los_m = std::sqrt(std::max(0.0, a.sum_los2 / n - b.mean_los_m * b.mean_los_m));
    b.mean_error_m = a.sum_e / n;
    b.bias_norm_m = b.mean_error_m.norm();
    b.mean_norm_m = a.sum_norm / n;
    b.std_total_m = std::sqrt(std::max(0.0, a.sum_e2 / n - b.mean_error_m.squaredNorm()));
  }
}

// ---------------------------------------------------------------------------------------------

SeparationReport score_separation(const DroneRecord& a, const DroneRecord& b) {
  if (a.truth.empty() || b.truth.empty()) {
    throw std::invalid_argument("score_separation: no truth for " + (a.truth.empty() ? a.name : b.name));
  }
  const double t_lo = std::max(a.truth.start_s(), b.truth.start_s());
  const double t_hi = std::min(a.truth.end_s(), b.truth.end_s());
  if (t_lo > t_hi) {
    throw std::invalid_argument("score_separation: truths of " + a.name + " and " + b.name + " do not overlap in time");
  }
  const Ellipsoid m = geometry::minkowski_bound(a.shape, b.shape);

  // Union grid of both stamps in the common span: the relative offset is linear on each cell.
  std::vector<double> grid;
  for (const TruthSample& s : a.truth.samples()) {
    if (s.stamp_s >= t_lo && s.stamp_s <= t_hi) grid.push_back(s.stamp_s);
  }
  for (const TruthSample& s : b.truth.samples()) {
    if (s.stamp_s >= t_lo && s.stamp_s <= t_hi) grid.push_back(s.stamp_s);
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  std::vector<Vec3> d(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    d[k] = b.truth.at(grid[k])->p_world_m - a.truth.at(grid[k])->p_world_m;
  }

  SeparationReport rep;
  rep.samples = grid.size();
  rep.min_center_distance_m = std::numeric_limits<double>::infinity();
  rep.min_normalized_distance = std::numeric_limits<double>::infinity();
  auto consider = [&](double t, const Vec3& off) {
    const double c = off.norm();
    const double n = scaled(off, m).norm();
    if (c < rep.min_center_distance_m) {
      rep.min_center_distance_m = c;
      rep.min_center_distance_s = t;
    }
    if (n < rep.min_normalized_distance) {
      rep.min_normalized_distance = n;
      rep.min_normalized_distance_s = t;
    }
    if (n < 1.0) {
      const double depth = radial_depth(off, m);
      if (!rep.collision || depth > rep.max_depth_m) {
        rep.max_depth_m = depth;
        rep.max_depth_s = t;
      }
      if (!rep.collision) {
        rep.collision = true;
        rep.first_contact_s = t;
      }
    }
  };

  consider(grid[0], d[0]);
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    const double t0 = grid[k], dt = grid[k + 1] - grid[k];
    const Vec3 dd = d[k + 1] - d[k];
    // Centre distance minimum on the cell.
    const double dd2 = dd.squaredNorm();
    if (dd2 > 0.0) {
      const double s = std::clamp(-d[k].dot(dd) / dd2, 0.0, 1.0);
      if (s > 0.0 && s < 1.0) {
        const Vec3 off = d[k] + s * dd;
        if (off.norm() < rep.min_center_distance_m) {
          rep.min_center_distance_m = off.norm();
          rep.min_center_distance_s = t0 + s * dt;
        }
      }
    }
    // n^2(s) = A s^2 + B s + C0, with q = scaled offset.
    const Vec3 q0 = scaled(d[k], m), dq = scaled(dd, m);
    const double A = dq.squaredNorm(), B = 2.0 * q0.dot(dq), C0 = q0.squaredNorm();
    if (A > 0.0) {
      // Entry into contact: first root of n^2 = 1 in (0, 1], when the cell starts outside.
      const double disc = B * B - 4.0 * A * (C0 - 1.0);
      if (disc > 0.0) {
        const double r = std::sqrt(disc);
        const double s1 = std::max(0.0, (-B - r) / (2.0 * A));
        const double s2 = std::min(1.0, (-B + r) / (2.0 * A));
        if (s2 > s1) {
          rep.contact_duration_s += (s2 - s1) * dt;
          if (!rep.collision) {
            rep.collision = true;
            rep.first_contact_s = t0 + s1 * dt;
            rep.max_depth_m = 0.0;
            rep.max_depth_s = rep.first_contact_s;
          }
        }
      }
      const double s = std::clamp(-B / (2.0 * A), 0.0, 1.0);
      if (s > 0.0 && s < 1.0) consider(t0 + s * dt, d[k] + s * dd);
    } else if (C0 < 1.0) {
      rep.contact_duration_s += dt;  // resting in contact over the whole cell
    }
    consider(grid[k + 1], d[k + 1]);
  }
  return rep;
}

// ---------------------------------------------------------------------------------------------

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Smooth: return "smooth";
    case Outcome::ReciprocalDance: return "reciprocal_dance";
    case Outcome::OneNonCooperative: return "one_noncooperative";
    case Outcome::BothNonCooperative: return "both_noncooperative";
  }
  return "unknown";
}

void OutcomeParams::validate() const {
  if (min_measured_estimates < 1) bad("OutcomeParams", "min_measured_estimates", "must be >= 1");
  if (!std::isfinite(u_active_mps) || u_active_mps <= 0.0) bad("OutcomeParams", "u_active_mps", "must be finite and > 0");
  if (!std::isfinite(min_cosine) || min_cosine < 0.0 || min_cosine >= 1.0) {
    bad("OutcomeParams", "min_cosine", "must be in [0, 1)");
  }
  if (!std::isfinite(min_dance_duration_s) || min_dance_duration_s < 0.0) {
    bad("OutcomeParams", "min_dance_duration_s", "must be finite and >= 0");
  }
  if (!std::isfinite(max_hold_s) || max_hold_s <= 0.0) bad("OutcomeParams", "max_hold_s", "must be finite and > 0");
}

namespace {

std::size_t measured_count(const DroneRecord& obs, const std::string& target) {
  std::size_t n = 0;
  for (const RelativeEstimate& e : obs.estimates) {
    if (e.target == target && e.measured && std::isfinite(e.stamp_s) && e.p_rel_m.allFinite()) ++n;
  }
  return n;
}

// Corrections of obs for target, sorted, one per stamp (the last one published wins).
std::vector<Correction> corrections_for(const DroneRecord& obs, const std::string& target) {
  std::vector<Correction> out;
  for (const Correction& c : obs.corrections) {
    if (c.target == target && std::isfinite(c.stamp_s) && c.u_mps.allFinite() && c.push_mps.allFinite()) {
      out.push_back(c);
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Correction& x, const Correction& y) { return x.stamp_s < y.stamp_s; });
  std::vector<Correction> uniq;
  for (const Correction& c : out) {
    if (!uniq.empty() && uniq.back().stamp_s == c.stamp_s) {
      uniq.back() = c;
    } else {
      uniq.push_back(c);
    }
  }
  return uniq;
}

// Latest correction at or before t, held at most max_hold.
std::optional<Vec3> held(const std::vector<Correction>& cs, double t, double max_hold) {
  const auto it = std::upper_bound(cs.begin(), cs.end(), t,
                                   [](double tt, const Correction& c) { return tt < c.stamp_s; });
  if (it == cs.begin()) return std::nullopt;
  const Correction& c = *(it - 1);
  if (t - c.stamp_s > max_hold) return std::nullopt;
  return c.push_mps;
}

}  // namespace

PairOutcome score_pair(const TrialRecord& trial, const std::string& a_name, const std::string& b_name,
                       const OutcomeParams& params) {
  params.validate();
  const DroneRecord& a = trial.drone(a_name);
  const DroneRecord& b = trial.drone(b_name);
  PairOutcome out;
  out.a = a_name;
  out.b = b_name;
  out.separation = score_separation(a, b);
  out.a_measured = measured_count(a, b_name);
  out.b_measured = measured_count(b, a_name);
  out.a_tracked_b = out.a_measured >= params.min_measured_estimates;
  out.b_tracked_a = out.b_measured >= params.min_measured_estimates;

  const std::vector<Correction> ua = corrections_for(a, b_name);
  const std::vector<Correction> ub = corrections_for(b, a_name);
  std::vector<double> grid;
  for (const Correction& c : ua) grid.push_back(c.stamp_s);
  for (const Correction& c : ub) grid.push_back(c.stamp_s);
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  double run_start = 0.0;
  bool in_run = false;
  double run_last = 0.0;
  out.min_u_dot = 0.0;
  out.max_u_dot = 0.0;
  bool any_dot = false;
  auto close_run = [&](double end_t) {
    const double len = end_t - run_start;
    if (len > out.longest_same_side_s) {
      out.longest_same_side_s = len;
      out.dance_start_s = run_start;
    }
    in_run = false;
  };

  for (std::size_t k = 0; k < grid.size(); ++k) {
    const double t = grid[k];
    // Length this grid point stands for: up to the next point, at most max_hold.
    const double next = (k + 1 < grid.size()) ? grid[k + 1] : t;
    const double cell = std::min(next - t, params.max_hold_s);
    bool same_side = false;
    const auto va = held(ua, t, params.max_hold_s);
    const auto vb = held(ub, t, params.max_hold_s);
    if (va && vb && va->norm() >= params.u_active_mps && vb->norm() >= params.u_active_mps) {
      out.avoided = true;
      out.both_avoiding_s += cell;
      Vec3 xa = *va, xb = *vb;
      bool testable = true;
      if (params.test == DanceTest::Lateral) {
        const auto pa = a.truth.at(t);
        const auto pb = b.truth.at(t);
        if (pa && pb && (pb->p_world_m - pa->p_world_m).norm() > 1e-9) {
          const Vec3 los = (pb->p_world_m - pa->p_world_m).normalized();
          xa -= xa.dot(los) * los;
          xb -= xb.dot(los) * los;
        } else {
          testable = false;
        }
      }
      const double na = xa.norm(), nb = xb.norm();
      if (testable && na > 0.0 && nb > 0.0) {
        const double cosine = xa.dot(xb) / (na * nb);
        if (!any_dot) {
          out.min_u_dot = out.max_u_dot = cosine;
          any_dot = true;
        }
        out.min_u_dot = std::min(out.min_u_dot, cosine);
        out.max_u_dot = std::max(out.max_u_dot, cosine);
        same_side = cosine > params.min_cosine;
      }
    }
    if (same_side) {
      out.same_side_s += cell;
      if (!in_run) {
        in_run = true;
        run_start = t;
      }
      run_last = t;
    } else if (in_run) {
      close_run(std::min(t, run_last + params.max_hold_s));
    }
  }
  if (in_run) close_run(run_last);

  if (!out.a_tracked_b && !out.b_tracked_a) {
    out.outcome = Outcome::BothNonCooperative;
  } else if (!out.a_tracked_b || !out.b_tracked_a) {
    out.outcome = Outcome::OneNonCooperative;
  } else if (out.longest_same_side_s > 0.0 &&
             out.longest_same_side_s >= params.min_dance_duration_s - kStampTolerance_s) {
    out.outcome = Outcome::ReciprocalDance;
  } else {
    out.outcome = Outcome::Smooth;
  }
  return out;
}

std::vector<PairOutcome> score_trial(const TrialRecord& trial, const OutcomeParams& params) {
  std::vector<PairOutcome> out;
  for (std::size_t i = 0; i < trial.drones.size(); ++i) {
    for (std::size_t j = i + 1; j < trial.drones.size(); ++j) {
      out.push_back(score_pair(trial, trial.drones[i].name, trial.drones[j].name, params));
    }
  }
  return out;
}

std::size_t OutcomeTable::total_collisions() const {
  return collisions[0] + collisions[1] + collisions[2] + collisions[3];
}

double OutcomeTable::percent(Outcome o) const {
  if (total == 0) return 0.0;
  return 100.0 * static_cast<double>(count[static_cast<int>(o)]) / static_cast<double>(total);
}

OutcomeTable tabulate(const std::vector<PairOutcome>& outcomes) {
  OutcomeTable t;
  for (const PairOutcome& p : outcomes) {
    const int k = static_cast<int>(p.outcome);
    ++t.total;
    ++t.count[k];
    if (p.separation.collision) ++t.collisions[k];
  }
  return t;
}

// ---------------------------------------------------------------------------------------------

HalvingFit fit_halving(std::vector<TimedValue> mags, double floor) {
  if (!std::isfinite(floor) || floor <= 0.0) throw std::invalid_argument("fit_halving.floor: must be finite and > 0");
  mags.erase(std::remove_if(mags.begin(), mags.end(),
                            [](const TimedValue& v) { return !std::isfinite(v.t_s) || !std::isfinite(v.value); }),
             mags.end());
  std::stable_sort(mags.begin(), mags.end(), [](const TimedValue& x, const TimedValue& y) { return x.t_s < y.t_s; });
  HalvingFit fit;
  if (mags.empty()) return fit;
  std::size_t peak = 0;
  for (std::size_t k = 1; k < mags.size(); ++k) {
    if (mags[k].value > mags[peak].value) peak = k;
  }
  fit.t0_s = mags[peak].t_s;
  std::vector<double> xs, ys;
  for (std::size_t k = peak; k < mags.size() && mags[k].value >= floor; ++k) {
    xs.push_back(mags[k].t_s - fit.t0_s);
    ys.push_back(std::log2(mags[k].value));
  }
  fit.used = xs.size();
  if (xs.size() < 3) return fit;
  const double n = static_cast<double>(xs.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    mx += xs[k];
    my += ys[k];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    sxx += (xs[k] - mx) * (xs[k] - mx);
    sxy += (xs[k] - mx) * (ys[k] - my);
    syy += (ys[k] - my) * (ys[k] - my);
  }
  if (sxx <= 0.0) return fit;
  const double slope = sxy / sxx;
  const double intercept = my - slope * mx;
  fit.amplitude = std::exp2(intercept);
  fit.r2 = syy > 0.0 ? (sxy * sxy) / (sxx * syy) : 1.0;
  if (slope >= 0.0) {
    fit.halving_time_s = std::numeric_limits<double>::infinity();
    return fit;
  }
  fit.halving_time_s = -1.0 / slope;
  fit.ok = true;
  return fit;
}

std::vector<TimedValue> correction_magnitudes(const DroneRecord& observer, const std::string& target) {
  std::vector<TimedValue> out;
  for (const Correction& c : corrections_for(observer, target)) {
    out.push_back({c.stamp_s, c.in_velocity_obstacle ? c.u_mps.norm() : 0.0});
  }
  return out;
}

}  // namespace orcamesh::scoring
