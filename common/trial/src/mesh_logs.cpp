#include "orcamesh/trial/mesh_logs.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>

#include "orcamesh/scoring/logdb.hpp"

namespace orcamesh::trial {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> read_key_values(const fs::path& p) {
  std::map<std::string, std::string> kv;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos || eq == 0 || line[0] == '#') continue;
    kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

template <class T>
void shift_and_sort(std::vector<T>& v, double t0) {
  for (T& x : v) x.stamp_s -= t0;
  std::stable_sort(v.begin(), v.end(), [](const T& a, const T& b) { return a.stamp_s < b.stamp_s; });
}

// The simulator's "collision A B start_s=.. end_s=.. max_depth_m=.." lines.
std::vector<world::CollisionEvent> sim_collisions(const fs::path& sim_log, const world::Scenario& sc) {
  std::vector<world::CollisionEvent> out;
  std::ifstream in(sim_log);
  const std::regex re(R"(^collision (\S+) (\S+) start_s=(\S+) end_s=(\S+) max_depth_m=(\S+))");
  auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < sc.drones.size(); ++i) {
      if (sc.drones[i].name == name) return i;
    }
    return sc.drones.size();
  };
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, re)) continue;
    world::CollisionEvent e;
    e.a = index_of(m[1]);
    e.b = index_of(m[2]);
    e.start_s = std::stod(m[3]);
    e.end_s = std::stod(m[4]);
    e.max_depth_m = std::stod(m[5]);
    out.push_back(e);
  }
  return out;
}

}  // namespace

TrialResult load_mesh_trial(const ExperimentSpec& spec, const std::string& trial_dir) {
  const fs::path dir(trial_dir);
  TrialResult r;
  const auto kv = read_key_values(dir / "trial.txt");
  auto get = [&](const std::string& k) {
    const auto it = kv.find(k);
    return it == kv.end() ? std::string() : it->second;
  };
  // The index: trial.txt's, else the folder name's (so that even a trial that left no
  // trial.txt is reported, as failed, under its index).
  std::string idx = get("trial");
  if (idx.empty()) {
    std::smatch m;
    const std::string name = dir.filename().string();
    if (std::regex_match(name, m, std::regex(R"(trial_0*(\d+))"))) idx = m[1];
  }
  try {
    r.index = static_cast<std::size_t>(std::stoull(idx));
  } catch (const std::exception&) {
    r.error = "no trial index in " + (dir / "trial.txt").string();
    return r;
  }
  r.seed = spec.first_seed + r.index;
  if (!get("experiment").empty() && get("experiment") != spec.name) {
    throw std::runtime_error("load_mesh_trial: " + trial_dir + " is a trial of experiment '" + get("experiment") +
                             "', not '" + spec.name + "'");
  }
  try {
    r.stats.wall_s = get("wall_s").empty() ? 0.0 : std::stod(get("wall_s"));
  } catch (const std::exception&) {
    r.stats.wall_s = 0.0;
  }
  if (kv.empty()) {
    r.error = "no trial.txt (the trial did not finish)";
    return r;
  }
  if (r.index >= spec.trials) {
    r.error = "trial " + std::to_string(r.index) + " is beyond the experiment's " + std::to_string(spec.trials);
    return r;
  }
  if (!get("seed").empty() && get("seed") != std::to_string(r.seed)) {
    r.error = "trial.txt seed " + get("seed") + " is not the experiment's " + std::to_string(r.seed);
    return r;
  }
  if (get("status") != "ok") {
    r.error = get("status").empty() ? "no status in trial.txt" : get("status") + ": " + get("reason");
    return r;
  }
  std::vector<fs::path> dbs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "db", ec)) {
    if (e.path().extension() == ".db") dbs.push_back(e.path());
  }
  if (dbs.size() != 1) {
    r.error = "expected one logger database in " + (dir / "db").string() + ", found " + std::to_string(dbs.size());
    return r;
  }
  try {
    scoring::TrialRecord rec = scoring::logdb::load_trial_record(dbs.front().string());
    double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
    for (const world::DroneSpec& d : spec.scenario.drones) {
      const auto it = std::find_if(rec.drones.begin(), rec.drones.end(),
                                   [&](const scoring::DroneRecord& x) { return x.name == d.name; });
      if (it == rec.drones.end() || it->truth.samples().size() < 2) {
        r.error = "the logger recorded no motion capture of " + d.name;
        return r;
      }
      t0 = std::min(t0, it->truth.start_s());
      t1 = std::max(t1, it->truth.end_s());
    }
    for (scoring::DroneRecord& d : rec.drones) {
      if (!d.truth.empty()) {
        std::vector<scoring::TruthSample> s = d.truth.samples();
        for (scoring::TruthSample& x : s) x.stamp_s -= t0;
        d.truth = scoring::Trajectory(std::move(s));
      }
      shift_and_sort(d.estimates, t0);
      shift_and_sort(d.corrections, t0);
      shift_and_sort(d.commands, t0);
    }
    rec.seed = r.seed;
    r.pairs = scoring::score_trial(rec, spec.outcome);
    r.record = std::move(rec);
    r.stats.simulated_s = t1 - t0;
    for (const auto& [table, s] : scoring::logdb::load_drops(dbs.front().string())) {
      if (table == "detection") r.stats.detections = s.accepted;
    }
  } catch (const std::exception& e) {
    r.error = std::string("scoring the logger database: ") + e.what();
    return r;
  }
  r.world_collisions = sim_collisions(dir / "world" / "sim.log", spec.scenario);
  return r;
}

BatchResult load_mesh_batch(const ExperimentSpec& spec, const std::string& run_dir) {
  spec.validate();
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run_dir, ec)) {
    if (e.is_directory() && e.path().filename().string().rfind("trial_", 0) == 0) dirs.push_back(e.path());
  }
  if (dirs.empty()) throw std::runtime_error("load_mesh_batch: no trial_* folder in " + run_dir);
  BatchResult b;
  b.spec = spec;
  b.mode = BatchMode::Mesh;
  std::set<std::size_t> seen;
  for (const fs::path& d : dirs) {
    TrialResult t = load_mesh_trial(spec, d.string());
    if (!seen.insert(t.index).second) {
      throw std::runtime_error("load_mesh_batch: two folders of " + run_dir + " hold trial " + std::to_string(t.index));
    }
    b.wall_time_s += t.stats.wall_s;
    b.trials.push_back(std::move(t));
  }
  std::sort(b.trials.begin(), b.trials.end(), [](const TrialResult& x, const TrialResult& y) { return x.index < y.index; });
  tabulate_batch(b);
  return b;
}

}  // namespace orcamesh::trial
