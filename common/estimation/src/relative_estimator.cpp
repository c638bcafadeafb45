#include "orcamesh/estimation/relative_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace orcamesh::estimation {
namespace {

void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string("EstimatorParams.") + field + ": " + what);
}
bool in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }
bool pos(double x, double hi) { return std::isfinite(x) && x > 0.0 && x <= hi; }
bool good_stamp(double s) { return std::isfinite(s) && s >= 0.0; }

bool is_rotation(const Mat3& r) {
  return r.allFinite() && (r.transpose() * r - Mat3::Identity()).norm() < 1e-9 && r.determinant() > 0.0;
}

constexpr int kOwn = 0;  // offset of v_i in the state
int track_offset(std::size_t k) { return 3 + 6 * static_cast<int>(k); }

}  // namespace

void EstimatorParams::validate() const {
  require(!own_drone.empty(), "own_drone", "must not be empty");
  try {
    camera.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("EstimatorParams.camera: ") + e.what());
  }
  require(geometry::all_finite(t_body_camera_m) && t_body_camera_m.norm() <= 2.0, "t_body_camera_m",
          "must be finite with norm <= 2 m");
  require(is_rotation(r_body_camera), "r_body_camera", "must be a rotation matrix");
  for (std::size_t c = 0; c < more_cameras.size(); ++c) {
    const std::string field = "more_cameras[" + std::to_string(c) + "]";
    try {
      more_cameras[c].camera.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("EstimatorParams." + field + ".camera: " + e.what());
    }
    const CameraMount& m = more_cameras[c];
    require(geometry::all_finite(m.t_body_camera_m) && m.t_body_camera_m.norm() <= 2.0,
            (field + ".t_body_camera_m").c_str(), "must be finite with norm <= 2 m");
    require(is_rotation(m.r_body_camera), (field + ".r_body_camera").c_str(), "must be a rotation matrix");
  }
  require(pos(velocity_gain_per_s, 100.0), "velocity_gain_per_s", "must be in (0, 100]");
  require(pos(own_accel_psd, 100.0), "own_accel_psd", "must be in (0, 100]");
  require(pos(other_accel_psd, 100.0), "other_accel_psd", "must be in (0, 100]");
  require(pos(command_timeout_s, 10.0), "command_timeout_s", "must be in (0, 10]");
  require(pos(odometry_velocity_sigma_mps, 10.0), "odometry_velocity_sigma_mps", "must be in (0, 10]");
  require(pos(pixel_sigma_px, 100.0), "pixel_sigma_px", "must be in (0, 100]");
  require(in(distance_sigma_abs_m, 0.0, 10.0), "distance_sigma_abs_m", "must be in [0, 10]");
  require(in(distance_sigma_rel, 0.0, 1.0), "distance_sigma_rel", "must be in [0, 1]");
  require(distance_sigma_abs_m + distance_sigma_rel > 0.0, "distance_sigma_abs_m",
          "distance_sigma_abs_m + distance_sigma_rel must be > 0");
  require(in(hull_offset_m, 0.0, 2.0), "hull_offset_m", "must be in [0, 2]");
  require(pos(tag_normal_sigma_rad, 1.0), "tag_normal_sigma_rad", "must be in (0, 1]");
  require(pos(initial_own_velocity_sigma_mps, 100.0), "initial_own_velocity_sigma_mps", "must be in (0, 100]");
  require(pos(initial_other_velocity_sigma_mps, 100.0), "initial_other_velocity_sigma_mps", "must be in (0, 100]");
  require(pos(gate_chi2_detection, 1e9), "gate_chi2_detection", "must be > 0");
  require(pos(gate_chi2_odometry, 1e9), "gate_chi2_odometry", "must be > 0");
  require(reinit_after_rejections >= 1, "reinit_after_rejections", "must be >= 1");
  require(pos(coast_after_s, 1e6), "coast_after_s", "must be > 0");
  require(std::isfinite(drop_after_s) && drop_after_s > coast_after_s, "drop_after_s", "must be > coast_after_s");
  require(in(max_sample_lag_s, 0.0, 5.0), "max_sample_lag_s", "must be in [0, 5]");
  require(pos(max_time_jump_s, 1e9), "max_time_jump_s", "must be > 0");
  require(std::isfinite(attitude_buffer_s) && attitude_buffer_s >= max_sample_lag_s, "attitude_buffer_s",
          "must be >= max_sample_lag_s");
  require(max_tracks >= 1 && max_tracks <= 64, "max_tracks", "must be in [1, 64]");
  require(in(camera_blind_after_s, 0.0, 60.0), "camera_blind_after_s", "must be in [0, 60]");
  require(camera_count() <= static_cast<std::size_t>(vision::kMaxRigCameras), "more_cameras",
          "a rig has at most vision::kMaxRigCameras (8) cameras");
}

CameraMount EstimatorParams::mount(std::size_t c) const {
  if (c == 0) return {camera, t_body_camera_m, r_body_camera};
  if (c > more_cameras.size()) throw std::out_of_range("EstimatorParams: no camera " + std::to_string(c));
  return more_cameras[c - 1];
}

OdometrySample OdometrySample::from_body_velocity(double stamp_s, const Vec3& v_body_mps, const Quat& q_world_body) {
  return {stamp_s, q_world_body.normalized() * v_body_mps, q_world_body};
}

bool predict_detection(const EstimatorParams& params, const Mat3& r_world_body, const Vec3& p_rel, const Vec3& w_other,
                       const Vec3& v_own, double lag_s, Eigen::Vector3d& uvd, Eigen::Matrix<double, 3, 9>* jacobian,
                       std::size_t camera, const std::optional<Vec3>& tag_offset_world) {
  const CameraMount m = params.mount(camera);
  const Mat3 r_cam_world = m.r_body_camera.transpose() * r_world_body.transpose();
  const Vec3 r = p_rel + tag_offset_world.value_or(Vec3::Zero()) - lag_s * (w_other - v_own) -
                 r_world_body * m.t_body_camera_m;
  const Vec3 q = r_cam_world * r;
  const double range = r.norm();
  if (!(q.z() > 1e-6) || !(range > 1e-9)) return false;
  const auto& cam = m.camera;
  uvd = Eigen::Vector3d(cam.fx_px * q.x() / q.z() + cam.cx_px, cam.fy_px * q.y() / q.z() + cam.cy_px,
                        range - (tag_offset_world ? 0.0 : params.hull_offset_m));
  if (jacobian != nullptr) {
    Eigen::Matrix3d d_dr;
    d_dr.row(0) = cam.fx_px / q.z() * (Eigen::RowVector3d(1, 0, 0) - q.x() / q.z() * Eigen::RowVector3d(0, 0, 1)) *
                  r_cam_world;
    d_dr.row(1) = cam.fy_px / q.z() * (Eigen::RowVector3d(0, 1, 0) - q.y() / q.z() * Eigen::RowVector3d(0, 0, 1)) *
                  r_cam_world;
    d_dr.row(2) = r.transpose() / range;
    jacobian->block<3, 3>(0, 0) = d_dr;
    jacobian->block<3, 3>(0, 3) = -lag_s * d_dr;
    jacobian->block<3, 3>(0, 6) = lag_s * d_dr;
  }
  return true;
}

Vec3 invert_detection(const EstimatorParams& params, const Mat3& r_world_body, const Eigen::Vector3d& uvd,
                      Mat3* jacobian, std::size_t camera, const std::optional<Vec3>& tag_offset_world) {
  const CameraMount m = params.mount(camera);
  const auto& cam = m.camera;
  const Mat3 r_world_cam = r_world_body * m.r_body_camera;
  const Vec3 n = cam.ray(Eigen::Vector2d(uvd.x(), uvd.y()));
  const double n_norm = n.norm();
  const Vec3 n_hat = n / n_norm;
  const double range = uvd.z() + (tag_offset_world ? 0.0 : params.hull_offset_m);
  const Vec3 p = r_world_cam * n_hat * range + r_world_body * m.t_body_camera_m - tag_offset_world.value_or(Vec3::Zero());
  if (jacobian != nullptr) {
    const Mat3 d_nhat_dn = (Mat3::Identity() - n_hat * n_hat.transpose()) / n_norm;
    jacobian->col(0) = range * r_world_cam * d_nhat_dn * Vec3(1.0 / cam.fx_px, 0.0, 0.0);
    jacobian->col(1) = range * r_world_cam * d_nhat_dn * Vec3(0.0, 1.0 / cam.fy_px, 0.0);
    jacobian->col(2) = r_world_cam * n_hat;
  }
  return p;
}

std::optional<Vec3> tag_offset_world(const EstimatorParams& params, const Mat3& r_world_body,
                                     const vision::TagDetection& det, std::size_t camera) {
  if (!params.tag_normal_placement || !(params.hull_offset_m > 0.0)) return std::nullopt;
  const CameraMount m = params.mount(camera);
  const std::optional<Vec3> n_cam = vision::tag_normal_camera(m.camera, det.corners_px);
  if (!n_cam) return std::nullopt;
  Vec3 n = r_world_body * m.r_body_camera * *n_cam;
  n.z() = 0.0;
  // Levelled, a normal within 30 degrees of vertical says more about the solver than the face.
  if (!(n.norm() > 0.5)) return std::nullopt;
  return params.hull_offset_m * n.normalized();
}

RelativeEstimator::RelativeEstimator(EstimatorParams params) : params_(std::move(params)) {
  params_.validate();
  blind_runs_.resize(params_.camera_count());
  x_ = Eigen::VectorXd::Zero(3);
  const double s = params_.initial_own_velocity_sigma_mps;
  p_ = Eigen::MatrixXd::Identity(3, 3) * s * s;
}

Outcome RelativeEstimator::move_to(double stamp_s) {
  if (!started_) {
    started_ = true;
    t_s_ = stamp_s;
    return Outcome::kApplied;
  }
  if (stamp_s > t_s_ + params_.max_time_jump_s && ++time_jump_rejections_ < params_.reinit_after_rejections) {
    ++counters_.rejected_time_jump;
    return Outcome::kRejectedTimeJump;
  }
  if (stamp_s > t_s_) {
    time_jump_rejections_ = 0;
    predict(stamp_s - t_s_);
    t_s_ = stamp_s;
    drop_old_tracks();
    return Outcome::kApplied;
  }
  if (stamp_s >= t_s_ - params_.max_sample_lag_s) {
    time_jump_rejections_ = 0;
    return Outcome::kApplied;
  }
  ++counters_.rejected_stale;
  return Outcome::kRejectedStale;
}

Vec3 RelativeEstimator::command_now() const {
  if (command_ && t_s_ - command_->stamp_s <= params_.command_timeout_s) return command_->v_world_mps;
  return Vec3::Zero();
}

void RelativeEstimator::predict(double dt) {
  const int n = static_cast<int>(x_.size());
  const bool commanded = command_ && t_s_ - command_->stamp_s <= params_.command_timeout_s;
  const bool hold = !commanded && !params_.assume_hover_without_command;
  const Vec3 v_cmd = command_now();
  const double k = params_.velocity_gain_per_s;
  const double a = hold ? 1.0 : std::exp(-k * dt);
  const double b = hold ? dt : (1.0 - a) / k;

  const Vec3 v = x_.segment<3>(kOwn);
  Eigen::MatrixXd f = Eigen::MatrixXd::Identity(n, n);
  f.block<3, 3>(kOwn, kOwn) *= a;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const int o = track_offset(t);
    const Vec3 w = x_.segment<3>(o + 3);
    x_.segment<3>(o) += dt * w - b * v - (hold ? 0.0 : dt - b) * v_cmd;
    f.block<3, 3>(o, o + 3) = dt * Mat3::Identity();
    f.block<3, 3>(o, kOwn) = -b * Mat3::Identity();
  }
  if (!hold) x_.segment<3>(kOwn) = a * v + (1.0 - a) * v_cmd;

  const double qi = params_.own_accel_psd, qm = params_.other_accel_psd;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  // Own-velocity noise through the lag: v gains e^{-k s}, every p_k gains -(1 - e^{-k s}) / k of
  // a kick s before the end of the step; integrated over the step (exact; the k -> 0 limits
  // dt, -dt^2/2, dt^3/3 when k dt is tiny or the velocity is held).
  double q_vv = qi * dt, q_pv = -qi * dt2 / 2.0, q_pp = qi * dt3 / 3.0;
  if (!hold && k * dt > 1e-4) {
    const double e1 = -std::expm1(-k * dt), e2 = -std::expm1(-2.0 * k * dt);  // 1 - e^{-k dt}, 1 - e^{-2k dt}
    q_vv = qi * e2 / (2.0 * k);
    q_pv = -qi / k * (e1 / k - e2 / (2.0 * k));
    q_pp = qi / (k * k) * (dt - 2.0 * e1 / k + e2 / (2.0 * k));
  }
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, n);
  const Mat3 eye = Mat3::Identity();
  q.block<3, 3>(kOwn, kOwn) = q_vv * eye;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const int o = track_offset(t);
    q.block<3, 3>(o, kOwn) = q_pv * eye;
    q.block<3, 3>(kOwn, o) = q_pv * eye;
    for (std::size_t l = 0; l < tracks_.size(); ++l) q.block<3, 3>(o, track_offset(l)) += q_pp * eye;
    q.block<3, 3>(o, o) += qm * dt3 / 3.0 * eye;
    q.block<3, 3>(o, o + 3) = qm * dt2 / 2.0 * eye;
    q.block<3, 3>(o + 3, o) = qm * dt2 / 2.0 * eye;
    q.block<3, 3>(o + 3, o + 3) = qm * dt * eye;
  }
  p_ = f * p_ * f.transpose() + q;
  p_ = 0.5 * (p_ + p_.transpose());
}

void RelativeEstimator::drop_old_tracks() {
  for (std::size_t k = tracks_.size(); k-- > 0;) {
    if (t_s_ - tracks_[k].last_detection_s > params_.drop_after_s) {
      remove_track(k);
      ++counters_.tracks_dropped;
    }
  }
}

void RelativeEstimator::remove_track(std::size_t k) {
  const int n = static_cast<int>(x_.size());
  const int o = track_offset(k);
  std::vector<int> keep;
  for (int i = 0; i < n; ++i)
    if (i < o || i >= o + 6) keep.push_back(i);
  const int m = static_cast<int>(keep.size());
  Eigen::VectorXd x(m);
  Eigen::MatrixXd p(m, m);
  for (int i = 0; i < m; ++i) {
    x(i) = x_(keep[i]);
    for (int j = 0; j < m; ++j) p(i, j) = p_(keep[i], keep[j]);
  }
  x_ = std::move(x);
  p_ = std::move(p);
  tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(k));
}

Eigen::Matrix3d RelativeEstimator::detection_noise(double predicted_range_m, std::size_t camera,
                                                   bool by_normal) const {
  const double sd = params_.distance_sigma_abs_m + params_.distance_sigma_rel * std::max(0.0, predicted_range_m);
  const double sp = params_.pixel_sigma_px;
  Eigen::Vector3d var(sp * sp, sp * sp, sd * sd);
  if (by_normal) {
    // The point's error from the normal's, hull_offset_m sigma across the line of sight.
    const vision::CameraModel& cam = params_.mount(camera).camera;
    const double lateral_m = params_.hull_offset_m * params_.tag_normal_sigma_rad;
    const double range = std::max(predicted_range_m, 0.05);
    var.x() += std::pow(cam.fx_px * lateral_m / range, 2);
    var.y() += std::pow(cam.fy_px * lateral_m / range, 2);
  }
  return var.asDiagonal();
}

bool RelativeEstimator::kalman_update(const Eigen::Vector3d& innovation, const Eigen::MatrixXd& h,
                                      const Eigen::Matrix3d& r, double gate_chi2, double& nis) {
  const Eigen::Matrix3d s = h * p_ * h.transpose() + r;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(s);
  if (ldlt.info() != Eigen::Success) return false;
  const double m2 = innovation.dot(ldlt.solve(innovation));
  if (!(m2 <= gate_chi2)) return false;
  nis = m2;
  const Eigen::MatrixXd pht = p_ * h.transpose();
  const Eigen::MatrixXd gain = ldlt.solve(pht.transpose()).transpose();
  x_ += gain * innovation;
  const int n = static_cast<int>(x_.size());
  const Eigen::MatrixXd ikh = Eigen::MatrixXd::Identity(n, n) - gain * h;
  p_ = ikh * p_ * ikh.transpose() + gain * r * gain.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  return true;
}

std::optional<Mat3> RelativeEstimator::attitude_at(double stamp_s) const {
  if (attitudes_.empty()) return std::nullopt;
  const double tol = params_.max_sample_lag_s;
  if (stamp_s <= attitudes_.front().stamp_s) {
    if (attitudes_.front().stamp_s - stamp_s > tol) return std::nullopt;
    return attitudes_.front().q_world_body.toRotationMatrix();
  }
  if (stamp_s >= attitudes_.back().stamp_s) {
    const Attitude& last = attitudes_.back();
    if (stamp_s - last.stamp_s > tol) return std::nullopt;
    if (attitudes_.size() < 2) return last.q_world_body.toRotationMatrix();
    // Extrapolate at the body rate of the last two samples (constant-rate rotation).
    const Attitude& prev = attitudes_[attitudes_.size() - 2];
    const double span = last.stamp_s - prev.stamp_s;
    if (!(span > 1e-6)) return last.q_world_body.toRotationMatrix();
    const Eigen::AngleAxisd delta(prev.q_world_body.conjugate() * last.q_world_body);
    const Eigen::AngleAxisd step(delta.angle() * (stamp_s - last.stamp_s) / span, delta.axis());
    return (last.q_world_body * Quat(step)).toRotationMatrix();
  }
  const auto after = std::lower_bound(attitudes_.begin(), attitudes_.end(), stamp_s,
                                      [](const Attitude& a, double s) { return a.stamp_s < s; });
  const auto before = after - 1;
  const double span = after->stamp_s - before->stamp_s;
  const double f = span > 0.0 ? (stamp_s - before->stamp_s) / span : 0.0;
  return before->q_world_body.slerp(f, after->q_world_body).toRotationMatrix();
}

Outcome RelativeEstimator::add_odometry(const OdometrySample& s) {
  const Eigen::Vector4d qc = s.q_world_body.coeffs();
  if (!good_stamp(s.stamp_s) || !geometry::all_finite(s.v_world_mps) || !qc.allFinite() ||
      std::abs(qc.norm() - 1.0) > 1e-3) {
    ++counters_.rejected_non_finite;
    return Outcome::kRejectedNonFinite;
  }
  const bool first = !started_ || counters_.odometry_applied + counters_.rejected_gate_odometry == 0;
  if (const Outcome o = move_to(s.stamp_s); o != Outcome::kApplied) return o;
  const Attitude att{s.stamp_s, s.q_world_body.normalized()};
  const auto pos_it = std::upper_bound(attitudes_.begin(), attitudes_.end(), s.stamp_s,
                                       [](double t, const Attitude& a) { return t < a.stamp_s; });
  attitudes_.insert(pos_it, att);
  while (attitudes_.size() > 1 && attitudes_.back().stamp_s - attitudes_.front().stamp_s > params_.attitude_buffer_s) {
    attitudes_.pop_front();
  }

  const int n = static_cast<int>(x_.size());
  const double sv = params_.odometry_velocity_sigma_mps;
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * sv * sv;
  auto reset_own_velocity = [&] {
    x_.segment<3>(kOwn) = s.v_world_mps;
    p_.block(kOwn, 0, 3, n).setZero();
    p_.block(0, kOwn, n, 3).setZero();
    p_.block<3, 3>(kOwn, kOwn) = r;
  };
  if (first) {
    reset_own_velocity();
    ++counters_.odometry_applied;
    return Outcome::kApplied;
  }
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(3, n);
  h.block<3, 3>(0, kOwn).setIdentity();
  const Eigen::Vector3d y = s.v_world_mps - x_.segment<3>(kOwn);
  double nis = 0.0;
  if (!kalman_update(y, h, r, params_.gate_chi2_odometry, nis)) {
    ++counters_.rejected_gate_odometry;
    if (++odometry_rejections_ >= params_.reinit_after_rejections) {
      reset_own_velocity();
      odometry_rejections_ = 0;
    }
    return Outcome::kRejectedGate;
  }
  odometry_rejections_ = 0;
  counters_.odometry_nis_sum += nis;
  ++counters_.odometry_applied;
  return Outcome::kApplied;
}

Outcome RelativeEstimator::add_command(const CommandSample& s) {
  if (!good_stamp(s.stamp_s) || !geometry::all_finite(s.v_world_mps)) {
    ++counters_.rejected_non_finite;
    return Outcome::kRejectedNonFinite;
  }
  if (command_ && s.stamp_s < command_->stamp_s) {
    ++counters_.rejected_stale;
    return Outcome::kRejectedStale;
  }
  if (const Outcome o = move_to(s.stamp_s); o != Outcome::kApplied) return o;
  command_ = s;
  ++counters_.commands_applied;
  return Outcome::kApplied;
}

Outcome RelativeEstimator::advance_to(double stamp_s) {
  if (!good_stamp(stamp_s)) {
    ++counters_.rejected_non_finite;
    return Outcome::kRejectedNonFinite;
  }
  return move_to(stamp_s);
}

FrameOutcome RelativeEstimator::add_detections(const vision::DetectionFrame& frame) {
  FrameOutcome out;
  out.detections.assign(frame.detections.size(), Outcome::kIgnored);
  if (!good_stamp(frame.stamp_s)) {
    ++counters_.rejected_non_finite;
    out.frame = Outcome::kRejectedNonFinite;
    return out;
  }
  if (frame.status != vision::FrameStatus::kOk) {
    ++counters_.ignored;
    out.frame = Outcome::kIgnored;
    return out;
  }
  if (frame.camera < 0 || static_cast<std::size_t>(frame.camera) >= params_.camera_count()) {
    ++counters_.rejected_camera;
    out.frame = Outcome::kRejectedCamera;
    out.detections.assign(frame.detections.size(), Outcome::kRejectedCamera);
    return out;
  }
  const auto camera = static_cast<std::size_t>(frame.camera);
  if (const Outcome o = move_to(frame.stamp_s); o != Outcome::kApplied) {
    out.frame = o;
    out.detections.assign(frame.detections.size(), o);
    return out;
  }
  ++counters_.frames_applied;
  std::optional<BlindRun>& run = blind_runs_[camera];
  if (!frame.camera_blind) {
    run.reset();
  } else if (!run || frame.stamp_s - run->last_s > params_.camera_blind_after_s) {
    run = BlindRun{frame.stamp_s, frame.stamp_s};  // a first blind frame, or one after a gap
  } else {
    run->last_s = std::max(run->last_s, frame.stamp_s);
  }
  const double lag = t_s_ - frame.stamp_s;
  const std::optional<Mat3> r_world_body = attitude_at(frame.stamp_s);
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {
    const vision::TagDetection& det = frame.detections[i];
    Outcome& o = out.detections[i];
    if (det.drone.empty() || det.drone == params_.own_drone) {
      ++counters_.ignored;
      o = Outcome::kIgnored;
    } else if (!det.centre_px.allFinite() || !std::isfinite(det.distance_m) || !(det.distance_m > 0.0)) {
      ++counters_.rejected_non_finite;
      o = Outcome::kRejectedNonFinite;
    } else if (!r_world_body) {
      ++counters_.no_attitude;
      o = Outcome::kNoAttitude;
    } else {
      o = update_detection(det, lag, *r_world_body, camera);
    }
  }
  return out;
}

Outcome RelativeEstimator::update_detection(const vision::TagDetection& det, double lag_s, const Mat3& r_world_body,
                                            std::size_t camera) {
  const Eigen::Vector3d z(det.centre_px.x(), det.centre_px.y(), det.distance_m);
  const std::optional<Vec3> offset = tag_offset_world(params_, r_world_body, det, camera);
  const auto it = std::find_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.drone == det.drone; });
  if (it == tracks_.end()) {
    if (static_cast<int>(tracks_.size()) >= params_.max_tracks) {
      ++counters_.refused_track_limit;
      return Outcome::kRefusedTrackLimit;
    }
    birth(det.drone, z, lag_s, r_world_body, camera, offset);
    ++counters_.tracks_born;
    ++counters_.detections_applied;
    return Outcome::kApplied;
  }
  const std::size_t k = static_cast<std::size_t>(it - tracks_.begin());
  Track& track = *it;
  const int o = track_offset(k);
  Eigen::Vector3d predicted;
  Eigen::Matrix<double, 3, 9> j;
  bool accepted = false;
  double nis = 0.0;
  if (predict_detection(params_, r_world_body, x_.segment<3>(o), x_.segment<3>(o + 3), x_.segment<3>(kOwn), lag_s,
                        predicted, &j, camera, offset)) {
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(3, x_.size());
    h.block<3, 3>(0, o) = j.block<3, 3>(0, 0);
    h.block<3, 3>(0, o + 3) = j.block<3, 3>(0, 3);
    h.block<3, 3>(0, kOwn) = j.block<3, 3>(0, 6);
    accepted = kalman_update(z - predicted, h, detection_noise(predicted.z(), camera, offset.has_value()),
                             params_.gate_chi2_detection, nis);
    if (accepted) counters_.detection_nis_sum += nis;
  }
  if (!accepted) {
    ++counters_.rejected_gate_detection;
    if (++track.consecutive_rejections < params_.reinit_after_rejections) return Outcome::kRejectedGate;
    init_track_block(k, z, lag_s, r_world_body, camera, offset);
    ++counters_.tracks_reinitialised;
  }
  track.consecutive_rejections = 0;
  track.last_detection_s = std::max(track.last_detection_s, t_s_ - lag_s);
  ++track.updates;
  ++counters_.detections_applied;
  return Outcome::kApplied;
}

void RelativeEstimator::birth(const std::string& drone, const Eigen::Vector3d& uvd, double lag_s,
                              const Mat3& r_world_body, std::size_t camera, const std::optional<Vec3>& offset) {
  const int n = static_cast<int>(x_.size());
  x_.conservativeResize(n + 6);
  x_.tail<6>().setZero();
  p_.conservativeResize(n + 6, n + 6);
  p_.rightCols<6>().setZero();
  p_.bottomRows<6>().setZero();
  tracks_.push_back(Track{drone, t_s_ - lag_s, t_s_ - lag_s, 1, 0});
  init_track_block(tracks_.size() - 1, uvd, lag_s, r_world_body, camera, offset);
}

void RelativeEstimator::init_track_block(std::size_t k, const Eigen::Vector3d& uvd, double lag_s,
                                         const Mat3& r_world_body, std::size_t camera,
                                         const std::optional<Vec3>& offset) {
  const int n = static_cast<int>(x_.size());
  const int o = track_offset(k);
  // w_k: prior N(0, sigma^2 I), independent of everything.
  const double sw = params_.initial_other_velocity_sigma_mps;
  p_.block(o, 0, 6, n).setZero();
  p_.block(0, o, n, 6).setZero();
  x_.segment<3>(o + 3).setZero();
  p_.block<3, 3>(o + 3, o + 3) = Mat3::Identity() * sw * sw;
  // p_k at the filter time: p_det + tau (w_k - v_i), with p_det from the inverse model.
  Mat3 j;
  const Vec3 p_det = invert_detection(params_, r_world_body, uvd, &j, camera, offset);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, n);
  a.block<3, 3>(0, o + 3) = lag_s * Mat3::Identity();
  a.block<3, 3>(0, kOwn) = -lag_s * Mat3::Identity();
  x_.segment<3>(o) = p_det + a * x_;
  const Eigen::MatrixXd ap = a * p_;
  const Mat3 r = detection_noise(uvd.z(), camera, offset.has_value());
  p_.block(o, 0, 3, n) = ap;
  p_.block(0, o, n, 3) = ap.transpose();
  p_.block<3, 3>(o, o) = ap * a.transpose() + j * r * j.transpose();
}

Snapshot RelativeEstimator::snapshot() const {
  Snapshot s;
  s.stamp_s = t_s_;
  for (std::size_t c = 0; c < blind_runs_.size(); ++c) {
    const std::optional<BlindRun>& run = blind_runs_[c];
    if (params_.camera_blind_after_s > 0.0 && run && run->last_s - run->first_s >= params_.camera_blind_after_s &&
        t_s_ - run->last_s <= params_.camera_blind_after_s) {
      s.blind_cameras |= std::uint32_t{1} << c;
    }
  }
  s.v_own_world_mps = x_.segment<3>(kOwn);
  s.v_own_covariance = p_.block<3, 3>(kOwn, kOwn);
  const int n = static_cast<int>(x_.size());
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    const int o = track_offset(k);
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(6, n);
    t.block<3, 3>(0, o).setIdentity();
    t.block<3, 3>(3, o + 3).setIdentity();
    t.block<3, 3>(3, kOwn) = -Mat3::Identity();
    RelativeState r;
    r.drone = tracks_[k].drone;
    r.p_rel_world_m = x_.segment<3>(o);
    r.v_other_world_mps = x_.segment<3>(o + 3);
    r.v_rel_world_mps = r.v_other_world_mps - s.v_own_world_mps;
    r.covariance = t * p_ * t.transpose();
    r.age_s = t_s_ - tracks_[k].last_detection_s;
    r.status = r.age_s <= params_.coast_after_s ? TrackStatus::kTracked : TrackStatus::kCoasting;
    r.born_s = tracks_[k].born_s;
    r.updates = tracks_[k].updates;
    s.tracks.push_back(std::move(r));
  }
  std::sort(s.tracks.begin(), s.tracks.end(),
            [](const RelativeState& a, const RelativeState& b) { return a.drone < b.drone; });
  return s;
}

}  // namespace orcamesh::estimation
