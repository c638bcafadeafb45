// orcamesh_experiments: runs the paper's experiments in process (world + every drone's
// detector, estimator and avoidance cores, no DDS) and writes the paper's Table I beside ours,
// the raw numbers and the figures.
//
//   orcamesh_experiments [EXPERIMENT.yaml ...] [--out DIR] [--threads N] [--limit N]
//                        [--no-plots] [--readme README.md]
//   orcamesh_experiments EXPERIMENT.yaml --write-trial K --out FILE.yaml
//   orcamesh_experiments EXPERIMENT.yaml ... --shard K/N [--limit N] --out DIR   (one shard)
//   orcamesh_experiments EXPERIMENT.yaml ... --merge --out DIR                   (then the merge)
//   orcamesh_experiments EXPERIMENT.yaml ... --sensing SENSING.yaml --passing-rule keep_right
//
// The suite's grid (geometry x sensing x avoidance): --sensing flies the experiments with a
// sensing option of deploy/scenarios/sensing/ (a camera rig, active yaw) and --passing-rule with
// plain ORCA or keep right, whatever their files say; the name (and so the output folder) gains
// "-<option>" and "-<rule>", and every batch writes experiment.csv (geometry, sensing,
// avoidance) for common/trial/tools/suite_table.py.
//
// Shards (trial/shard.hpp): --shard K/N runs only the K-th contiguous block of the batch's trials
// into DIR/<name>.shards/K-of-N/ (its own report and partial.tsv); --merge reads every shard of
// DIR/<name>.shards/ and writes DIR/<name>/, results.md, the figures and --readme exactly as the
// batch run whole would (the same figures; only wall times differ). deploy/slurm/ runs the
// shards as a Slurm array job and the merge after them. --trials N gives a batch of N trials
// (seeds first_seed onwards) instead of the file's count, for Monte Carlo at scale.
//
// Without experiment files it runs the three shipped ones under
// deploy/scenarios/experiments/ (table1_head_on, noncooperative, error_vs_distance).
//
// Through the mesh: deploy/run-experiment-mesh.sh flies the trials as processes and then calls
//   orcamesh_experiments EXPERIMENT.yaml --from-logs RUN_DIR --out DIR [--compare-in-process]
// which scores the logger's databases of RUN_DIR (trial::load_mesh_batch) and writes the same
// files, marked "through the mesh"; --compare-in-process also runs the same trials in process
// (DIR/<name>_in_process/) and writes DIR/<name>/mesh_vs_in_process.csv and a side-by-side
// table. --score-trial K prints trial K's scored line only (the driver's running tally).
//
// Trial K as a plain scenario file (what every process of a mesh trial reads: the sim, pilots
// and logger, and the drone services through drone::load_drone_setup):
//   orcamesh_experiments EXPERIMENT.yaml --write-trial K --out FILE.yaml
// writes trial K's scenario (its seed, start offsets and pilot speeds) with the experiment's
// `pipeline:` section (trial::write_trial_scenario); the drones then fly exactly the core
// parameters the in-process runner gives trial K.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/trial/batch.hpp"
#include "orcamesh/trial/report.hpp"
#include "orcamesh/trial/shard.hpp"
#include "orcamesh/vision/frame_memory.hpp"
#ifdef ORCAMESH_HAVE_MESH_LOGS
#include "orcamesh/trial/mesh_logs.hpp"
#endif

namespace fs = std::filesystem;
using namespace orcamesh;

namespace {

const char* kBegin = "<!-- experiments:begin (written by orcamesh_experiments --readme) -->";
const char* kEnd = "<!-- experiments:end -->";

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// Rewrites the figure/file links of a summary so they resolve from `from_dir`.
std::string figure_block(const trial::BatchResult& b, const fs::path& exp_dir, const fs::path& from_dir) {
  std::ostringstream os;
  const fs::path rel = fs::relative(exp_dir, from_dir);
  auto add = [&](const char* file, const char* alt) {
    if (fs::exists(exp_dir / file)) os << "![" << alt << "](" << (rel / file).generic_string() << ")\n";
  };
  switch (b.spec.kind) {
    case trial::ExperimentKind::HeadOn:
      add("top_view_dance.png", "top view of a reciprocal dance trial");
      add("top_view_smooth.png", "top view of a smooth trial");
      add("error_vs_distance.png", "estimate error vs distance");
      break;
    case trial::ExperimentKind::NonCooperative:
      add("noncooperative_convergence.png", "non-cooperative convergence");
      break;
    case trial::ExperimentKind::ErrorVsDistance:
      add("error_vs_distance.png", "estimate error vs distance");
      break;
  }
  os << "\nRaw numbers: [" << (rel / "outcomes.csv").generic_string() << "](" << (rel / "outcomes.csv").generic_string()
     << "), [" << (rel / "error_bins.csv").generic_string() << "](" << (rel / "error_bins.csv").generic_string()
     << ").\n\n";
  return os.str();
}

// Copies OUT/results.md into README's experiments block: headings one level down, relative
// links rebased from OUT to the README's folder.
bool update_readme(const std::string& readme, const fs::path& out, const std::string& out_arg) {
  std::ifstream rin(out / "results.md");
  if (!rin) {
    std::cerr << "orcamesh_experiments: no " << (out / "results.md").string() << "\n";
    return false;
  }
  std::stringstream rs;
  rs << rin.rdbuf();
  std::ifstream in(readme);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto b = text.find(kBegin), e = text.find(kEnd);
  if (b == std::string::npos || e == std::string::npos || e < b) {
    std::cerr << "orcamesh_experiments: " << readme << " has no experiments block (" << kBegin << " ... " << kEnd
              << ")\n";
    return false;
  }
  const std::string rel = fs::relative(fs::absolute(out), fs::absolute(readme).parent_path()).generic_string();
  std::ostringstream block;
  block << kBegin << "\n\n_Written by `orcamesh_experiments --out " << out_arg << " --readme " << readme
        << "` from its last run; do not edit by hand._\n\n";
  std::istringstream lines(rs.str());
  bool first = true;
  for (std::string line; std::getline(lines, line);) {
    if (first && line.rfind("# ", 0) == 0) {  // the file's own title
      first = false;
      continue;
    }
    first = false;
    if (!line.empty() && line[0] == '#') line = "#" + line;
    std::string fixed;
    for (std::size_t i = 0; i < line.size(); ++i) {
      fixed += line[i];
      if (line[i] == '(' && i > 0 && line[i - 1] == ']' && line.compare(i + 1, 4, "http") != 0) fixed += rel + "/";
    }
    block << fixed << "\n";
  }
  block << kEnd;
  text.replace(b, e + std::string(kEnd).size() - b, block.str());
  std::ofstream w(readme);
  w << text;
  return true;
}

const trial::TrialResult* find_trial(const trial::BatchResult& b, std::size_t k) {
  for (const trial::TrialResult& t : b.trials) {
    if (t.index == k) return &t;
  }
  return nullptr;
}

std::string fixed3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// Table I of the mesh batch beside the in-process batch of the same trials and the paper's,
// then trial by trial (first pair of each trial).
std::string comparison_markdown(const trial::BatchResult& mesh, const trial::BatchResult& inproc) {
  std::ostringstream os;
  os << "### " << mesh.spec.name << ": through the mesh beside in process, the same " << mesh.trials.size()
     << " trials\n\n";
  os << "| Behaviour | Trials (through the mesh) | Collisions (mesh) | Trials (in process) | Collisions (in process) | "
        "% (paper) |\n|---|---:|---:|---:|---:|---:|\n";
  using scoring::Outcome;
  const std::pair<const char*, Outcome> rows[] = {{"Reciprocal dance", Outcome::ReciprocalDance},
                                                  {"One non-cooperative", Outcome::OneNonCooperative},
                                                  {"Both non-cooperative", Outcome::BothNonCooperative},
                                                  {"Collision avoidance (smooth)", Outcome::Smooth}};
  const double paper_pct[] = {trial::PaperTable::smooth_pct, trial::PaperTable::dance_pct,
                              trial::PaperTable::one_noncooperative_pct, trial::PaperTable::both_noncooperative_pct};
  for (const auto& [name, o] : rows) {
    const int k = static_cast<int>(o);
    os << "| " << name << " | " << mesh.table.count[k] << " | " << mesh.table.collisions[k] << " | "
       << inproc.table.count[k] << " | " << inproc.table.collisions[k] << " | " << paper_pct[k] << " % |\n";
  }
  os << "| **Total** | " << mesh.table.total << " | " << mesh.table.total_collisions() << " | " << inproc.table.total
     << " | " << inproc.table.total_collisions() << " | 100 % |\n";
  os << "| Failed to run | " << mesh.failed << " | | " << inproc.failed << " | | |\n\n";
  std::size_t same = 0, both = 0;
  os << "| trial | seed | outcome (mesh) | outcome (in process) | min normalised distance (mesh / in process) | "
        "min centre distance m (mesh / in process) | wall s (mesh) |\n|---:|---:|---|---|---:|---:|---:|\n";
  for (const trial::TrialResult& m : mesh.trials) {
    const trial::TrialResult* p = find_trial(inproc, m.index);
    auto outcome = [](const trial::TrialResult* t) -> std::string {
      if (t == nullptr) return "-";
      if (!t->error.empty() || t->pairs.empty()) return "failed";
      return scoring::to_string(t->pairs.front().outcome);
    };
    auto sep = [](const trial::TrialResult* t, bool normalized) -> std::string {
      if (t == nullptr || !t->error.empty() || t->pairs.empty()) return "-";
      const scoring::SeparationReport& s = t->pairs.front().separation;
      return fixed3(normalized ? s.min_normalized_distance : s.min_center_distance_m);
    };
    const std::string om = outcome(&m), op = outcome(p);
    if (om != "failed" && op != "failed" && op != "-") {
      ++both;
      if (om == op) ++same;
    }
    os << "| " << m.index << " | " << m.seed << " | " << om << " | " << op << " | " << sep(&m, true) << " / "
       << sep(p, true) << " | " << sep(&m, false) << " / " << sep(p, false) << " | " << fixed3(m.stats.wall_s)
       << " |\n";
  }
  os << "\nSame outcome in " << same << " of " << both
     << " trials scored both ways. The mesh runs on wall-clock timing (threads, DDS, a shared machine): the "
        "same trial is close, not identical.\n\n";
  return os.str();
}

void write_comparison_csv(const trial::BatchResult& mesh, const trial::BatchResult& inproc, const fs::path& path) {
  std::ofstream out(path);
  out.precision(9);
  out << "trial,seed,mesh_outcome,in_process_outcome,mesh_min_normalized_distance,in_process_min_normalized_distance,"
         "mesh_min_center_distance_m,in_process_min_center_distance_m,mesh_collision,in_process_collision,mesh_wall_s,"
         "in_process_wall_s,mesh_error,in_process_error\n";
  for (const trial::TrialResult& m : mesh.trials) {
    const trial::TrialResult* p = find_trial(inproc, m.index);
    out << m.index << ',' << m.seed;
    auto cells = [&out](const trial::TrialResult* t) {
      const bool ok = t != nullptr && t->error.empty() && !t->pairs.empty();
      return ok;
    };
    const bool mo = cells(&m), po = cells(p);
    out << ',' << (mo ? scoring::to_string(m.pairs.front().outcome) : "failed") << ','
        << (po ? scoring::to_string(p->pairs.front().outcome) : "failed");
    auto num = [&out](bool ok, double v) {
      out << ',';
      if (ok) out << v;
    };
    num(mo, mo ? m.pairs.front().separation.min_normalized_distance : 0.0);
    num(po, po ? p->pairs.front().separation.min_normalized_distance : 0.0);
    num(mo, mo ? m.pairs.front().separation.min_center_distance_m : 0.0);
    num(po, po ? p->pairs.front().separation.min_center_distance_m : 0.0);
    num(mo, mo ? (m.pairs.front().separation.collision ? 1.0 : 0.0) : 0.0);
    num(po, po ? (p->pairs.front().separation.collision ? 1.0 : 0.0) : 0.0);
    out << ',' << m.stats.wall_s << ',' << (p ? p->stats.wall_s : 0.0);
    auto err = [](const trial::TrialResult* t) {
      std::string e = t ? t->error : std::string("not run");
      for (char& c : e) {
        if (c == ',' || c == '"' || c == '\n') c = ' ';
      }
      return e;
    };
    out << ',' << err(&m) << ',' << err(p) << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Run the paper's experiments in process and write Table I, CSVs and figures"};
  std::vector<std::string> files;
  std::string out_dir = "tests/experiments/results";
  std::size_t threads = 0, limit = 0;
  bool no_plots = false, quiet = false;
  std::string readme;
  std::string python = "/usr/bin/python3";
  app.add_option("experiments", files, "experiment files (default: the three shipped ones)");
  CLI::Option* out_option =
      app.add_option("--out", out_dir, "output folder (one sub-folder per experiment); with --write-trial, the file");
  app.add_option("--threads", threads, "worker threads (0: all cores)");
  app.add_option("--limit", limit, "run only the first N trials of each experiment (0: all)");
  app.add_flag("--no-plots", no_plots, "do not call the matplotlib script");
  app.add_flag("--quiet", quiet, "no progress bar");
  app.add_option("--readme", readme, "replace the experiments block of this README with the results");
  app.add_option("--python", python, "python3 with matplotlib");
  bool readme_only = false, dump_all = false;
  app.add_flag("--dump-trials", dump_all, "also write every trial's truth and corrections (trial_K.csv)");
  app.add_flag("--readme-only", readme_only, "run nothing: copy OUT/results.md into --readme");
  std::string from_logs;
  bool compare_in_process = false;
  long score_trial = -1;
  app.add_option("--from-logs", from_logs,
                 "run nothing in process: score the trials a mesh batch flew (run folder of "
                 "deploy/run-experiment-mesh.sh: RUN/trial_K/{trial.txt,db/*.db}); one experiment file");
  app.add_flag("--compare-in-process", compare_in_process,
               "with --from-logs: also run the same trials in process and write them side by side");
  app.add_option("--score-trial", score_trial, "with --from-logs: print trial K's scored line and exit");
  long write_trial = -1;
  app.add_option("--write-trial", write_trial,
                 "run nothing: write trial K of the (one) experiment as a plain scenario file (--out FILE), with "
                 "the experiment's pipeline: section, for the mesh's processes")
      ->check(CLI::NonNegativeNumber);
  std::size_t trials_override = 0;
  app.add_option("--trials", trials_override,
                 "the batch has N trials (seeds first_seed .. first_seed + N - 1) instead of the file's count, "
                 "e.g. Monte Carlo at scale; a merge needs the same N as its shards");
  std::string shard_text;
  bool merge = false;
  app.add_option("--shard", shard_text,
                 "run only shard K of N (K/N) of each experiment's batch (the K-th contiguous block of its trials, "
                 "or of the first --limit) into OUT/<name>.shards/K-of-N/, for --merge");
  app.add_flag("--merge", merge,
               "run nothing: merge the shards in OUT/<name>.shards/ into OUT/<name>/ (and results.md, figures, "
               "--readme) with the same figures as the batch run whole");
  std::string sensing_file, passing_rule_text;
  app.add_option("--sensing", sensing_file,
                 "fly every experiment with this sensing option (deploy/scenarios/sensing/*.yaml: a camera rig and/or "
                 "active yaw) instead of its own; the output is OUT/<name>-<option>/");
  app.add_option("--passing-rule", passing_rule_text,
                 "fly every experiment with this passing rule instead of its own; the output is OUT/<name>-<rule>/")
      ->check(CLI::IsMember({"plain", "keep_right"}));
  CLI11_PARSE(app, argc, argv);
  orcamesh::vision::keep_frame_memory();  // frame loops reuse their buffers (frame_memory.hpp)
  // Every experiment file is read through this: the file, then --trials, --sensing and
  // --passing-rule, in every mode (a batch, its shards and their merge, --write-trial, --from-logs).
  auto load = [&](const std::string& f) {
    trial::ExperimentSpec spec = trial::load_experiment_file(f);
    if (trials_override > 0) spec.trials = trials_override;
    if (!sensing_file.empty()) trial::apply_sensing(spec, trial::load_sensing_file(sensing_file, spec.scenario.camera));
    if (!passing_rule_text.empty()) {
      trial::apply_passing_rule(spec, passing_rule_text == "keep_right" ? avoidance::PassingRule::kKeepRight
                                                                        : avoidance::PassingRule::kPlain);
    }
    return spec;
  };
  std::optional<trial::Shard> shard;
  if (!shard_text.empty()) {
    try {
      shard = trial::parse_shard(shard_text);
    } catch (const std::exception& e) {
      std::cerr << "orcamesh_experiments: " << e.what() << "\n";
      return 2;
    }
    if (merge || !readme.empty() || readme_only || !from_logs.empty() || write_trial >= 0) {
      std::cerr << "orcamesh_experiments: --shard runs one shard only: not with --merge, --readme, --from-logs or "
                   "--write-trial\n";
      return 2;
    }
  }
  if (merge && (limit != 0 || !from_logs.empty() || write_trial >= 0 || readme_only)) {
    std::cerr << "orcamesh_experiments: --merge takes the batch from its shards: not with --limit, --from-logs, "
                 "--write-trial or --readme-only\n";
    return 2;
  }
  if (write_trial >= 0) {
    if (files.size() != 1 || out_option->count() == 0 || !from_logs.empty()) {
      std::cerr << "orcamesh_experiments: --write-trial K needs exactly one experiment file and --out FILE\n";
      return 2;
    }
    try {
      const trial::ExperimentSpec spec = load(files.front());
      trial::write_trial_scenario(spec, static_cast<std::size_t>(write_trial), out_dir);
      if (!quiet) {
        std::cout << "wrote trial " << write_trial << " of " << spec.name << " (seed " << spec.first_seed + write_trial
                  << ") to " << out_dir << "\n";
      }
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "orcamesh_experiments: " << e.what() << "\n";
      return 2;
    }
  }
  if (!from_logs.empty()) {
#ifndef ORCAMESH_HAVE_MESH_LOGS
    std::cerr << "orcamesh_experiments: built without SQLite: --from-logs is not available\n";
    return 2;
#else
    if (files.size() != 1) {
      std::cerr << "orcamesh_experiments: --from-logs needs exactly one experiment file\n";
      return 2;
    }
    if (!readme.empty() || readme_only) {
      std::cerr << "orcamesh_experiments: --readme is for the in-process results; not with --from-logs\n";
      return 2;
    }
    trial::ExperimentSpec spec;
    try {
      spec = load(files.front());
    } catch (const std::exception& e) {
      std::cerr << "orcamesh_experiments: " << e.what() << "\n";
      return 2;
    }
    if (score_trial >= 0) {
      char name[32];
      std::snprintf(name, sizeof name, "trial_%03ld", score_trial);
      try {
        const trial::TrialResult t = trial::load_mesh_trial(spec, (fs::path(from_logs) / name).string());
        if (!t.error.empty() || t.pairs.empty()) {
          std::string e = t.error.empty() ? "no pair scored" : t.error;
          std::cout << "trial=" << t.index << " outcome=failed error=" << e << "\n";
          return 1;
        }
        const scoring::PairOutcome& p = t.pairs.front();
        std::cout << "trial=" << t.index << " outcome=" << scoring::to_string(p.outcome)
                  << " collision=" << (p.separation.collision ? 1 : 0) << " world_collisions=" << t.world_collisions.size()
                  << " min_normalized=" << fixed3(p.separation.min_normalized_distance)
                  << " min_center_m=" << fixed3(p.separation.min_center_distance_m) << "\n";
        return 0;
      } catch (const std::exception& e) {
        std::cerr << "orcamesh_experiments: " << e.what() << "\n";
        return 2;
      }
    }
    trial::BatchResult mesh;
    try {
      mesh = trial::load_mesh_batch(spec, from_logs);
    } catch (const std::exception& e) {
      std::cerr << "orcamesh_experiments: " << e.what() << "\n";
      return 2;
    }
    const fs::path out(out_dir);
    const fs::path dir = out / spec.name;
    trial::write_report(mesh, dir.string());
    std::cout << spec.name << " through the mesh: " << mesh.trials.size() << " trials (" << mesh.wall_time_s
              << " s wall), " << mesh.table.total_collisions() << " collisions, " << mesh.failed << " failed\n";
    std::ostringstream results;
    results << "# Experiments through the mesh, scored by orcamesh_experiments --from-logs\n\n"
            << "Through the mesh: every service a process (the drones' detector, estimator and avoidance from "
               "deploy/compose/drone.yaml, the simulator, pilots and ground-truth logger from world.yaml, through "
               "orcamesh_launch on loopback), in real time; each trial's logger database scored by the same "
               "scoring and report code as the in-process runner. Run folder: `"
            << from_logs << "`.\n\n";
    std::optional<trial::BatchResult> inproc;
    if (compare_in_process) {
      trial::BatchOptions opt;
      opt.threads = threads;
      opt.progress = quiet ? nullptr : &std::cerr;
      for (const trial::TrialResult& t : mesh.trials) opt.trial_indices.push_back(t.index);
      inproc = trial::run_batch(spec, opt);
      trial::write_report(*inproc, (out / (spec.name + "_in_process")).string());
      write_comparison_csv(mesh, *inproc, dir / "mesh_vs_in_process.csv");
      std::cout << spec.name << " in process, the same trials: " << inproc->trials.size() << " trials ("
                << inproc->wall_time_s << " s wall), " << inproc->table.total_collisions() << " collisions, "
                << inproc->failed << " failed\n";
    }
    int status = mesh.failed ? 1 : 0;
    if (!no_plots) {
      const fs::path script = fs::path(ORCAMESH_SOURCE_DIR) / "common/trial/tools/plot_experiments.py";
      const std::string cmd = shell_quote(python) + " " + shell_quote(script.string()) + " " + shell_quote(out.string());
      if (std::system(cmd.c_str()) != 0) {
        std::cerr << "orcamesh_experiments: plotting failed: " << cmd << "\n";
        status = 1;
      }
    }
    results << trial::summary_markdown(mesh) << figure_block(mesh, dir, out);
    if (inproc) {
      results << comparison_markdown(mesh, *inproc) << "Raw numbers: [" << spec.name << "/mesh_vs_in_process.csv]("
              << spec.name << "/mesh_vs_in_process.csv).\n\n"
              << trial::summary_markdown(*inproc) << figure_block(*inproc, out / (spec.name + "_in_process"), out);
    }
    {
      std::ofstream r(out / "results.md");
      r << results.str();
    }
    std::cout << "wrote " << (out / "results.md").string() << "\n";
    return status;
#endif
  }
  if (readme_only) {
    if (readme.empty()) {
      std::cerr << "orcamesh_experiments: --readme-only needs --readme\n";
      return 2;
    }
    if (!update_readme(readme, fs::path(out_dir), out_dir)) return 1;
    std::cout << "updated " << readme << "\n";
    return 0;
  }

  const fs::path src(ORCAMESH_SOURCE_DIR);
  if (files.empty()) {
    for (const char* f : {"table1_head_on.yaml", "noncooperative.yaml", "error_vs_distance.yaml"}) {
      files.push_back((src / "deploy/scenarios/experiments" / f).string());
    }
  }
  const fs::path out(out_dir);
  fs::create_directories(out);

  std::ostringstream results;
  results << "# Experiments, measured by orcamesh_experiments\n\n"
          << "In process: the simulated world with rendered AprilTag images, and for each drone the "
             "same detector, estimator and ORCA cores as the mesh services, on simulated time.\n\n";
  std::vector<std::pair<trial::BatchResult, fs::path>> done;
  int status = 0;
  for (const std::string& f : files) {
    trial::ExperimentSpec spec;
    try {
      spec = load(f);
    } catch (const std::exception& e) {
      std::cerr << "orcamesh_experiments: " << e.what() << "\n";
      return 2;
    }
    const fs::path dir = out / spec.name;
    trial::BatchResult b;
    try {
      if (merge) {
        trial::MergedBatch m = trial::merge_shards(spec, trial::experiment_fingerprint(f, spec), out.string());
        trial::write_merged_report(m, dir.string());
        b = std::move(m.batch);
      } else {
        trial::BatchOptions opt;
        opt.threads = threads;
        opt.limit = limit;
        opt.progress = quiet ? nullptr : &std::cerr;
        const std::size_t batch_trials = limit == 0 ? spec.trials : std::min(limit, spec.trials);
        if (shard) opt.trial_indices = trial::shard_trials(batch_trials, *shard);
        if (shard && opt.trial_indices.empty()) {  // more shards than trials: this one has none
          b.spec = spec;
          trial::tabulate_batch(b);
        } else {
          b = trial::run_batch(spec, opt);
        }
        if (shard) {
          const std::string sdir = trial::shard_dir(out.string(), spec.name, *shard);
          trial::write_report(b, sdir);
          trial::write_partial(b, *shard, batch_trials, trial::experiment_fingerprint(f, spec), sdir);
          std::cout << spec.name << " shard " << shard->index << "/" << shard->count << ": " << b.trials.size()
                    << " trials in " << b.wall_time_s << " s wall, " << b.table.total_collisions() << " collisions, "
                    << b.failed << " failed; wrote " << sdir << "/partial.tsv\n";
          if (b.failed) status = 1;
          continue;
        }
        trial::write_report(b, dir.string());
      }
    } catch (const std::exception& e) {
      std::cerr << "orcamesh_experiments: " << spec.name << ": " << e.what() << "\n";
      return 2;
    }
    if (dump_all) {
      for (const trial::TrialResult& t : b.trials) {
        if (t.error.empty()) {
          trial::trajectory_csv_path_written(t, (dir / ("trial_" + std::to_string(t.index) + ".csv")).string());
        }
      }
    }
    std::cout << spec.name << ": " << b.trials.size() << " trials in " << b.wall_time_s << " s wall ("
              << b.simulated_time_s << " s simulated), " << b.table.total_collisions() << " collisions, " << b.failed
              << " failed\n";
    if (b.failed) status = 1;
    done.emplace_back(std::move(b), dir);
  }

  if (shard) return status;  // a shard's report is its folder; the merge writes the rest

  if (!no_plots) {
    const fs::path script = src / "common/trial/tools/plot_experiments.py";
    const std::string cmd = shell_quote(python) + " " + shell_quote(script.string()) + " " + shell_quote(out.string());
    if (std::system(cmd.c_str()) != 0) {
      std::cerr << "orcamesh_experiments: plotting failed: " << cmd << "\n";
      status = 1;
    }
  }

  for (const auto& [b, dir] : done) {
    results << trial::summary_markdown(b) << figure_block(b, dir, out);
  }
  {
    std::ofstream r(out / "results.md");
    r << results.str();
  }
  std::cout << "wrote " << (out / "results.md").string() << "\n";

  if (!readme.empty()) {
    if (!update_readme(readme, out, out_dir)) return 1;
    std::cout << "updated " << readme << "\n";
  }
  return status;
}
