// orcamesh_score_log: scores a ground-truth database of a mesh run with the same scoring core
// as the in-process trial runner: per pair outcome, collision, separation; estimate error per
// distance bin; rows dropped by the logger.
//
//   orcamesh_score_log RUN.db [--bin-width 0.5] [--bins 16]

#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "orcamesh/scoring/logdb.hpp"
#include "orcamesh/scoring/scoring.hpp"

using namespace orcamesh::scoring;

int main(int argc, char** argv) {
  CLI::App app{"Score a groundtruth_logger database (outcomes, collisions, estimate error vs distance)"};
  std::string db;
  ErrorBinParams bins;
  app.add_option("db", db, "database written by orcamesh_groundtruth_logger")->required();
  app.add_option("--bin-width", bins.bin_width_m, "distance bin width (m)");
  app.add_option("--bins", bins.bin_count, "number of distance bins");
  CLI11_PARSE(app, argc, argv);
  try {
    const TrialRecord rec = logdb::load_trial_record(db);
    std::printf("# %s\n\nscenario %s, seed %llu, %zu drones\n\n", db.c_str(), rec.scenario.c_str(),
                static_cast<unsigned long long>(rec.seed), rec.drones.size());
    std::printf("| pair | outcome | collision | min centre distance (m) | min normalised distance | measured a/b |\n");
    std::printf("|---|---|---|---:|---:|---|\n");
    for (const PairOutcome& p : score_trial(rec, {})) {
      std::printf("| %s-%s | %s | %s | %.3f | %.3f | %zu/%zu |\n", p.a.c_str(), p.b.c_str(), to_string(p.outcome),
                  p.separation.collision ? "yes" : "no", p.separation.min_center_distance_m,
                  p.separation.min_normalized_distance, p.a_measured, p.b_measured);
    }
    const EstimateErrorReport e = score_estimate_error({rec}, bins);
    std::printf("\n| distance (m) | n | mean LOS error (m) | std LOS (m) | bias norm (m) |\n|---|---:|---:|---:|---:|\n");
    for (const ErrorBin& b : e.bins) {
      if (b.count) std::printf("| %.1f-%.1f | %zu | %+.3f | %.3f | %.3f |\n", b.lo_m, b.hi_m, b.count, b.mean_los_m,
                               b.std_los_m, b.bias_norm_m);
    }
    std::printf("\n| table | accepted | dropped | written |\n|---|---:|---:|---:|\n");
    for (const auto& [name, s] : logdb::load_drops(db)) {
      std::printf("| %s | %llu | %llu | %llu |\n", name.c_str(), static_cast<unsigned long long>(s.accepted),
                  static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.written));
    }
    return 0;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "orcamesh_score_log: %s\n", ex.what());
    return 1;
  }
}
