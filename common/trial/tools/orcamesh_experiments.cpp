// orcamesh_experiments: runs the paper's experiments in process (world + every drone's
// detector, estimator and avoidance cores, no DDS) and writes the paper's Table I beside ours,
// the raw numbers and the figures.
//
//   orcamesh_experiments [EXPERIMENT.yaml ...] [--out DIR] [--threads N] [--limit N]
//                        [--no-plots] [--readme README.md]
//
// Without experiment files it runs the three shipped ones under
// deploy/scenarios/experiments/ (table1_head_on, noncooperative, error_vs_distance).

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/trial/batch.hpp"
#include "orcamesh/trial/report.hpp"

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
  app.add_option("--out", out_dir, "output folder (one sub-folder per experiment)");
  app.add_option("--threads", threads, "worker threads (0: all cores)");
  app.add_option("--limit", limit, "run only the first N trials of each experiment (0: all)");
  app.add_flag("--no-plots", no_plots, "do not call the matplotlib script");
  app.add_flag("--quiet", quiet, "no progress bar");
  app.add_option("--readme", readme, "replace the experiments block of this README with the results");
  app.add_option("--python", python, "python3 with matplotlib");
  bool readme_only = false, dump_all = false;
  app.add_flag("--dump-trials", dump_all, "also write every trial's truth and corrections (trial_K.csv)");
  app.add_flag("--readme-only", readme_only, "run nothing: copy OUT/results.md into --readme");
  CLI11_PARSE(app, argc, argv);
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
      spec = trial::load_experiment_file(f);
    } catch (const std::exception& e) {
      std::cerr << "orcamesh_experiments: " << e.what() << "\n";
      return 2;
    }
    trial::BatchOptions opt;
    opt.threads = threads;
    opt.limit = limit;
    opt.progress = quiet ? nullptr : &std::cerr;
    trial::BatchResult b = trial::run_batch(spec, opt);
    const fs::path dir = out / spec.name;
    trial::write_report(b, dir.string());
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
