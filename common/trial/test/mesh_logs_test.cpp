// The mesh batch reader (trial::load_mesh_trial / load_mesh_batch) on run folders made here: a
// logger database written with scoring::logdb::LogWriter holding an analytic encounter (two
// drones flying past each other 1 m apart), and trial.txt / sim.log files as
// deploy/run-experiment-mesh.sh writes them. No DDS.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "orcamesh/scoring/logdb.hpp"
#include "orcamesh/trial/mesh_logs.hpp"
#include "orcamesh/trial/report.hpp"

namespace fs = std::filesystem;
using namespace orcamesh;

namespace {

const std::string kExperiment = std::string(ORCAMESH_SCENARIO_DIR) + "/experiments/ci_head_on_small.yaml";
constexpr double kEpoch = 1.7e9;  // the mesh stamps with wall-clock time

class MeshLogs : public ::testing::Test {
 protected:
  void SetUp() override {
    spec_ = trial::load_experiment_file(kExperiment);
    run_ = fs::temp_directory_path() /
           ("orcamesh_mesh_logs_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(run_);
    fs::create_directories(run_);
  }
  void TearDown() override { fs::remove_all(run_); }

  fs::path trial_dir(std::size_t k) const {
    char name[32];
    std::snprintf(name, sizeof name, "trial_%03zu", k);
    return run_ / name;
  }

  // trial.txt with these lines; returns the trial's folder.
  fs::path write_trial_txt(std::size_t k, const std::string& lines) const {
    const fs::path d = trial_dir(k);
    fs::create_directories(d / "db");
    fs::create_directories(d / "world");
    std::ofstream(d / "trial.txt") << "experiment=ci_head_on_small\ntrial=" << k << "\n" << lines;
    return d;
  }

  // drone1 from x = -3 to +3 at 1 m/s on y = 0, drone2 from +3 to -3 on y = lateral_m, both at
  // z = 2, mocap at 100 Hz for 6 s, stamped from kEpoch + 5 s: closest approach at 3 s after
  // the first frame, centre distance lateral_m.
  static void write_encounter_db(const fs::path& db, double lateral_m) {
    scoring::logdb::RunMetadata meta;
    meta.scenario = "ci_head_on_small.yaml";
    meta.seed = 1;
    meta.drones = {{"drone1", geometry::Ellipsoid{0.3, 0.2}}, {"drone2", geometry::Ellipsoid{0.3, 0.2}}};
    scoring::logdb::LogWriter w(db.string(), meta);
    for (int i = 0; i <= 600; ++i) {
      const double t = 0.01 * i;
      scoring::logdb::MocapRow a, b;
      a.stamp_s = b.stamp_s = kEpoch + 5.0 + t;
      a.drone = "drone1";
      a.p_world_m = geometry::Vec3(-3.0 + t, 0.0, 2.0);
      a.v_world_mps = geometry::Vec3(1.0, 0.0, 0.0);
      b.drone = "drone2";
      b.p_world_m = geometry::Vec3(3.0 - t, lateral_m, 2.0);
      b.v_world_mps = geometry::Vec3(-1.0, 0.0, 0.0);
      ASSERT_TRUE(w.push(a));
      ASSERT_TRUE(w.push(b));
    }
    w.close();
  }

  trial::ExperimentSpec spec_;
  fs::path run_;
};

TEST_F(MeshLogs, OkTrial_IsScoredFromItsDatabaseByTheScoringCore_TimesFromTheFirstMocapFrame) {
  const fs::path d = write_trial_txt(2, "status=ok\nreason=\nwall_s=21.5\n");
  write_encounter_db(d / "db" / "groundtruth_x.db", 1.0);
  std::ofstream(d / "world" / "sim.log") << "sim_time_s=16.000 collisions=0 slips=0\n";
  const trial::TrialResult t = trial::load_mesh_trial(spec_, d.string());
  ASSERT_TRUE(t.error.empty()) << t.error;
  EXPECT_EQ(t.index, 2u);
  EXPECT_EQ(t.seed, spec_.first_seed + 2);
  ASSERT_EQ(t.pairs.size(), 1u);
  const scoring::SeparationReport& s = t.pairs[0].separation;
  EXPECT_FALSE(s.collision);
  EXPECT_NEAR(s.min_center_distance_m, 1.0, 1e-6);
  // t = 0 at the first frame: the closest approach is at 3 s (to the 0.01 s frame spacing).
  EXPECT_NEAR(s.min_center_distance_s, 3.0, 0.011);
  // Nobody estimated anybody: both non-cooperative, as the scoring core rules it.
  EXPECT_EQ(t.pairs[0].outcome, scoring::Outcome::BothNonCooperative);
  EXPECT_NEAR(t.stats.simulated_s, 6.0, 1e-6);
  EXPECT_DOUBLE_EQ(t.stats.wall_s, 21.5);
  EXPECT_TRUE(t.world_collisions.empty());
}

TEST_F(MeshLogs, SimulatorCollisionLines_BecomeWorldCollisions) {
  const fs::path d = write_trial_txt(0, "status=ok\nwall_s=20\n");
  write_encounter_db(d / "db" / "groundtruth_x.db", 0.2);
  std::ofstream(d / "world" / "sim.log")
      << "orcamesh_sim: COLLISION drone1-drone2 at t=3.0 s\n"
      << "collision drone1 drone2 start_s=2.850 end_s=3.150 max_depth_m=0.400\n"
      << "sim_time_s=16.000 collisions=1 slips=0\n";
  const trial::TrialResult t = trial::load_mesh_trial(spec_, d.string());
  ASSERT_TRUE(t.error.empty()) << t.error;
  ASSERT_EQ(t.world_collisions.size(), 1u);
  EXPECT_EQ(t.world_collisions[0].a, 0u);
  EXPECT_EQ(t.world_collisions[0].b, 1u);
  EXPECT_DOUBLE_EQ(t.world_collisions[0].start_s, 2.85);
  EXPECT_DOUBLE_EQ(t.world_collisions[0].max_depth_m, 0.4);
  // 0.2 m apart with 0.6 m of summed radii: the scoring core sees the contact too.
  ASSERT_EQ(t.pairs.size(), 1u);
  EXPECT_TRUE(t.pairs[0].separation.collision);
}

TEST_F(MeshLogs, FailedTrial_IsRecordedWithItsReason_NotScored) {
  const fs::path d = write_trial_txt(1, "status=failed\nreason=timeout: the sim did not end\nwall_s=60\n");
  write_encounter_db(d / "db" / "groundtruth_x.db", 1.0);  // a partial database is not scored
  const trial::TrialResult t = trial::load_mesh_trial(spec_, d.string());
  EXPECT_NE(t.error.find("timeout: the sim did not end"), std::string::npos) << t.error;
  EXPECT_TRUE(t.pairs.empty());
  EXPECT_EQ(t.index, 1u);
}

TEST_F(MeshLogs, OkTrialWithoutOrWithTwoDatabases_IsFailed) {
  const fs::path d = write_trial_txt(0, "status=ok\n");
  EXPECT_NE(trial::load_mesh_trial(spec_, d.string()).error.find("found 0"), std::string::npos);
  write_encounter_db(d / "db" / "a.db", 1.0);
  write_encounter_db(d / "db" / "b.db", 1.0);
  EXPECT_NE(trial::load_mesh_trial(spec_, d.string()).error.find("found 2"), std::string::npos);
}

TEST_F(MeshLogs, TrialFolderWithoutTrialTxt_IsFailedUnderTheFolderIndex) {
  fs::create_directories(trial_dir(3) / "db");
  const trial::TrialResult t = trial::load_mesh_trial(spec_, trial_dir(3).string());
  EXPECT_EQ(t.index, 3u);
  EXPECT_NE(t.error.find("no trial.txt"), std::string::npos) << t.error;
}

TEST_F(MeshLogs, TrialOfAnotherExperiment_Throws) {
  const fs::path d = trial_dir(0);
  fs::create_directories(d);
  std::ofstream(d / "trial.txt") << "experiment=table1_head_on\ntrial=0\nstatus=ok\n";
  EXPECT_THROW(trial::load_mesh_trial(spec_, d.string()), std::runtime_error);
}

TEST_F(MeshLogs, Batch_TablesOnlyScoredTrials_CountsFailed_InTrialOrder_MarkedMesh) {
  for (std::size_t k : {2u, 0u}) {
    const fs::path d = write_trial_txt(k, "status=ok\nwall_s=20\n");
    write_encounter_db(d / "db" / "groundtruth.db", 1.0);
  }
  write_trial_txt(1, "status=failed\nreason=the sim ended with exit code 1\nwall_s=5\n");
  const trial::BatchResult b = trial::load_mesh_batch(spec_, run_.string());
  EXPECT_EQ(b.mode, trial::BatchMode::Mesh);
  ASSERT_EQ(b.trials.size(), 3u);
  EXPECT_EQ(b.trials[0].index, 0u);
  EXPECT_EQ(b.trials[1].index, 1u);
  EXPECT_EQ(b.trials[2].index, 2u);
  EXPECT_EQ(b.failed, 1u);
  EXPECT_EQ(b.table.total, 2u);
  EXPECT_EQ(b.table.count[static_cast<int>(scoring::Outcome::BothNonCooperative)], 2u);
  EXPECT_DOUBLE_EQ(b.wall_time_s, 45.0);
  EXPECT_NE(trial::summary_markdown(b).find("through the mesh"), std::string::npos);
  // The report marks every row, the failed one included.
  const fs::path out = run_ / "report";
  trial::write_report(b, out.string());
  std::ifstream csv(out / "outcomes.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "mode");
  int rows = 0, failed = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(line.substr(line.rfind(',') + 1), "mesh") << line;
    failed += line.find(",failed,") != std::string::npos;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(failed, 1);
}

TEST_F(MeshLogs, EmptyRunFolder_Throws) { EXPECT_THROW(trial::load_mesh_batch(spec_, run_.string()), std::runtime_error); }

}  // namespace
