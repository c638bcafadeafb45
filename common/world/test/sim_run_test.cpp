// The simulator's outbox layout and final lines: every slot used once, the lines in the form
// the scripts read (deploy/flight_report.py, tests/multihost/bench_scale.sh, services/sim/test).
#include "orcamesh/world/sim_run.hpp"

#include <regex>
#include <set>

#include <gtest/gtest.h>

namespace orcamesh::world {
namespace {

TEST(OutboxLayout, EverySensorOfEveryDroneHasItsOwnSlotsAndTheyCoverTheOutboxOnce) {
  const OutboxLayout l(3);
  std::multiset<std::size_t> used;
  auto take_all = [&](SlotRing r, std::size_t depth) {
    for (std::size_t k = 0; k < depth; ++k) used.insert(r.take());
  };
  for (std::size_t i = 0; i < 3; ++i) {
    take_all(l.image_ring(i), OutboxLayout::kImageDepth);
    take_all(l.odometry_ring(i), OutboxLayout::kOdometryDepth);
    used.insert(l.camera_info_slot(i));
  }
  take_all(l.mocap_ring(), OutboxLayout::kMocapDepth);
  ASSERT_EQ(used.size(), l.size());
  for (std::size_t s = 0; s < l.size(); ++s) EXPECT_EQ(used.count(s), 1u) << "slot " << s;
  EXPECT_EQ(l.images_end(), 9u);
  EXPECT_EQ(l.odometry_end(), 27u);
  EXPECT_EQ(l.mocap_end(), 59u);
  EXPECT_EQ(l.odometry_ring(1).first(), 15u);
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
  const std::string line = format_sim_line(r);
  EXPECT_EQ(line,
            "sim_time_s=12.500 collisions=1 slips=2 rejected_commands=0 deadline_hovers=7 commands_applied=1 "
            "cmd_age_median_ms=3.3 cmd_age_p99_ms=3.3 frame_late_median_ms=-1.0 frame_late_p99_ms=-1.0 "
            "camera_render_median_ms=-1.0 camera_render_p99_ms=-1.0 camera_write_late_median_ms=-1.0 "
            "camera_write_late_p99_ms=-1.0 camera_frames_dropped=0 odometry_dropped=0 mocap_dropped=4 "
            "rejected_samples=5 late_commands=6");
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
