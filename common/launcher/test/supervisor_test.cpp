// The supervisor driven with small shell commands (real processes, no DDS).
#include "orcamesh/launcher/supervisor.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace orcamesh::launcher {
namespace {

namespace fs = std::filesystem;

class SupervisorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("orcamesh_supervisor_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ProcessSpec sh(const std::string& name, const std::string& script, const std::string& restart = "no") {
    ProcessSpec p;
    p.name = name;
    p.argv = {"/bin/sh", "-c", script};
    p.restart = parse_restart(restart);
    p.log_path = (dir_ / (name + ".log")).string();
    p.working_dir = dir_.string();
    p.stop_grace_period_s = 5.0;
    return p;
  }
  SupervisorOptions quiet() {
    SupervisorOptions o;
    o.verbose = false;
    o.backoff.initial_delay_s = 0.01;
    o.backoff.max_delay_s = 0.05;
    return o;
  }
  std::string read(const std::string& file) {
    std::ifstream in(dir_ / file);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(SupervisorTest, OnFailureWithMaxRetriesRunsOnePlusNTimesThenGivesUp) {
  Supervisor s({sh("flaky", "echo ran >> runs.txt; exit 3", "on-failure:2")}, quiet());
  EXPECT_EQ(s.run(), 1);  // the service failed for good
  const ServiceRecord& r = s.records()[0];
  EXPECT_EQ(r.starts, 3);
  EXPECT_EQ(r.restarts, 2);
  ASSERT_TRUE(r.last_exit);
  EXPECT_FALSE(r.last_exit->signaled);
  EXPECT_EQ(r.last_exit->code, 3);
  EXPECT_EQ(count(read("runs.txt"), "ran"), 3);
  EXPECT_EQ(count(read("flaky.log"), "=== orcamesh_launch: start"), 3);
}

TEST_F(SupervisorTest, CleanExitUnderOnFailureIsNotRestarted) {
  Supervisor s({sh("ok", "exit 0", "on-failure")}, quiet());
  EXPECT_EQ(s.run(), 0);
  EXPECT_EQ(s.records()[0].starts, 1);
}

TEST_F(SupervisorTest, ServiceEnvironmentAndWorkingDirAreApplied) {
  ProcessSpec p = sh("env", "test \"$ORCA_TEST_VAR\" = 'a b' && pwd > where.txt");
  p.environment = {{"ORCA_TEST_VAR", "a b"}};
  Supervisor s({p}, quiet());
  EXPECT_EQ(s.run(), 0);
  EXPECT_EQ(s.records()[0].last_exit->code, 0);
  EXPECT_EQ(fs::path(read("where.txt").substr(0, read("where.txt").size() - 1)), dir_);
}

TEST_F(SupervisorTest, CompletedSuccessfullyDependencyRunsFirst) {
  ProcessSpec first = sh("prepare", "sleep 0.2; touch ready");
  ProcessSpec second = sh("use", "test -f ready");
  second.depends_on = {{"prepare", DependsCondition::kCompletedSuccessfully}};
  Supervisor s({first, second}, quiet());
  EXPECT_EQ(s.run(), 0);
  EXPECT_EQ(s.records()[1].starts, 1);
  EXPECT_EQ(s.records()[1].last_exit->code, 0);
}

TEST_F(SupervisorTest, FailedCompletedSuccessfullyDependencyPreventsTheStart) {
  ProcessSpec first = sh("prepare", "exit 4");
  ProcessSpec second = sh("use", "true");
  second.depends_on = {{"prepare", DependsCondition::kCompletedSuccessfully}};
  Supervisor s({first, second}, quiet());
  EXPECT_EQ(s.run(), 1);
  EXPECT_EQ(s.records()[1].starts, 0);
  EXPECT_NE(s.records()[1].last_error.find("dependency"), std::string::npos);
}

TEST_F(SupervisorTest, DurationStopsLongRunningServicesWithTheirStopSignal) {
  SupervisorOptions o = quiet();
  o.duration_s = 0.3;
  ProcessSpec a = sh("a", "exec sleep 60", "always");
  ProcessSpec b = sh("b", "exec sleep 60", "always");
  b.stop_signal = SIGINT;
  Supervisor s({a, b}, o);
  EXPECT_EQ(s.run(), 0);
  for (const ServiceRecord& r : s.records()) {
    EXPECT_FALSE(r.running);
    EXPECT_EQ(r.starts, 1) << r.name;  // stopping restarts nothing
    ASSERT_TRUE(r.last_exit);
    EXPECT_TRUE(r.last_exit->signaled);
  }
  EXPECT_EQ(s.records()[0].last_exit->code, SIGTERM);
  EXPECT_EQ(s.records()[1].last_exit->code, SIGINT);
}

TEST_F(SupervisorTest, ServiceIgnoringItsStopSignalIsKilledAfterTheGracePeriod) {
  SupervisorOptions o = quiet();
  o.duration_s = 0.2;
  ProcessSpec p = sh("stubborn", "trap '' TERM; sleep 60");
  p.stop_grace_period_s = 0.3;
  Supervisor s({p}, o);
  EXPECT_EQ(s.run(), 0);
  ASSERT_TRUE(s.records()[0].last_exit);
  EXPECT_TRUE(s.records()[0].last_exit->signaled);
  EXPECT_EQ(s.records()[0].last_exit->code, SIGKILL);
}

TEST_F(SupervisorTest, GrandchildrenAreStoppedWithTheirService) {
  SupervisorOptions o = quiet();
  o.duration_s = 0.5;
  Supervisor s({sh("parent", "sleep 60 & echo $! > child.pid; wait")}, o);
  EXPECT_EQ(s.run(), 0);
  const int pid = std::stoi(read("child.pid"));
  // The grandchild is re-parented and reaped by init; give that up to 5 s.
  bool gone = false;
  for (int i = 0; i < 100 && !gone; ++i) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!stat || !std::getline(stat, line)) {
      gone = true;
    } else {
      const auto paren = line.rfind(')');
      gone = paren != std::string::npos && line.size() > paren + 2 && line[paren + 2] == 'Z';
    }
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(gone) << "grandchild " << pid << " still running";
}

TEST_F(SupervisorTest, MissingExecutableIsAStartFailureNamingThePath) {
  ProcessSpec p = sh("ghost", "");
  p.argv = {(dir_ / "no_such_binary").string()};
  Supervisor s({p}, quiet());
  EXPECT_EQ(s.run(), 1);
  EXPECT_TRUE(s.records()[0].start_failed);
  EXPECT_NE(s.records()[0].last_error.find("no_such_binary"), std::string::npos);
  EXPECT_EQ(s.records()[0].starts, 0);
}

TEST_F(SupervisorTest, MissingNetworkNamespaceIsAStartFailure) {
  ProcessSpec p = sh("nsless", "true");
  p.netns = "orcamesh_no_such_ns_" + std::to_string(::getpid());
  Supervisor s({p}, quiet());
  EXPECT_EQ(s.run(), 1);
  EXPECT_TRUE(s.records()[0].start_failed);
  EXPECT_NE(s.records()[0].last_error.find("network namespace"), std::string::npos);
}

TEST_F(SupervisorTest, ExitCodeFromEndsTheRunWithThatServicesCode) {
  SupervisorOptions o = quiet();
  o.exit_code_from = "probe";
  Supervisor s({sh("server", "exec sleep 60", "always"), sh("probe", "sleep 0.2; exit 7")}, o);
  EXPECT_EQ(s.run(), 7);
  EXPECT_TRUE(s.records()[0].last_exit->signaled);
  EXPECT_EQ(s.records()[0].restarts, 0);
}

TEST_F(SupervisorTest, KilledServiceWithAlwaysIsRestarted) {
  SupervisorOptions o = quiet();
  o.exit_code_from = "killer";
  // The killer waits for the victim's first start, kills it, then waits for its second one.
  Supervisor s({sh("victim", "echo $$ >> victim.pids; exec sleep 60", "always"),
                sh("killer",
                   "while [ ! -s victim.pids ]; do sleep 0.05; done; kill -9 $(head -n1 victim.pids); "
                   "while [ $(wc -l < victim.pids) -lt 2 ]; do sleep 0.05; done")},
               o);
  EXPECT_EQ(s.run(), 0);
  EXPECT_EQ(s.records()[0].starts, 2);
  EXPECT_EQ(s.records()[0].restarts, 1);
}

TEST_F(SupervisorTest, RecordsJsonNamesEveryService) {
  Supervisor s({sh("one", "exit 0"), sh("two", "exit 2")}, quiet());
  (void)s.run();
  const std::string json = s.records_json();
  EXPECT_NE(json.find("\"name\":\"one\""), std::string::npos);
  EXPECT_NE(json.find("\"code\":2"), std::string::npos);
}

TEST_F(SupervisorTest, CpuTimeAndMemoryOfAFinishedRunAreRecorded) {
  // A fixed amount of work, about 0.25 s of CPU in dash here (a loop bounded by wall time gets
  // next to no CPU on a loaded machine): at least 0.1 s must be accounted, never more than ran.
  Supervisor s({sh("busy", "i=0; while [ $i -lt 150000 ]; do i=$((i+1)); done")}, quiet());
  EXPECT_EQ(s.run(), 0);
  const ServiceRecord& r = s.records()[0];
  EXPECT_GT(r.cpu_s, 0.1);
  EXPECT_LE(r.cpu_s, r.wall_s * 1.05 + 0.05);
  EXPECT_GT(r.max_rss_kib, 0);
  EXPECT_NE(s.records_json().find("\"max_rss_kib\":"), std::string::npos);
}

TEST(SupervisorSpecs, DependencyNotStartedBeforeIsRejected) {
  ProcessSpec a;
  a.name = "a";
  a.argv = {"true"};
  a.log_path = "/tmp/x.log";
  a.depends_on = {{"b", DependsCondition::kStarted}};
  EXPECT_THROW(Supervisor({a}, SupervisorOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::launcher
