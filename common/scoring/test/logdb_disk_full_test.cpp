// LogWriter on a real full disk: each test mounts a 256 KiB tmpfs, fills it with a filler file
// until write() says ENOSPC, and frees it again by deleting the filler.
//
// Needs root (CAP_SYS_ADMIN): the process first moves into a private mount namespace
// (unshare(CLONE_NEWNS), / made private), so the mount is seen by no other process and goes
// away with this one. When that is refused the tests FAIL with the reason; they never skip.

#include <fcntl.h>
#include <sched.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "orcamesh/scoring/logdb.hpp"
#include "logdb_test_support.hpp"

namespace orcamesh::scoring::logdb {
namespace {

namespace fs = std::filesystem;

constexpr unsigned long kDiskBytes = 256 * 1024;

using test::describe;
using test::wait_until;

// Fractional values: SQLite stores integral REALs as small integers, and these rows must take
// their full size (about 75 bytes each).
MocapRow mocap(double t, const std::string& drone) {
  return MocapRow{t, drone, Vec3(0.123 + t, 0.456 + t, 2.789), Vec3(1.0101, 0.0202, 0.0303), Quat::Identity()};
}

// Holds the writer thread before its next transaction, so a test knows which rows go into
// which batch.
class Gate {
 public:
  void hook() {
    std::unique_lock<std::mutex> lock(m_);
    if (!paused_) return;
    waiting_ = true;
    cv_.notify_all();
    cv_.wait(lock, [&] { return !paused_; });
    waiting_ = false;
  }
  void pause_and_wait_for_writer() {
    std::unique_lock<std::mutex> lock(m_);
    paused_ = true;
    cv_.wait(lock, [&] { return waiting_; });
  }
  void resume() {
    std::lock_guard<std::mutex> lock(m_);
    paused_ = false;
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool paused_ = false, waiting_ = false;
};

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    static bool unshared = false;
    if (!unshared) {
      ASSERT_EQ(::unshare(CLONE_NEWNS), 0)
          << "unshare(CLONE_NEWNS) refused (this test needs root to mount a tmpfs): " << std::strerror(errno);
      ASSERT_EQ(::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr), 0)
          << "making / private in the new mount namespace: " << std::strerror(errno);
      unshared = true;
    }
    dir_ = fs::temp_directory_path() /
           ("orcamesh_logdb_full_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    ASSERT_EQ(::mount("tmpfs", dir_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=256k,mode=0700"), 0)
        << "mount -t tmpfs -o size=256k on " << dir_ << ": " << std::strerror(errno);
    mounted_ = true;
    struct statvfs v {};
    ASSERT_EQ(::statvfs(dir_.c_str(), &v), 0);
    ASSERT_EQ(v.f_blocks * v.f_frsize, kDiskBytes) << "not the 256 KiB tmpfs";
  }
  void TearDown() override {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  static RunMetadata meta() {
    RunMetadata m;
    m.scenario = "full_disk";
    m.drones = {{"drone1", Ellipsoid{0.3, 0.15}}};
    return m;
  }
  // Writes a filler file until the file system has no free block; returns its size.
  std::size_t fill() {
    const int fd = ::open((dir_ / "filler").c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600);
    EXPECT_GE(fd, 0) << std::strerror(errno);
    std::vector<char> block(4096, 'x');
    std::size_t total = 0;
    for (;;) {
      const ssize_t n = ::write(fd, block.data(), block.size());
      if (n <= 0) {
        EXPECT_EQ(errno, ENOSPC) << std::strerror(errno);
        break;
      }
      total += static_cast<std::size_t>(n);
    }
    ::close(fd);
    struct statvfs v {};
    ::statvfs(dir_.c_str(), &v);
    EXPECT_EQ(v.f_bavail, 0u) << "the disk is not full";
    return total;
  }
  void free_space() { fs::remove(dir_ / "filler"); }
  static bool has_closed_row(const std::string& db) {
    for (const auto& [k, v] : load_run_metadata(db)) {
      if (k == "closed_unix_s") return true;
    }
    return false;
  }

  fs::path dir_;
  bool mounted_ = false;
};

TEST_F(FullDisk, ABatchThatMeetsAFullDiskIsRolledBackCountedAsDroppedAndTheWriterRecovers) {
  Gate gate;
  WriterParams wp;
  wp.max_batch_delay_s = 0.02;
  wp.in_transaction = [&gate] { gate.hook(); };
  LogWriter w(path("full.db"), meta(), wp);

  // GIVEN 20 rows on the disk
  for (int k = 0; k < 20; ++k) w.push(mocap(k * 0.01, "drone1"));
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].written == 20u; }, 5.0));

  // WHEN the disk is full and a batch of 10000 rows (about 750 KB, more than the whole disk)
  // is written
  EXPECT_GT(fill(), 0u);
  gate.pause_and_wait_for_writer();
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(w.push(mocap(0.5 + k * 1e-5, "lost")));
  gate.resume();

  // THEN the batch is lost, counted per table as dropped, with SQLite's reason
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].write_failed == 10000u; }, 10.0)) << describe(w.counters());
  WriterCounters c = w.counters();
  EXPECT_EQ(c.tables[0].dropped, 10000u);
  EXPECT_EQ(c.tables[0].written, 20u);
  EXPECT_GE(c.transactions_failed, 1u);
  EXPECT_NE(c.last_error.find("full"), std::string::npos) << c.last_error;
  // and no transaction is left open: another connection takes the write lock (an open
  // transaction of the writer would hold it for good)
  {
    sqlite3* other = nullptr;
    ASSERT_EQ(sqlite3_open_v2(path("full.db").c_str(), &other, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
    sqlite3_busy_timeout(other, 3000);
    EXPECT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(other);
    sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_close(other);
  }

  // WHEN room is made again, later rows are written
  free_space();
  for (int k = 0; k < 30; ++k) w.push(mocap(1.0 + k * 0.01, "drone1"));
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].written == 50u; }, 5.0)) << describe(w.counters());
  c = w.close();

  // THEN the counters add up, the closing row is there, and the file says the same
  EXPECT_TRUE(c.closing_row_written) << describe(c);
  EXPECT_EQ(c.close_attempts, 1);
  EXPECT_EQ(c.tables[0].accepted, 10050u);
  EXPECT_EQ(c.tables[0].accepted, c.tables[0].written + c.tables[0].write_failed);
  EXPECT_EQ(c.tables[0].written, 50u);
  EXPECT_EQ(c.tables[0].dropped, 10000u);
  const TrialRecord rec = load_trial_record(path("full.db"));
  EXPECT_EQ(rec.drone("drone1").truth.samples().size(), 50u);
  for (const DroneRecord& d : rec.drones) EXPECT_NE(d.name, "lost");
  EXPECT_TRUE(has_closed_row(path("full.db")));
  bool found = false;
  for (const auto& [name, s] : load_drops(path("full.db"))) {
    if (name != "mocap") continue;
    found = true;
    EXPECT_EQ(s.accepted, 10050u);
    EXPECT_EQ(s.written, 50u);
    EXPECT_EQ(s.dropped, 10000u);
    EXPECT_EQ(s.write_failed, 10000u);
  }
  EXPECT_TRUE(found);
}

TEST_F(FullDisk, ADiskStillFullAtCloseIsReportedAsTheClosingRowNotWritten) {
  WriterParams wp;
  wp.max_batch_delay_s = 0.02;
  wp.close_attempts = 3;
  wp.close_retry_delay_s = 0.05;
  LogWriter w(path("full.db"), meta(), wp);
  for (int k = 0; k < 20; ++k) w.push(mocap(k * 0.01, "drone1"));
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].written == 20u; }, 5.0));
  fill();
  const WriterCounters c = w.close();
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.closing_row_written);
  EXPECT_EQ(c.close_attempts, 3);
  EXPECT_NE(c.last_error.find("full"), std::string::npos) << c.last_error;
  EXPECT_EQ(c.tables[0].written, 20u);
  EXPECT_EQ(c.tables[0].write_failed, 0u);
  EXPECT_EQ(w.close().close_attempts, 3);  // idempotent: the same account, no new attempts
  // What was committed is all there once the disk has room to open it.
  free_space();
  EXPECT_EQ(load_trial_record(path("full.db")).drone("drone1").truth.samples().size(), 20u);
  EXPECT_FALSE(has_closed_row(path("full.db")));
}

TEST_F(FullDisk, TheClosingRowIsRetriedUntilTheDiskHasRoomAgain) {
  std::atomic<LogWriter*> writer{nullptr};
  std::atomic<bool> freed{false};
  WriterParams wp;
  wp.max_batch_delay_s = 0.02;
  wp.close_attempts = 20;
  wp.close_retry_delay_s = 0.05;
  // Before the second attempt of close(): the first one has failed on the full disk.
  wp.in_transaction = [&] {
    LogWriter* lw = writer.load();
    if (lw != nullptr && !freed && lw->counters().close_attempts == 1) {
      free_space();
      freed = true;
    }
  };
  LogWriter w(path("full.db"), meta(), wp);
  writer = &w;
  for (int k = 0; k < 20; ++k) w.push(mocap(k * 0.01, "drone1"));
  ASSERT_TRUE(wait_until([&] { return w.stats()[0].written == 20u; }, 5.0));
  fill();
  const WriterCounters c = w.close();
  writer = nullptr;
  EXPECT_TRUE(freed);
  EXPECT_TRUE(c.closing_row_written) << describe(c);
  EXPECT_EQ(c.close_attempts, 2);
  EXPECT_GE(c.transactions_failed, 1u);
  EXPECT_TRUE(has_closed_row(path("full.db")));
  for (const auto& [name, s] : load_drops(path("full.db"))) {
    if (name == "mocap") {
      EXPECT_EQ(s.written, 20u);
    }
  }
}

TEST_F(FullDisk, ADatabaseThatCannotBeCreatedThrowsAndLeavesNoFileBehind) {
  fill();
  EXPECT_THROW(LogWriter(path("new.db"), meta()), std::runtime_error);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir_)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"filler"});
}

}  // namespace
}  // namespace orcamesh::scoring::logdb
