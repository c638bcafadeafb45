// The simulator's outbox layout and final lines: every slot used once, the lines in the form
// the scripts read (deploy/flight_report.py, tests/multihost/bench_scale.sh, services/sim/test).
#include "orcamesh/world/sim_run.hpp"

#include <regex>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::world {
namespace {

// Every slot of every sensor of `l`, each ring taken to its depth.
std::multiset<std::size_t> every_slot(const OutboxLayout& l) {
  std::multiset<std::size_t> used;
  auto take_all = [&](SlotRing r, std::size_t depth) {
    for (std::size_t k = 0; k < depth; ++k) used.insert(r.take());
  };
  for (std::size_t k = 0; k < l.camera_streams(); ++k) {
    take_all(l.image_ring(k), OutboxLayout::kImageDepth);
    used.insert(l.camera_info_slot(k));
  }
  for (std::size_t i = 0; i < l.drones(); ++i) take_all(l.odometry_ring(i), OutboxLayout::kOdometryDepth);
  take_all(l.mocap_ring(), OutboxLayout::kMocapDepth);
  return used;
}

void expect_each_slot_once(const OutboxLayout& l) {
  const std::multiset<std::size_t> used = every_slot(l);
  ASSERT_EQ(used.size(), l.size());
  for (std::size_t s = 0; s < l.size(); ++s) EXPECT_EQ(used.count(s), 1u) << "slot " << s;
}

TEST(OutboxLayout, EverySensorOfEveryDroneHasItsOwnSlotsAndTheyCoverTheOutboxOnce) {
  const OutboxLayout l(3);
  expect_each_slot_once(l);
  EXPECT_EQ(l.images_end(), 9u);
  EXPECT_EQ(l.odometry_end(), 27u);
  EXPECT_EQ(l.mocap_end(), 59u);
  EXPECT_EQ(l.odometry_ring(1).first(), 15u);
}

TEST(OutboxLayout, WithARigEveryCameraStreamHasItsOwnImageSlotsAndCameraInfoSlot) {
  const OutboxLayout l(2, 3);  // two drones, three cameras each: streams k = drone * 3 + camera
  EXPECT_EQ(l.camera_streams(), 6u);
  expect_each_slot_once(l);
  EXPECT_EQ(l.images_end(), 18u);
  EXPECT_EQ(l.camera_info_slot(5), l.mocap_end() + 5);
  EXPECT_THROW(OutboxLayout(2, 0), std::invalid_argument);
}

TEST(SampleSeries, PercentileIsTheSampleAtRankFloorQTimesNMinusOneInMsAndMinusOneWhenEmpty) {
  SampleSeries s(4);
  EXPECT_EQ(s.percentile_ms(0.5), -1.0);
  for (double v : {0.004, 0.001, 0.003, 0.002, 0.1}) s.add(v);  // the fifth is over the cap
  EXPECT_EQ(s.size(), 4u);
  EXPECT_DOUBLE_EQ(s.percentile_ms(0.5), 2.0);   // rank floor(1.5) = 1
  EXPECT_DOUBLE_EQ(s.percentile_ms(0.99), 3.0);  // rank floor(2.97) = 2
  EXPECT_DOUBLE_EQ(s.percentile_ms(1.0), 4.0);
}

TEST(SimLines, TheFinalLineHasEveryFieldTheScriptsReadInOrder) {
  SimReport r;
  r.sim_time_s = 12.5;
  r.collisions = 1;
  r.slips = 2;
  r.deadline_hovers = 7;
  r.command_age_s.add(0.0033);
  r.mocap_dropped = 4;
  r.rejected_samples = 5;
  r.late_commands = 6;
  r.rejected_yaw_rate_commands = 8;
  r.late_yaw_rate_commands = 9;
  const std::string line = format_sim_line(r);
  EXPECT_EQ(line,
            "sim_time_s=12.500 collisions=1 slips=2 rejected_commands=0 deadline_hovers=7 commands_applied=1 "
            "cmd_age_median_ms=3.3 cmd_age_p99_ms=3.3 frame_late_median_ms=-1.0 frame_late_p99_ms=-1.0 "
            "camera_render_median_ms=-1.0 camera_render_p99_ms=-1.0 camera_write_late_median_ms=-1.0 "
            "camera_write_late_p99_ms=-1.0 camera_frames_dropped=0 odometry_dropped=0 mocap_dropped=4 "
            "rejected_samples=5 late_commands=6 rejected_yaw_rate_commands=8 late_yaw_rate_commands=9");
  // deploy/flight_report.py and bench_scale.sh
  EXPECT_TRUE(std::regex_search(line, std::regex(R"(sim_time_s=(\S+) collisions=(\d+) slips=(\d+))")));
  EXPECT_TRUE(std::regex_search(line, std::regex(R"(cmd_age_median_ms=(\S+) cmd_age_p99_ms=(\S+))")));
}

TEST(SimLines, ACollisionLineNamesBothDronesAndItsTimes) {
  CollisionEvent e;
  e.start_s = 3.25;
  e.end_s = 3.5;
  e.max_depth_m = 0.0421;
  EXPECT_EQ(format_collision_line(e, "drone1", "drone2"),
            "collision drone1 drone2 start_s=3.250 end_s=3.500 max_depth_m=0.042");
}

}  // namespace
}  // namespace orcamesh::world
