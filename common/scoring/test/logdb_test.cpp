#include "orcamesh/scoring/logdb.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <sqlite3.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "orcamesh/scoring/scoring.hpp"
#include "logdb_test_support.hpp"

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

using test::describe;
using test::wait_until;

MocapRow mocap(double t, const std::string& drone) {
  return MocapRow{t, drone, Vec3(0.1 + t, 0.2, 2.0), Vec3(1.0, 0.0, 0.0), Quat::Identity()};
}

// A second SQLite connection to the writer's file (as the sqlite3 shell would be).
struct OtherConnection {
  sqlite3* db = nullptr;
  explicit OtherConnection(const std::string& path, int busy_timeout_ms) {
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
    sqlite3_busy_timeout(db, busy_timeout_ms);
  }
  ~OtherConnection() { sqlite3_close(db); }
  OtherConnection(const OtherConnection&) = delete;
  OtherConnection& operator=(const OtherConnection&) = delete;
  int exec(const char* sql) { return sqlite3_exec(db, sql, nullptr, nullptr, nullptr); }
};

TEST_F(LogDb, RoundTripGivesTheSameScoreAsTheSeriesItRecorded) {
  {
    LogWriter w(path("run.db"), meta());
    log_head_on(w);
    const WriterCounters c = w.close();
    const auto st = w.stats();
    EXPECT_EQ(st[0].written, 2u * 801u);  // mocap
    for (const TableStats& s : st) {
      EXPECT_EQ(s.dropped, 0u);
      EXPECT_EQ(s.write_failed, 0u);
      EXPECT_EQ(s.accepted, s.written);
    }
    EXPECT_TRUE(c.closed);
    EXPECT_TRUE(c.closing_row_written);
    EXPECT_EQ(c.close_attempts, 1);
    EXPECT_EQ(c.transactions_failed, 0u);
    EXPECT_TRUE(c.last_error.empty());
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
  wp.in_transaction = [&, released] {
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

TEST_F(LogDb, AFailureInsideATransactionIsRolledBackCountedAndTheNextBatchIsWritten) {
  // SQLite rolls a transaction back by itself on a full disk; a failure it leaves open (here
  // the hook throws between BEGIN and COMMIT) must be rolled back by the writer, or every later
  // BEGIN fails.
  std::mutex m;
  std::condition_variable cv;
  int calls = 0;
  bool holding = false, released = false;
  WriterParams wp;
  wp.max_batch_delay_s = 0.02;
  wp.in_transaction = [&] {
    std::unique_lock<std::mutex> lock(m);
    const int i = ++calls;
    if (i == 3) {  // hold this (empty) transaction while the test queues the batch of call 4
      holding = true;
      cv.notify_all();
      cv.wait(lock, [&] { return released; });
    }
    if (i == 4) throw std::runtime_error("injected failure");
  };
  LogWriter w(path("fail.db"), meta(), wp);
  {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return holding; });
  }
  for (int k = 0; k < 100; ++k) w.push(mocap(k * 0.01, "lost"));
  {
    std::lock_guard<std::mutex> lock(m);
    released = true;
  }
  cv.notify_all();
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].write_failed == 100u; }, 5.0)) << describe(w.counters());
  for (int k = 0; k < 50; ++k) w.push(mocap(1.0 + k * 0.01, "drone1"));
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].written == 50u; }, 5.0)) << describe(w.counters());
  const WriterCounters c = w.close();
  EXPECT_TRUE(c.closing_row_written) << describe(c);
  EXPECT_EQ(c.transactions_failed, 1u);
  EXPECT_NE(c.last_error.find("injected failure"), std::string::npos);
  EXPECT_EQ(c.tables[0].accepted, 150u);
  EXPECT_EQ(c.tables[0].written, 50u);
  EXPECT_EQ(c.tables[0].write_failed, 100u);
  EXPECT_EQ(c.tables[0].dropped, 100u);
  const TrialRecord rec = load_trial_record(path("fail.db"));
  EXPECT_EQ(rec.drone("drone1").truth.samples().size(), 50u);
  for (const DroneRecord& d : rec.drones) EXPECT_NE(d.name, "lost");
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
  wp = {};
  wp.busy_timeout_s = -1.0;
  EXPECT_THROW(wp.validate(), std::invalid_argument);
  wp = {};
  wp.close_attempts = 0;
  EXPECT_THROW(wp.validate(), std::invalid_argument);
  wp = {};
  wp.close_retry_delay_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(wp.validate(), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path("b.db")));
  EXPECT_STREQ(table_name(2), "relative_state");
}

TEST_F(LogDb, CounterFieldsNameEveryTableInSchemaOrderThenTheTransactionsAndTheClose) {
  WriterCounters c;
  c.tables[0] = TableStats{10, 3, 8, 2};
  c.tables[6] = TableStats{1, 0, 1, 0};
  c.transactions_committed = 4;
  c.transactions_failed = 1;
  c.closed = true;
  c.close_attempts = 5;
  const auto f = counter_fields(c);
  ASSERT_EQ(f.size(), 4 * kTables + 5);
  const std::vector<std::pair<std::string, double>> head = {
      {"mocap_accepted", 10}, {"mocap_written", 8}, {"mocap_dropped", 3}, {"mocap_write_failed", 2},
      {"detection_accepted", 0}};
  for (std::size_t i = 0; i < head.size(); ++i) EXPECT_EQ(f[i], head[i]);
  EXPECT_EQ(f[4 * 6], (std::pair<std::string, double>{"event_accepted", 1}));
  const std::vector<std::pair<std::string, double>> tail = {{"transactions_committed", 4},
                                                            {"transactions_failed", 1},
                                                            {"closed", 1},
                                                            {"closing_row_written", 0},
                                                            {"close_attempts", 5}};
  for (std::size_t i = 0; i < tail.size(); ++i) EXPECT_EQ(f[4 * kTables + i], tail[i]);
  for (std::size_t k = 0; k < kTables; ++k) EXPECT_EQ(f[4 * k].first, std::string(table_name(k)) + "_accepted");
}

TEST_F(LogDb, WritersOpenedInTheSameSecondInOneFolderGetDistinctFiles) {
  std::vector<std::unique_ptr<LogWriter>> writers;
  for (int i = 0; i < 5; ++i) writers.push_back(std::make_unique<LogWriter>(UniqueFileIn{dir_.string()}, meta()));
  std::set<std::string> paths, seconds;
  for (const auto& w : writers) {
    paths.insert(w->path());
    const std::string name = fs::path(w->path()).filename().string();
    EXPECT_EQ(fs::path(w->path()).parent_path(), dir_);
    EXPECT_EQ(name.rfind("groundtruth_", 0), 0u) << name;
    EXPECT_EQ(fs::path(name).extension(), ".db") << name;
    EXPECT_NE(name.find("_" + std::to_string(::getpid())), std::string::npos) << name;
    seconds.insert(name.substr(0, std::string("groundtruth_yyyymmddTHHMMSS").size()));
  }
  EXPECT_EQ(paths.size(), writers.size());
  EXPECT_LT(seconds.size(), writers.size());  // some of them did open in the same second
  for (const auto& w : writers) {
    w->push(EventRow{1.0, "drone1", "t", "k", w->path()});
    EXPECT_TRUE(w->close().closing_row_written);
    EXPECT_EQ(load_run_metadata(w->path()).size(), 6u);  // five at start, closed_unix_s
  }
}

TEST_F(LogDb, ANameTakenInTheSameMillisecondGetsACounterSuffix) {
  // Every name this process could be given in the next second is taken (as by a run of the
  // same pid in the same millisecond), so the writer must add _2.
  const auto now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  for (long long ms = now_ms; ms < now_ms + 1000; ++ms) {
    const std::time_t secs = static_cast<std::time_t>(ms / 1000);
    std::tm utc{};
    gmtime_r(&secs, &utc);
    char stamp[64];
    std::strftime(stamp, sizeof stamp, "run_%Y%m%dT%H%M%S", &utc);
    char name[128];
    std::snprintf(name, sizeof name, "%s.%03dZ_%d.db", stamp, static_cast<int>(ms % 1000), static_cast<int>(::getpid()));
    std::ofstream(dir_ / name) << "taken";
  }
  LogWriter w(UniqueFileIn{dir_.string(), "run_"}, meta());
  const std::string name = fs::path(w.path()).filename().string();
  EXPECT_NE(name.find("_" + std::to_string(::getpid()) + "_2.db"), std::string::npos) << name;
  EXPECT_TRUE(w.close().closing_row_written);
  EXPECT_EQ(load_run_metadata(w.path()).size(), 6u);
}

TEST_F(LogDb, AWriteLockHeldShorterThanTheBusyTimeoutDelaysTheBatchButLosesNothing) {
  WriterParams wp;
  wp.max_batch_delay_s = 0.02;
  wp.busy_timeout_s = 5.0;
  LogWriter w(path("busy.db"), meta(), wp);
  OtherConnection other(path("busy.db"), 5000);
  ASSERT_EQ(other.exec("BEGIN IMMEDIATE"), SQLITE_OK);  // the write lock, held for 1 s
  for (int k = 0; k < 100; ++k) w.push(mocap(k * 0.01, "drone1"));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_EQ(w.stats()[0].written, 0u);  // the writer really waited for the lock
  ASSERT_EQ(other.exec("COMMIT"), SQLITE_OK);
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].written == 100u; }, 5.0));
  const WriterCounters c = w.close();
  EXPECT_EQ(c.transactions_failed, 0u) << c.last_error;
  EXPECT_EQ(c.tables[0].write_failed, 0u);
  EXPECT_EQ(c.tables[0].dropped, 0u);
  EXPECT_TRUE(c.closing_row_written);
  EXPECT_EQ(load_trial_record(path("busy.db")).drone("drone1").truth.samples().size(), 100u);
}

TEST_F(LogDb, ALockHeldLongerThanTheBusyTimeoutCostsThatBatchCountedAndTheNextIsWritten) {
  WriterParams wp;
  wp.max_batch_delay_s = 0.02;
  wp.busy_timeout_s = 0.1;
  LogWriter w(path("locked.db"), meta(), wp);
  OtherConnection other(path("locked.db"), 5000);
  ASSERT_EQ(other.exec("BEGIN IMMEDIATE"), SQLITE_OK);
  for (int k = 0; k < 100; ++k) w.push(mocap(k * 0.01, "lost"));
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].write_failed == 100u; }, 5.0));
  EXPECT_NE(w.counters().last_error.find("locked"), std::string::npos) << w.counters().last_error;
  ASSERT_EQ(other.exec("COMMIT"), SQLITE_OK);
  for (int k = 0; k < 50; ++k) w.push(mocap(1.0 + k * 0.01, "drone1"));
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].written == 50u; }, 5.0));
  const WriterCounters c = w.close();
  EXPECT_TRUE(c.closing_row_written);
  EXPECT_GE(c.transactions_failed, 1u);
  EXPECT_EQ(c.tables[0].accepted, 150u);
  EXPECT_EQ(c.tables[0].written, 50u);
  EXPECT_EQ(c.tables[0].write_failed, 100u);
  EXPECT_EQ(c.tables[0].dropped, 100u);
  const TrialRecord rec = load_trial_record(path("locked.db"));
  EXPECT_EQ(rec.drone("drone1").truth.samples().size(), 50u);
  for (const DroneRecord& d : rec.drones) EXPECT_NE(d.name, "lost");
  for (const auto& [name, s] : load_drops(path("locked.db"))) {
    if (name != "mocap") continue;
    EXPECT_EQ(s.write_failed, 100u);
    EXPECT_EQ(s.dropped, 100u);
    EXPECT_EQ(s.written, 50u);
  }
}

}  // namespace
}  // namespace orcamesh::scoring::logdb
