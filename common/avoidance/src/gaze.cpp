#include "orcamesh/avoidance/gaze.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace orcamesh::avoidance {

namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("GazeParams.") + field + ": " + what);
}
bool in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

// Triangle wave of period 1: 0 at 0, +1 at 1/4, 0 at 1/2, -1 at 3/4.
double triangle(double phase) {
  const double f = phase - std::floor(phase);
  if (f < 0.25) return 4.0 * f;
  if (f < 0.75) return 2.0 - 4.0 * f;
  return 4.0 * f - 4.0;
}

// Its slope, per unit of phase: +4 rising, -4 falling.
double triangle_slope(double phase) {
  const double f = phase - std::floor(phase);
  return f < 0.25 || f >= 0.75 ? 4.0 : -4.0;
}

}  // namespace

void GazeParams::validate() const {
  require(in(scan_amplitude_rad, 0.0, M_PI), "scan_amplitude_rad", "must be in [0, pi]");
  require(in(scan_period_s, 1e-6, 60.0), "scan_period_s", "must be in (0, 60]");
  require(in(attend_range_m, 0.0, 100.0), "attend_range_m", "must be in [0, 100]");
  require(in(gain_per_s, 1e-6, 20.0), "gain_per_s", "must be in (0, 20]");
  require(in(max_rate_radps, 1e-6, kMaxYawRateCommand_radps), "max_rate_radps", "must be in (0, kMaxYawRateCommand_radps]");
  require(in(min_course_speed_mps, 1e-6, 5.0), "min_course_speed_mps", "must be in (0, 5]");
  require(!attend_camera_yaw_rad.empty(), "attend_camera_yaw_rad", "must name at least one camera");
  for (double y : attend_camera_yaw_rad) require(in(y, -M_PI, M_PI), "attend_camera_yaw_rad", "each in [-pi, pi]");
  require(attend_camera_hfov_rad.size() == attend_camera_yaw_rad.size(), "attend_camera_hfov_rad",
          "must give one field of view per camera of attend_camera_yaw_rad");
  for (double f : attend_camera_hfov_rad) {
    require(in(f, 1e-6, M_PI - 1e-6), "attend_camera_hfov_rad", "each in (0, pi)");
  }
  require(in(blind_after_s, 0.0, 60.0), "blind_after_s", "must be in [0, 60]");
  require(in(blind_view_fraction, 1e-6, 1.0), "blind_view_fraction", "must be in (0, 1]");
}

double wrap_angle(double a_minus_b_rad) {
  double d = std::remainder(a_minus_b_rad, 2.0 * M_PI);
  if (d <= -M_PI) d += 2.0 * M_PI;
  return d;
}

Gaze::Gaze(GazeParams params)
    : params_((params.validate(), std::move(params))), blind_s_(params_.attend_camera_yaw_rad.size(), 0.0) {}

bool Gaze::camera_blind(std::size_t c) const {
  if (c >= blind_s_.size()) return false;
  if (params_.image_blindness && c < 32 && (image_blind_ >> c & 1U) != 0) return true;
  return params_.blind_after_s > 0.0 && blind_s_[c] >= params_.blind_after_s;
}

void Gaze::judge_cameras(double now_s, double yaw_rad, const RelativeStates& states) {
  const double dt = last_s_ ? std::clamp(now_s - *last_s_, 0.0, 0.2) : 0.0;
  last_s_ = now_s;
  image_blind_ = states.blind_cameras;
  for (std::size_t c = 0; c < blind_s_.size(); ++c) {
    const double axis = yaw_rad + params_.attend_camera_yaw_rad[c];
    const double inner = params_.blind_view_fraction * 0.5 * params_.attend_camera_hfov_rad[c];
    bool tracked = false, lost = false;
    for (const RelativeTrack& t : states.tracks) {
      if (!t.p_rel_world_m.allFinite()) continue;
      const double r = std::hypot(t.p_rel_world_m.x(), t.p_rel_world_m.y());
      if (r > params_.attend_range_m || r < 1e-6) continue;
      if (std::abs(wrap_angle(std::atan2(t.p_rel_world_m.y(), t.p_rel_world_m.x()) - axis)) > inner) continue;
      (t.coasting ? lost : tracked) = true;
    }
    if (tracked) {
      blind_s_[c] = 0.0;
    } else if (lost) {
      blind_s_[c] += dt;
    }
  }
}

double Gaze::sweep_camera_yaw() const {
  if (!params_.image_blindness) return 0.0;
  // The camera mounted nearest the front, of all and of those that see (the first on a tie).
  const auto nearest_front = [this](bool seeing_only) -> std::optional<double> {
    std::optional<double> yaw;
    for (std::size_t c = 0; c < blind_s_.size(); ++c) {
      if (seeing_only && camera_blind(c)) continue;
      const double m = params_.attend_camera_yaw_rad[c];
      if (!yaw || std::abs(m) < std::abs(*yaw)) yaw = m;
    }
    return yaw;
  };
  const std::optional<double> seeing = nearest_front(true);
  // None sees: the course's own sweep. Else the seeing one takes the place of the one that
  // leads when every camera sees (0 when the leader sees).
  return seeing ? *seeing - *nearest_front(false) : 0.0;
}

GazeDecision Gaze::decide(double now_s, double yaw_rad, const Vec3& v_preferred_world_mps,
                          const RelativeStates& states) {
  GazeDecision d;
  if (!params_.enabled || !std::isfinite(now_s) || !std::isfinite(yaw_rad) || !v_preferred_world_mps.allFinite()) {
    return d;
  }
  if (std::hypot(v_preferred_world_mps.x(), v_preferred_world_mps.y()) >= params_.min_course_speed_mps) {
    course_rad_ = std::atan2(v_preferred_world_mps.y(), v_preferred_world_mps.x());
  }
  if (!course_rad_) course_rad_ = yaw_rad;
  if (!first_s_) first_s_ = now_s;
  judge_cameras(now_s, yaw_rad, states);

  const RelativeTrack* attend = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const RelativeTrack& t : states.tracks) {
    if (!t.p_rel_world_m.allFinite()) continue;
    const double r = std::hypot(t.p_rel_world_m.x(), t.p_rel_world_m.y());
    if (r > params_.attend_range_m || r < 1e-6) continue;
    // Coasting tracks first: rank by (tracked, distance).
    const double rank = r + (t.coasting ? 0.0 : 1e6);
    if (rank < best) {
      best = rank;
      attend = &t;
    }
  }
  double feed_forward_radps = 0.0;
  if (attend != nullptr) {
    const double bearing = std::atan2(attend->p_rel_world_m.y(), attend->p_rel_world_m.x());
    // The camera whose optical axis needs the least turn to centre the track: of the cameras
    // that see, or of all when every one is blind.
    bool any_sees = false;
    for (std::size_t c = 0; c < blind_s_.size(); ++c) any_sees = any_sees || !camera_blind(c);
    double target = bearing;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < params_.attend_camera_yaw_rad.size(); ++c) {
      if (any_sees && camera_blind(c)) continue;
      const double candidate = bearing - params_.attend_camera_yaw_rad[c];
      const double turn = std::abs(wrap_angle(candidate - yaw_rad));
      if (turn < least) {
        least = turn;
        target = candidate;
      }
    }
    d.mode = GazeMode::kAttend;
    d.target_yaw_rad = wrap_angle(target);
  } else {
    d.mode = GazeMode::kScan;
    const double phase = (now_s - *first_s_) / params_.scan_period_s;
    d.target_yaw_rad = wrap_angle(*course_rad_ - sweep_camera_yaw() + params_.scan_amplitude_rad * triangle(phase));
    // The sweep's own rate, fed forward: a proportional loop alone trails a ramp by rate / gain
    // (0.5 rad of a 1 rad sweep at the defaults), and the sweep would never reach its amplitude.
    feed_forward_radps = params_.scan_amplitude_rad * triangle_slope(phase) / params_.scan_period_s;
  }
  d.yaw_rate_radps = std::clamp(feed_forward_radps + params_.gain_per_s * wrap_angle(d.target_yaw_rad - yaw_rad),
                                -params_.max_rate_radps, params_.max_rate_radps);
  return d;
}

}  // namespace orcamesh::avoidance
