#include "orcamesh/observe/stalls.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "orcamesh/testing/scratch_dir.hpp"

namespace orcamesh::observe {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  static const orcamesh::testing::ScratchDir scratch("orcamesh_stalls_test");  // removed at exit
  const std::string path = (scratch.path() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ReadStalls, ReadsTheProbesLinesAndSkipsBlankOnes) {
  const auto path = write_temp("stalls_ok.txt", "1000.250000 1000.262000\n\n1001.000000 1001.400000\n");
  const std::vector<Stall> v = read_stalls(path);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_DOUBLE_EQ(v[0].start_s, 1000.25);
  EXPECT_DOUBLE_EQ(v[1].end_s, 1001.4);
}

TEST(ReadStalls, ALastLineWithoutItsNewlineIsSkipped) {
  const auto path = write_temp("stalls_partial.txt", "1000.0 1000.5\n1001.0 100");  // being written
  const std::vector<Stall> v = read_stalls(path);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_DOUBLE_EQ(v[0].end_s, 1000.5);
}

TEST(ReadStalls, AnEmptyFileIsNoStalls) { EXPECT_TRUE(read_stalls(write_temp("stalls_empty.txt", "")).empty()); }

TEST(ReadStalls, AMissingFileIsAnErrorNamingIt) {
  try {
    (void)read_stalls("/nonexistent/stalls.txt");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/stalls.txt"), std::string::npos) << e.what();
  }
}

TEST(ReadStalls, AMalformedLineIsAnErrorNamingTheLine) {
  for (const std::string bad : {"1000.0\n", "1000.0 999.0\n", "1000.0 nan\n", "1000.0 1001.0 7\n", "a b\n"}) {
    const auto path = write_temp("stalls_bad.txt", "1.0 2.0\n" + bad);
    try {
      (void)read_stalls(path);
      FAIL() << "no throw for '" << bad << "'";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    }
  }
}

TEST(StalledWithin, CountsOverlapsOnceAndClipsToTheInterval) {
  const std::vector<Stall> s = {{10.0, 11.0}, {10.5, 12.0}, {20.0, 20.5}, {30.0, 31.0}};
  EXPECT_DOUBLE_EQ(stalled_within(s, 0.0, 100.0), 2.0 + 0.5 + 1.0);
  EXPECT_DOUBLE_EQ(stalled_within(s, 11.5, 20.25), 0.5 + 0.25);
  EXPECT_DOUBLE_EQ(stalled_within(s, 12.0, 20.0), 0.0);
  EXPECT_DOUBLE_EQ(stalled_within(s, 50.0, 40.0), 0.0);
  EXPECT_DOUBLE_EQ(stalled_within({}, 0.0, 1.0), 0.0);
}

TEST(TouchedByStall, OnlyAnOverlapTouches) {
  const std::vector<Stall> s = {{10.0, 11.0}};
  EXPECT_TRUE(touched_by_stall(s, 10.5, 12.0));
  EXPECT_TRUE(touched_by_stall(s, 9.0, 10.1));
  EXPECT_FALSE(touched_by_stall(s, 11.0, 12.0));
  EXPECT_FALSE(touched_by_stall(s, 8.0, 10.0));
}

}  // namespace
}  // namespace orcamesh::observe
