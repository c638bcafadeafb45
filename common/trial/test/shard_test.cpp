#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "orcamesh/trial/shard.hpp"

namespace orcamesh::trial {
namespace {

namespace fs = std::filesystem;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Shard, KOfNParsesAndAnythingElseIsRefusedSayingWhy) {
  const Shard s = parse_shard("2/3");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 3u);
  for (const char* bad : {"", "3", "0/3", "4/3", "1/0", "a/3", "1/3x", "-1/3", "1/", "/3", "1/1000000"}) {
    SCOPED_TRACE(bad);
    try {
      parse_shard(bad);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("K/N"), std::string::npos) << e.what();
    }
  }
}

TEST(Shard, EveryTrialIsInExactlyOneShard_ContiguousAndBalancedWithinOne) {
  for (std::size_t n : {0u, 1u, 2u, 7u, 108u, 3000u}) {
    for (std::size_t count : {1u, 2u, 3u, 7u, 16u}) {
      SCOPED_TRACE(std::to_string(n) + " trials, " + std::to_string(count) + " shards");
      std::size_t next = 0, smallest = n, largest = 0;
      for (std::size_t k = 1; k <= count; ++k) {
        const std::vector<std::size_t> t = shard_trials(n, {k, count});
        for (std::size_t i : t) EXPECT_EQ(i, next++);
        smallest = std::min(smallest, t.size());
        largest = std::max(largest, t.size());
      }
      EXPECT_EQ(next, n);
      EXPECT_LE(largest - smallest, 1u);
    }
  }
  EXPECT_THROW(shard_trials(5, {0, 3}), std::invalid_argument);
}

// A batch of two made-up trials with awkward numbers (not a run: the round trip alone).
BatchResult made_up_batch(const ExperimentSpec& spec, std::size_t first) {
  BatchResult b;
  b.spec = spec;
  for (std::size_t k = first; k < first + 2; ++k) {
    TrialResult t;
    t.index = k;
    t.seed = spec.first_seed + k;
    t.stats.simulated_s = 0.1 + 0.2 * static_cast<double>(k);
    t.stats.frames = 300 + k;
    t.world_collisions.push_back({0, 1, 1.0 / 3.0, -1.0, 1e-300, std::nextafter(2.0, 3.0)});
    scoring::PairOutcome p;
    p.a = "drone1";
    p.b = "drone2";
    p.outcome = k % 2 ? scoring::Outcome::ReciprocalDance : scoring::Outcome::OneNonCooperative;
    p.min_u_dot = -0.1 * static_cast<double>(k) - 1e-17;
    p.separation.collision = k % 2 == 1;
    p.separation.min_normalized_distance = std::sqrt(2.0) / 7.0;
    p.separation.max_depth_s = std::numeric_limits<double>::infinity();
    t.pairs.push_back(p);
    TrialDigest g;
    g.error.samples.push_back({"drone1", "drone2", 0.7, 1.25 + 0.01 * static_cast<double>(k), -1.0 / 3.0,
                               scoring::Vec3(0.1, -0.2, std::ldexp(1.0, -40))});
    g.error.used = 1;
    g.error.coasting_skipped = 17;
    g.convergence_fit.ok = true;
    g.convergence_fit.halving_time_s = M_PI / 10.0;
    g.control_period_s = 1.0 / 60.0;
    g.convergence.push_back({0.05, 0.3, true, 0.1 + 0.7});
    b.trials.push_back(std::move(t));
    b.digests.push_back(std::move(g));
  }
  tabulate_digests(b);
  return b;
}

TEST(Shard, PartialsMergeBackToTheSameNumbersBitForBit_AndRefuseAMissingOrForeignShard) {
  const ExperimentSpec spec =
      load_experiment_file(std::string(ORCAMESH_SCENARIO_DIR) + "/experiments/ci_head_on_small.yaml");
  const fs::path out = fs::temp_directory_path() / ("orcamesh_shard_test_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const BatchResult first = made_up_batch(spec, 0), second = made_up_batch(spec, 2);
  write_partial(first, {1, 2}, 4, "f00d", shard_dir(out.string(), spec.name, {1, 2}));
  EXPECT_THROW(merge_shards(spec, "f00d", out.string()), std::runtime_error) << "shard 2 is missing";
  write_partial(second, {2, 2}, 4, "f00d", shard_dir(out.string(), spec.name, {2, 2}));
  EXPECT_THROW(merge_shards(spec, "beef", out.string()), std::runtime_error) << "another fingerprint";

  const MergedBatch m = merge_shards(spec, "f00d", out.string());
  ASSERT_EQ(m.batch.trials.size(), 4u);
  EXPECT_EQ(m.batch.shards, 2u);
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    const BatchResult& src = i < 2 ? first : second;
    const TrialResult &a = src.trials[i % 2], &b = m.batch.trials[i];
    EXPECT_EQ(b.index, i);
    EXPECT_EQ(b.seed, a.seed);
    EXPECT_EQ(b.stats.frames, a.stats.frames);
    EXPECT_TRUE(same_bits(b.stats.simulated_s, a.stats.simulated_s));
    ASSERT_EQ(b.world_collisions.size(), 1u);
    EXPECT_TRUE(same_bits(b.world_collisions[0].max_depth_m, 1e-300));
    EXPECT_TRUE(same_bits(b.world_collisions[0].max_depth_time_s, a.world_collisions[0].max_depth_time_s));
    ASSERT_EQ(b.pairs.size(), 1u);
    EXPECT_EQ(b.pairs[0].outcome, a.pairs[0].outcome);
    EXPECT_EQ(b.pairs[0].separation.collision, a.pairs[0].separation.collision);
    EXPECT_TRUE(same_bits(b.pairs[0].min_u_dot, a.pairs[0].min_u_dot));
    EXPECT_TRUE(same_bits(b.pairs[0].separation.min_normalized_distance, a.pairs[0].separation.min_normalized_distance));
    EXPECT_TRUE(std::isinf(b.pairs[0].separation.max_depth_s));
    const TrialDigest &ga = src.digests[i % 2], &gb = m.batch.digests[i];
    ASSERT_EQ(gb.error.samples.size(), 1u);
    EXPECT_TRUE(same_bits(gb.error.samples[0].error_m.z(), ga.error.samples[0].error_m.z()));
    EXPECT_TRUE(same_bits(gb.error.samples[0].true_distance_m, ga.error.samples[0].true_distance_m));
    EXPECT_EQ(gb.error.coasting_skipped, 17u);
    EXPECT_TRUE(same_bits(gb.convergence_fit.halving_time_s, ga.convergence_fit.halving_time_s));
    ASSERT_EQ(gb.convergence.size(), 1u);
    EXPECT_TRUE(same_bits(gb.convergence[0].correction_norm_mps, 0.1 + 0.7));
  }
  EXPECT_EQ(m.batch.table.total, 4u);
  EXPECT_EQ(m.batch.table.total_collisions(), 2u);
  EXPECT_EQ(m.batch.error.used, 4u);
  EXPECT_EQ(m.batch.error.coasting_skipped, 68u);
  std::size_t binned = 0;
  for (const scoring::ErrorBin& e : m.batch.error.bins) binned += e.count;
  EXPECT_EQ(binned, 4u);
  fs::remove_all(out);
}

}  // namespace
}  // namespace orcamesh::trial
