#include "orcamesh/trial/digest.hpp"

#include <algorithm>

namespace orcamesh::trial {

std::pair<std::string, std::string> noncooperative_pair(const ExperimentSpec& spec) {
  std::string coop, other;
  for (const world::DroneSpec& d : spec.scenario.drones) {
    if (d.cooperative && coop.empty()) {
      coop = d.name;
    } else if (other.empty()) {
      other = d.name;
    }
  }
  return {coop, other};
}

double median_control_period(const scoring::DroneRecord& d) {
  std::vector<double> dt;
  for (std::size_t k = 1; k < d.commands.size(); ++k) dt.push_back(d.commands[k].stamp_s - d.commands[k - 1].stamp_s);
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

TrialDigest digest_trial(const ExperimentSpec& spec, const TrialResult& t) {
  TrialDigest g;
  g.error = scoring::score_estimate_error({t.record}, spec.error_bins);
  g.error.bins.clear();
  if (spec.kind != ExperimentKind::NonCooperative) return g;
  const auto [coop, other] = noncooperative_pair(spec);
  if (coop.empty() || other.empty()) return g;
  const scoring::DroneRecord& d = t.record.drone(coop);
  g.convergence_fit = scoring::fit_halving(scoring::correction_magnitudes(d, other), 0.02);
  g.control_period_s = median_control_period(d);
  for (const scoring::Correction& c : d.corrections) {
    if (c.target != other) continue;
    // The command sample at the same stamp (decisions are recorded together).
    double corr = 0.0;
    const auto it = std::lower_bound(d.commands.begin(), d.commands.end(), c.stamp_s,
                                     [](const scoring::CommandSample& s, double x) { return s.stamp_s < x; });
    if (it != d.commands.end() && it->stamp_s == c.stamp_s) corr = (it->v_command_mps - it->v_preferred_mps).norm();
    g.convergence.push_back({c.stamp_s, c.u_mps.norm(), c.in_velocity_obstacle, corr});
  }
  return g;
}

}  // namespace orcamesh::trial
