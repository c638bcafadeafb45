#include "orcamesh/scoring/logdb.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <limits>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "orcamesh/scoring/scoring.hpp"

namespace orcamesh::scoring::logdb {
namespace {

namespace fs = std::filesystem;

class LogDb : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("orcamesh_logdb_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  static RunMetadata meta() {
    RunMetadata m;
    m.scenario = "head_on.yaml";
    m.seed = 42;
    m.versions = "orcamesh test";
    m.drones = {{"drone1", Ellipsoid{0.3, 0.15}}, {"drone2", Ellipsoid{0.3, 0.15}}};
    return m;
  }
  fs::path dir_;
};

// A head-on run as the logger would record it: mocap at 100 Hz, estimates and avoidance at
// 30 Hz, both drones pushed to opposite sides (smooth), no contact.
void log_head_on(LogWriter& w) {
  for (int k = 0; k <= 800; ++k) {
    const double t = k * 0.01;
    w.push(MocapRow{t, "drone1", Vec3(-4 + t, 0.0, 2), Vec3(1, 0, 0), Quat::Identity()});
    w.push(MocapRow{t, "drone2", Vec3(4 - t, 0.8, 2), Vec3(-1, 0, 0), Quat::Identity()});
  }
  for (int k = 0; k <= 240; ++k) {
    const double t = k / 30.0;
    const Vec3 p12(8 - 2 * t, 0.8, 0);
    w.push(RelativeStateRow{t, "drone1", "drone2", 0.97 * p12, Vec3(-2, 0, 0), true, 0.0});
    w.push(RelativeStateRow{t, "drone2", "drone1", -0.97 * p12, Vec3(2, 0, 0), true, 0.0});
    if (t > 1.0 && t < 3.0) {
      // Half-spaces that push each drone to its own left (drone1 +y, drone2 -y).
      w.push(correction_row(t, "drone1", "drone2", Vec3(0, 0.4, 0), Vec3(0, 0.2, 0), Vec3(0, 1, 0), true,
                            Vec3(1, 0, 0)));
      w.push(correction_row(t, "drone2", "drone1", Vec3(0, -0.4, 0), Vec3(0, -0.2, 0), Vec3(0, -1, 0), true,
                            Vec3(-1, 0, 0)));
    }
    w.push(AvoidanceRow{t, "drone1", 0, "", Vec3(1, 0, 0), Vec3(1, 0.2, 0), true, 0.0});
    w.push(VelocityRow{t, "drone1", VelocityRow::Kind::Preferred, Vec3(1, 0, 0)});
  }
  w.push(EventRow{2.0, "drone1", "preferred_velocity", "deadline_missed", "period 0.1 s"});
}

TEST_F(LogDb, RoundTripGivesTheSameScoreAsTheSeriesItRecorded) {
  {
    LogWriter w(path("run.db"), meta());
    log_head_on(w);
    w.close();
    const auto st = w.stats();
    EXPECT_EQ(st[0].written, 2u * 801u);  // mocap
    for (const TableStats& s : st) {
      EXPECT_EQ(s.dropped, 0u);
      EXPECT_EQ(s.accepted, s.written);
    }
  }
  const TrialRecord rec = load_trial_record(path("run.db"));
  EXPECT_EQ(rec.scenario, "head_on.yaml");
  EXPECT_EQ(rec.seed, 42u);
  ASSERT_EQ(rec.drones.size(), 2u);
  EXPECT_DOUBLE_EQ(rec.drone("drone1").shape.radius_xy_m, 0.3);
  EXPECT_EQ(rec.drone("drone1").truth.samples().size(), 801u);
  EXPECT_EQ(rec.drone("drone2").estimates.size(), 241u);
  EXPECT_EQ(rec.drone("drone1").commands.size(), 241u);
  ASSERT_FALSE(rec.drone("drone1").corrections.empty());
  EXPECT_TRUE(rec.drone("drone1").corrections[0].in_velocity_obstacle);  // u . n > 0
  EXPECT_TRUE(rec.drone("drone1").corrections[0].push_mps.isApprox(Vec3(0, 0.2, 0)));

  const PairOutcome p = score_pair(rec, "drone1", "drone2", {});
  EXPECT_EQ(p.outcome, Outcome::Smooth);
  EXPECT_TRUE(p.avoided);
  EXPECT_FALSE(p.separation.collision);
  EXPECT_NEAR(p.separation.min_center_distance_m, 0.8, 1e-9);
  const EstimateErrorReport e = score_estimate_error({rec}, {});
  EXPECT_GT(e.used, 0u);
  for (const ErrorBin& b : e.bins) {
    if (b.count > 0) {
      EXPECT_LT(b.mean_los_m, 0.0);  // 3 % short: underestimated
    }
  }
  const auto run = load_run_metadata(path("run.db"));
  bool closed = false;
  for (const auto& [k, v] : run) closed = closed || k == "closed_unix_s";
  EXPECT_TRUE(closed);
}

TEST_F(LogDb, StuckDiskDropsAndCountsRowsButNeverBlocksPush) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> transactions{0};
  WriterParams wp;
  wp.queue_capacity = 100;
  wp.max_batch_delay_s = 0.01;
  wp.before_transaction = [&, released] {
    if (transactions++ == 0) released.wait();  // the first transaction hangs like a dead disk
  };
  LogWriter w(path("stuck.db"), meta(), wp);
  // Wait until the writer is inside its first (stuck) transaction.
  while (transactions.load() == 0) std::this_thread::yield();
  std::size_t ok = 0;
  for (int k = 0; k < 1000; ++k) ok += w.push(MocapRow{k * 0.01, "drone1", Vec3::Zero(), Vec3::Zero(), Quat::Identity()});
  EXPECT_EQ(ok, 100u);  // exactly the queue's capacity was kept; push returned every time
  EXPECT_EQ(w.stats()[0].dropped, 900u);
  release.set_value();
  w.close();
  const auto st = w.stats();
  EXPECT_EQ(st[0].written, 100u);
  bool found = false;
  for (const auto& [name, s] : load_drops(path("stuck.db"))) {
    if (name != "mocap") continue;
    found = true;
    EXPECT_EQ(s.dropped, 900u);
    EXPECT_EQ(s.written, 100u);
    EXPECT_EQ(s.accepted, 100u);
  }
  EXPECT_TRUE(found);
}

TEST_F(LogDb, ExistingFileIsRefusedOneDatabasePerRun) {
  { LogWriter w(path("a.db"), meta()); }
  EXPECT_THROW(LogWriter(path("a.db"), meta()), std::runtime_error);
  EXPECT_THROW(load_trial_record(path("missing.db")), std::runtime_error);
}

TEST_F(LogDb, NonFiniteNumbersAreStoredAsNullAndPushAfterCloseIsCounted) {
  LogWriter w(path("nan.db"), meta());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(w.push(MocapRow{0.0, "drone1", Vec3(nan, 0, 0), Vec3::Zero(), Quat::Identity()}));
  EXPECT_TRUE(w.push(MocapRow{0.01, "drone1", Vec3(1, 0, 0), Vec3::Zero(), Quat::Identity()}));
  w.close();
  w.close();  // idempotent
  EXPECT_FALSE(w.push(EventRow{1.0, "drone1", "t", "k", ""}));
  EXPECT_EQ(w.stats()[6].dropped, 1u);
  const TrialRecord rec = load_trial_record(path("nan.db"));
  // The NULL comes back as NaN and the trajectory refuses that sample.
  EXPECT_EQ(rec.drone("drone1").truth.samples().size(), 1u);
  EXPECT_EQ(rec.drone("drone1").truth.rejected(), 1u);
}

TEST_F(LogDb, BadWriterParamsThrow) {
  WriterParams wp;
  wp.queue_capacity = 0;
  EXPECT_THROW(LogWriter(path("b.db"), meta(), wp), std::invalid_argument);
  EXPECT_STREQ(table_name(2), "relative_state");
}

}  // namespace
}  // namespace orcamesh::scoring::logdb
