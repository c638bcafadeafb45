// orcamesh_groundtruth_logger over real DDS (localhost mode, a domain of this test): a peer plays
// the simulator's motion capture (100 Hz) and drone1's detector and avoidance (detections and
// commands at 30 Hz, each with a yaw rate). Samples with hostile stamps or NaN, and commands
// with a yaw rate the simulator refuses, are counted and never become rows; the rows of the
// genuine samples around them are written, judged from the rows' own stamps, with their yaw rate.
#include <sqlite3.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/test_peer/hostile.hpp"
#include "orcamesh/test_peer/received.hpp"
#include "orcamesh/test_peer/service_process.hpp"
#include "orcamesh/test_peer/test_bed.hpp"

namespace mesh = orcamesh::mesh;
namespace peer = orcamesh::test_peer;

namespace {

using MocapT = orcamesh_msgs::msg::MocapFramePubSubType;
using DetT = orcamesh_msgs::msg::DetectionsPubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;

constexpr int kBurst = 20;
constexpr double kYawRate_radps = 0.25;  // every genuine command's (active yaw)

/// A command of vx along x with the yaw rate `yaw_rate_radps` (twist.angular.z).
geometry_msgs::msg::TwistStamped command(double stamp_s, double vx, double yaw_rate_radps) {
  auto c = peer::velocity(stamp_s, vx, 0.0, 0.0);
  c.twist().angular().z(yaw_rate_radps);
  return c;
}

/// One number from a query of the database (NaN when it gives none).
double query(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  double v = std::nan("");
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW &&
        sqlite3_column_type(st, 0) != SQLITE_NULL) {
      v = sqlite3_column_double(st, 0);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return v;
}

class LoggerOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = (std::filesystem::temp_directory_path() / ("logger_hostile_" + std::to_string(::getpid()) + ".db")).string();
    std::filesystem::remove(db_);
    bed_.emplace(std::vector<std::string>{ORCAMESH_SERVICE_EXE, "--scenario", ORCAMESH_SCENARIO, "--db", db_}, ORCAMESH_QOS_FILE,
                 "logger_test_peer");
    mocap_ = bed_->peer().make_writer<MocapT>(mesh::topics::mocap, mesh::QosKind::control, {}, {}, mesh::topics::world);
    det_ = bed_->peer().make_writer<DetT>(mesh::topics::detections, mesh::QosKind::control);
    cmd_ = bed_->peer().make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control);
    // 100 Hz: mocap each tick, detections and commands every third.
    world_.emplace(0.01, [this] {
      if (hostile_.take()) send_hostile();
      const double now = mesh::wall_now_s();
      mocap_.write(peer::mocap_frame(now));
      if (tick_++ % 3 == 0) {
        det_.write(peer::tag_detections("drone1", now));
        cmd_.write(command(now, 0.3, kYawRate_radps));
      }
    });
  }

  void TearDown() override {
    world_.reset();
    bed_.reset();
    // The database with SQLite's side files and the logger's bag beside it.
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(db_ + suffix);
    std::filesystem::remove_all(db_.substr(0, db_.size() - 3) + "_bag");
  }

  /// On the peer's thread, before its next genuine samples: a NaN command, commands with a NaN
  /// yaw rate and one beyond avoidance::kMaxYawRateCommand_radps (6 rad/s), then each topic at
  /// every hostile stamp.
  void send_hostile() {
    const double now = mesh::wall_now_s();
    cmd_.write(peer::velocity(now, std::nan(""), 0.0, 0.0));
    cmd_.write(command(now, 0.3, std::nan("")));
    cmd_.write(command(now, 0.3, 6.5));
    for (const auto& stamp : peer::hostile_stamps(now, kBurst)) {
      auto f = peer::mocap_frame(now);
      f.header().stamp(stamp);
      mocap_.write(f);
      auto d = peer::tag_detections("drone1", now);
      d.header().stamp(stamp);
      det_.write(d);
      auto c = command(now, 0.3, kYawRate_radps);
      c.header().stamp(stamp);
      cmd_.write(c);
    }
    hostile_.done(mesh::wall_now_s());
  }

  bool all_matched() const {
    return mocap_.stats().matched >= 1 && det_.stats().matched >= 1 && cmd_.stats().matched >= 1;
  }

  std::string db_;
  std::optional<peer::TestBed> bed_;
  mesh::Writer<MocapT> mocap_;
  mesh::Writer<DetT> det_;
  mesh::Writer<TwistT> cmd_;
  peer::OneShot hostile_;
  long tick_ = 0;
  std::optional<peer::Ticker> world_;
};

TEST_F(LoggerOverDds, GivenHostileSamplesThenItStaysUpCountsEachAndWritesTheRowsOfTheGenuineOnes) {
  for (int i = 0; i < 200 && !all_matched(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(all_matched()) << "the logger's readers did not match";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const double before_s = mesh::wall_now_s();
  hostile_.request();
  const double resumed = hostile_.wait_done();  // genuine samples follow at once
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(bed_->service().alive()) << "a hostile sample stopped the logger";
  const auto stopped = bed_->service().stop();
  EXPECT_TRUE(stopped.clean) << "the logger must exit cleanly on SIGTERM";
  const auto c = peer::counters_of(stopped.out, "groundtruth_logger");
  ASSERT_TRUE(c.has_value()) << stopped.out;
  // Each refused by its reader: the NaN command, the two bad yaw rates and 3 topics x (1 + kBurst)
  // stamped ahead.
  EXPECT_GE(c->get("rejected_samples").value_or(-1), 3 + 3 * (1 + kBurst)) << stopped.out;
  EXPECT_EQ(c->get("closing_row_written").value_or(-1), 1) << stopped.out;
  // No row carries a hostile stamp or NaN; the genuine rows before and after the hostile round
  // are there, the first after it within 0.2 s of the peer's resuming (rows carry the samples'
  // own stamps), and every row accepted was written.
  for (const char* table : {"mocap", "detection", "velocity"}) {
    const std::string t = table;
    EXPECT_EQ(query(db_, "SELECT COUNT(*) FROM " + t + " WHERE stamp_s > " + std::to_string(resumed + 30.0)), 0.0)
        << t << ": a row with a hostile stamp";
    EXPECT_GE(query(db_, "SELECT COUNT(*) FROM " + t + " WHERE stamp_s < " + std::to_string(before_s)), 10.0) << t;
    const double first_after = query(db_, "SELECT MIN(stamp_s) FROM " + t + " WHERE stamp_s >= " + std::to_string(resumed));
    ASSERT_FALSE(std::isnan(first_after)) << t << ": no row from the genuine samples after the hostile ones";
    EXPECT_LE(first_after - resumed, 0.2) << t;
  }
  EXPECT_EQ(query(db_, "SELECT COUNT(*) FROM velocity WHERE vx IS NULL OR vx <> 0.3"), 0.0) << "a NaN or hostile velocity row";
  // Every command row keeps the command's yaw rate; none has a refused one.
  EXPECT_EQ(query(db_, "SELECT COUNT(*) FROM velocity WHERE yaw_rate_radps IS NULL OR yaw_rate_radps <> " +
                           std::to_string(kYawRate_radps)),
            0.0)
      << "a command row without its yaw rate, or with a refused one";
  EXPECT_GE(query(db_, "SELECT COUNT(*) FROM velocity WHERE kind = 'command' AND yaw_rate_radps = " +
                           std::to_string(kYawRate_radps)),
            20.0);
  EXPECT_EQ(c->get("mocap_written"), c->get("mocap_accepted")) << stopped.out;
  EXPECT_EQ(c->get("velocity_dropped").value_or(-1), 0) << stopped.out;
}

}  // namespace
