#include "orcamesh/world/sim_run.hpp"

#include <algorithm>
#include <stdexcept>
#include <cstdio>

namespace orcamesh::world {

OutboxLayout::OutboxLayout(std::size_t drones, std::size_t cameras_per_drone)
    : n_(drones), cameras_(cameras_per_drone) {
  if (cameras_ == 0) throw std::invalid_argument("OutboxLayout: at least one camera per drone");
}

double SampleSeries::percentile_ms(double q) const {
  if (values_.empty()) return -1.0;
  std::vector<double> v = values_;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return 1e3 * v[static_cast<std::size_t>(k)];
}

std::string format_sim_line(const SimReport& r) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "sim_time_s=%.3f collisions=%zu slips=%llu rejected_commands=%llu deadline_hovers=%llu "
                "commands_applied=%zu cmd_age_median_ms=%.1f cmd_age_p99_ms=%.1f frame_late_median_ms=%.1f "
                "frame_late_p99_ms=%.1f camera_render_median_ms=%.1f camera_render_p99_ms=%.1f "
                "camera_write_late_median_ms=%.1f camera_write_late_p99_ms=%.1f camera_frames_dropped=%zu "
                "odometry_dropped=%zu mocap_dropped=%zu rejected_samples=%llu late_commands=%llu "
                "rejected_yaw_rate_commands=%llu late_yaw_rate_commands=%llu",
                r.sim_time_s, r.collisions, static_cast<unsigned long long>(r.slips),
                static_cast<unsigned long long>(r.rejected_commands), static_cast<unsigned long long>(r.deadline_hovers),
                r.command_age_s.size(), r.command_age_s.percentile_ms(0.5), r.command_age_s.percentile_ms(0.99),
                r.frame_late_s.percentile_ms(0.5), r.frame_late_s.percentile_ms(0.99),
                r.camera_render_s.percentile_ms(0.5), r.camera_render_s.percentile_ms(0.99),
                r.camera_write_late_s.percentile_ms(0.5), r.camera_write_late_s.percentile_ms(0.99),
                r.camera_frames_dropped, r.odometry_dropped, r.mocap_dropped,
                static_cast<unsigned long long>(r.rejected_samples), static_cast<unsigned long long>(r.late_commands),
                static_cast<unsigned long long>(r.rejected_yaw_rate_commands),
                static_cast<unsigned long long>(r.late_yaw_rate_commands));
  return buf;
}

std::string format_collision_line(const CollisionEvent& e, const std::string& a, const std::string& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, " start_s=%.3f end_s=%.3f max_depth_m=%.3f", e.start_s, e.end_s, e.max_depth_m);
  return "collision " + a + " " + b + buf;
}

}  // namespace orcamesh::world
