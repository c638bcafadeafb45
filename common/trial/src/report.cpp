#include "orcamesh/trial/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace orcamesh::trial {
namespace {

using scoring::Outcome;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::ofstream open_out(const std::filesystem::path& p, std::vector<std::string>& written) {
  std::ofstream out(p);
  if (!out) throw std::runtime_error("write_report: cannot write " + p.string());
  out.precision(9);
  written.push_back(p.string());
  return out;
}

static void write_trajectory_file(const TrialResult& t, const std::filesystem::path& p, std::vector<std::string>& written) {
  std::ofstream out = open_out(p, written);
  out << "trial,seed,kind,drone,target,t_s,x_m,y_m,z_m,ux_mps,uy_mps,uz_mps\n";
  for (const scoring::DroneRecord& d : t.record.drones) {
    for (const scoring::TruthSample& s : d.truth.samples()) {
      out << t.index << ',' << t.seed << ",truth," << d.name << ",," << s.stamp_s << ',' << s.p_world_m.x() << ','
          << s.p_world_m.y() << ',' << s.p_world_m.z() << ",,,\n";
    }
    for (const scoring::Correction& c : d.corrections) {
      const auto p_at = d.truth.at(c.stamp_s);
      if (!p_at) continue;
      out << t.index << ',' << t.seed << ",push," << d.name << ',' << c.target << ',' << c.stamp_s << ','
          << p_at->p_world_m.x() << ',' << p_at->p_world_m.y() << ',' << p_at->p_world_m.z() << ',' << c.push_mps.x()
          << ',' << c.push_mps.y() << ',' << c.push_mps.z() << '\n';
    }
  }
}

}  // namespace

std::string trajectory_csv_path_written(const TrialResult& t, const std::string& path) {
  std::vector<std::string> written;
  write_trajectory_file(t, path, written);
  return written.front();
}

std::string table1_markdown(const BatchResult& b) {
  const scoring::OutcomeTable& t = b.table;
  std::ostringstream os;
  const std::string ours = std::string("ours, ") + to_string(b.mode);
  os << "| Behaviour | Trials (" << ours << ") | % (ours) | Collisions (ours) | Trials (paper) | % (paper) | Collisions (paper) |\n";
  os << "|---|---:|---:|---:|---:|---:|---:|\n";
  struct Row {
    const char* name;
    Outcome o;
    std::size_t paper_n;
    double paper_pct;
  };
  const Row rows[] = {
      {"Reciprocal dance", Outcome::ReciprocalDance, PaperTable::dance, PaperTable::dance_pct},
      {"One non-cooperative", Outcome::OneNonCooperative, PaperTable::one_noncooperative,
       PaperTable::one_noncooperative_pct},
      {"Both non-cooperative", Outcome::BothNonCooperative, PaperTable::both_noncooperative,
       PaperTable::both_noncooperative_pct},
      {"Collision avoidance (smooth)", Outcome::Smooth, PaperTable::smooth, PaperTable::smooth_pct},
  };
  for (const Row& r : rows) {
    const int k = static_cast<int>(r.o);
    os << "| " << r.name << " | " << t.count[k] << " | " << fmt("%.1f %%", t.percent(r.o)) << " | " << t.collisions[k]
       << " | " << r.paper_n << " | " << fmt("%.1f %%", r.paper_pct) << " | 0 |\n";
  }
  os << "| **Total** | " << t.total << " | " << (t.total ? "100 %" : "0 %") << " | " << t.total_collisions() << " | "
     << PaperTable::total << " | 100 % | " << PaperTable::collisions << " |\n";
  return os.str();
}

std::string error_bins_markdown(const scoring::EstimateErrorReport& r) {
  std::ostringstream os;
  os << "| true distance (m) | estimates | mean LOS error (m) | std LOS (m) | bias norm (m) | mean abs error (m) | "
        "total std (m) |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const scoring::ErrorBin& e : r.bins) {
    if (e.count == 0) continue;
    os << "| " << fmt("%.1f", e.lo_m) << "–" << fmt("%.1f", e.hi_m) << " | " << e.count << " | "
       << fmt("%+.3f", e.mean_los_m) << " | " << fmt("%.3f", e.std_los_m) << " | " << fmt("%.3f", e.bias_norm_m)
       << " | " << fmt("%.3f", e.mean_norm_m) << " | " << fmt("%.3f", e.std_total_m) << " |\n";
  }
  os << "\n" << r.used << " estimates matched; " << r.outside_truth << " without truth at their stamp, "
     << r.beyond_bins << " beyond the bins, " << r.coasting_skipped << " coasting (not measured) skipped.\n";
  return os.str();
}

std::optional<std::size_t> first_trial_with(const BatchResult& b, Outcome o) {
  for (const TrialResult& t : b.trials) {
    if (!t.error.empty() || t.pairs.empty()) continue;
    if (t.pairs.front().outcome == o && !t.pairs.front().separation.collision) return t.index;
  }
  return std::nullopt;
}

std::string summary_markdown(const BatchResult& b) {
  const ExperimentSpec& s = b.spec;
  std::ostringstream os;
  os << "## " << s.name << " (" << to_string(s.kind) << ", " << to_string(b.mode) << ")\n\n";
  std::uint64_t seed_lo = s.first_seed, seed_hi = s.first_seed;
  for (std::size_t i = 0; i < b.trials.size(); ++i) {
    seed_lo = i == 0 ? b.trials[i].seed : std::min(seed_lo, b.trials[i].seed);
    seed_hi = i == 0 ? b.trials[i].seed : std::max(seed_hi, b.trials[i].seed);
  }
  os << "Scenario `" << std::filesystem::path(s.scenario_path).filename().string() << "`, " << b.trials.size()
     << " trials " << to_string(b.mode) << ", seeds " << seed_lo << "–" << seed_hi << ", "
     << fmt("%.1f", b.simulated_time_s) << " s simulated in " << fmt("%.1f", b.wall_time_s) << " s wall time";
  if (b.shards > 1) os << " (the sum of " << b.shards << " shards)";
  if (b.failed) os << ", **" << b.failed << " trials failed**";
  os << ".\n\n";
  std::size_t world_collisions = 0;
  for (const TrialResult& t : b.trials) world_collisions += t.world_collisions.size();

  if (s.kind == ExperimentKind::HeadOn) {
    os << table1_markdown(b) << "\n";
    os << "Collisions reported by the simulator itself: " << world_collisions << ".\n\n";
    double min_sep = std::numeric_limits<double>::infinity(), min_n = min_sep;
    for (const scoring::PairOutcome& p : b.pairs) {
      min_sep = std::min(min_sep, p.separation.min_center_distance_m);
      min_n = std::min(min_n, p.separation.min_normalized_distance);
    }
    if (!b.pairs.empty()) {
      os << "Smallest true centre distance over all trials: " << fmt("%.3f", min_sep)
         << " m; smallest normalised ellipsoid distance: " << fmt("%.3f", min_n) << " (1 = contact).\n\n";
    }
  } else if (s.kind == ExperimentKind::NonCooperative) {
    const auto [coop, other] = noncooperative_pair(s);
    std::vector<double> halvings, periods;
    std::size_t ok = 0;
    for (std::size_t i = 0; i < b.trials.size(); ++i) {
      if (!b.trials[i].error.empty() || coop.empty() || other.empty()) continue;
      const TrialDigest& g = b.digests.at(i);
      if (g.convergence_fit.ok) {
        ++ok;
        halvings.push_back(g.convergence_fit.halving_time_s);
      }
      periods.push_back(g.control_period_s);
    }
    auto median = [](std::vector<double> v) {
      if (v.empty()) return std::nan("");
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    const double k = s.scenario.dynamics.velocity_gain_per_s + s.scenario.dynamics.drag_per_s;
    os << "Cooperative `" << coop << "` against non-cooperative `" << other << "`. Collisions: "
       << b.table.total_collisions() << " of " << b.table.total << " (simulator: " << world_collisions << ").\n\n";
    os << "| quantity | value |\n|---|---:|\n";
    os << "| trials with a decay fit | " << ok << " of " << b.trials.size() << " |\n";
    os << "| fitted halving time of abs(u), median (s) | " << fmt("%.3f", median(halvings)) << " |\n";
    os << "| control period Δt, median (s): the paper's 2^(-t/Δt) law | " << fmt("%.4f", median(periods)) << " |\n";
    os << "| acceleration-limited law e^(-k t/2), k = " << fmt("%.2f", k) << " 1/s: halving time (s) | "
       << fmt("%.3f", 2.0 * std::log(2.0) / k) << " |\n\n";
    os << "The paper's 2^(-t/Δt) assumes the vehicle takes each new velocity at once; with the "
          "AR.Drone's lag the paper's own second law, e^(-k t/2), applies (Sec. III-B).\n\n";
  }
  os << "### Estimate error vs true distance\n\n" << error_bins_markdown(b.error) << "\n";
  return os.str();
}

std::vector<std::string> write_report(const BatchResult& b, const std::string& dir_s) {
  const std::filesystem::path dir(dir_s);
  std::filesystem::create_directories(dir);
  std::vector<std::string> written;
  {
    std::ofstream out = open_out(dir / "summary.md", written);
    out << summary_markdown(b);
  }
  {
    // What was flown, for the suite's table (common/trial/tools/suite_table.py).
    const ExperimentSpec& s = b.spec;
    std::ofstream out = open_out(dir / "experiment.csv", written);
    out << "name,geometry,sensing,cameras,active_yaw,avoidance,drones,traffic,first_seed,trials,mode\n"
        << s.name << ',' << s.geometry << ',' << sensing_label(s) << ',' << world::rig_of(s.scenario).size() << ','
        << (s.pipeline.active_yaw ? 1 : 0) << ',' << avoidance_label(s) << ',' << s.scenario.drones.size() << ','
        << (s.traffic.enabled ? 1 : 0) << ',' << s.first_seed << ',' << b.trials.size() << ',' << to_string(b.mode)
        << '\n';
  }
  {
    std::ofstream out = open_out(dir / "outcomes.csv", written);
    out << "trial,seed,a,b,outcome,collision,first_contact_s,max_depth_m,min_center_distance_m,"
           "min_normalized_distance,a_measured,b_measured,avoided,both_avoiding_s,same_side_s,longest_same_side_s,"
           "dance_start_s,min_cos,max_cos,world_collisions,frames,detections,sim_s,wall_s,error,mode\n";
    const std::string mode = b.mode == BatchMode::Mesh ? "mesh" : "in_process";
    for (const TrialResult& t : b.trials) {
      if (!t.error.empty()) {
        std::string e = t.error;
        for (char& c : e) {
          if (c == '"' || c == '\n' || c == '\r') c = '\'';
        }
        out << t.index << ',' << t.seed << ",,,failed,,,,,,,,,,,,,,,,,,,,\"" << e << "\"," << mode << "\n";
        continue;
      }
      for (const scoring::PairOutcome& p : t.pairs) {
        const scoring::SeparationReport& s = p.separation;
        out << t.index << ',' << t.seed << ',' << p.a << ',' << p.b << ',' << scoring::to_string(p.outcome) << ','
            << (s.collision ? 1 : 0) << ',' << (s.collision ? s.first_contact_s : 0.0) << ',' << s.max_depth_m << ','
            << s.min_center_distance_m << ',' << s.min_normalized_distance << ',' << p.a_measured << ','
            << p.b_measured << ',' << (p.avoided ? 1 : 0) << ',' << p.both_avoiding_s << ',' << p.same_side_s << ','
            << p.longest_same_side_s << ',' << p.dance_start_s << ',' << p.min_u_dot << ',' << p.max_u_dot << ','
            << t.world_collisions.size() << ',' << t.stats.frames << ',' << t.stats.detections << ','
            << t.stats.simulated_s << ',' << t.stats.wall_s << ",," << mode << "\n";
      }
    }
  }
  {
    std::ofstream out = open_out(dir / "pilot_cost.csv", written);
    out << "trial,drone,detour_m,time_lost_s\n";
    for (std::size_t i = 0; i < b.trials.size(); ++i) {
      for (const PilotCost& c : b.digests.at(i).pilot_costs) {
        out << b.trials[i].index << ',' << c.drone << ',' << c.detour_m << ',' << c.time_lost_s << '\n';
      }
    }
  }
  {
    std::ofstream out = open_out(dir / "error_bins.csv", written);
    out << "lo_m,hi_m,count,mean_los_m,std_los_m,bias_norm_m,mean_norm_m,std_total_m\n";
    for (const scoring::ErrorBin& e : b.error.bins) {
      out << e.lo_m << ',' << e.hi_m << ',' << e.count << ',' << e.mean_los_m << ',' << e.std_los_m << ','
          << e.bias_norm_m << ',' << e.mean_norm_m << ',' << e.std_total_m << '\n';
    }
  }
  if (b.spec.kind == ExperimentKind::ErrorVsDistance) {
    std::ofstream out = open_out(dir / "error_samples.csv", written);
    out << "observer,target,t_s,true_distance_m,los_error_m,ex_m,ey_m,ez_m\n";
    for (const scoring::ErrorSample& e : b.error.samples) {
      out << e.observer << ',' << e.target << ',' << e.stamp_s << ',' << e.true_distance_m << ',' << e.los_error_m
          << ',' << e.error_m.x() << ',' << e.error_m.y() << ',' << e.error_m.z() << '\n';
    }
  }
  if (b.spec.kind == ExperimentKind::HeadOn) {
    // first_trial_with gives the experiment's trial index; trials[i].index need not be i.
    auto by_index = [&](std::size_t k) -> const TrialResult& {
      for (const TrialResult& t : b.trials) {
        if (t.index == k) return t;
      }
      throw std::logic_error("write_report: no trial " + std::to_string(k));
    };
    // A batch merged from shards has no records: shard.hpp copies the shard's file instead.
    if (const auto k = first_trial_with(b, Outcome::ReciprocalDance); k && !by_index(*k).record.drones.empty()) {
      write_trajectory_file(by_index(*k), dir / "trajectory_dance.csv", written);
    }
    if (const auto k = first_trial_with(b, Outcome::Smooth); k && !by_index(*k).record.drones.empty()) {
      write_trajectory_file(by_index(*k), dir / "trajectory_smooth.csv", written);
    }
  }
  if (b.spec.kind == ExperimentKind::NonCooperative) {
    const auto [coop, other] = noncooperative_pair(b.spec);
    std::ofstream out = open_out(dir / "convergence.csv", written);
    out << "trial,t_s,u_norm_mps,in_velocity_obstacle,correction_norm_mps\n";
    std::ofstream fit = open_out(dir / "convergence_fit.csv", written);
    fit << "trial,ok,t0_s,amplitude_mps,halving_time_s,r2,used,control_period_s,vehicle_gain_per_s\n";
    const double k = b.spec.scenario.dynamics.velocity_gain_per_s + b.spec.scenario.dynamics.drag_per_s;
    for (std::size_t i = 0; i < b.trials.size(); ++i) {
      const TrialResult& t = b.trials[i];
      if (!t.error.empty() || coop.empty() || other.empty()) continue;
      const TrialDigest& g = b.digests.at(i);
      for (const ConvergenceRow& c : g.convergence) {
        out << t.index << ',' << c.t_s << ',' << c.u_norm_mps << ',' << (c.in_velocity_obstacle ? 1 : 0) << ','
            << c.correction_norm_mps << '\n';
      }
      const scoring::HalvingFit& f = g.convergence_fit;
      fit << t.index << ',' << (f.ok ? 1 : 0) << ',' << f.t0_s << ',' << f.amplitude << ',' << f.halving_time_s << ','
          << f.r2 << ',' << f.used << ',' << g.control_period_s << ',' << k << '\n';
    }
  }
  return written;
}

}  // namespace orcamesh::trial
