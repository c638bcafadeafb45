#pragma once
// The paper's "Kalman Filter for Relative Positioning" (section III-B of ../shared/paper/),
// as an extended Kalman filter over every other drone a drone sees with its own camera.
// No DDS: the estimator service and the in-process trial runner both call this core.
//
// ## State (one joint filter, world-aligned axes, SI units)
//   x = [ v_i,  p_1, w_1,  p_2, w_2,  ... ]         dimension 3 + 6 n
//   v_i  own velocity (world axes), shared by every track
//   p_k  relative position of tracked drone k: p_k = p_k,world - p_i,world (the project's
//        convention p_rel = p_j - p_i; the paper writes p_ij with the opposite sign)
//   w_k  velocity of drone k (world axes); v_rel,k = w_k - v_i
// Keeping one joint covariance keeps the correlations every track has through v_i.
//
// ## Process model (continuous time; the paper's equations)
//   dp_k/dt = w_k - v_i
//   dv_i/dt = k (v_i* - v_i) + n_i,   n_i white, spectral density q_i = own_accel_psd (per axis)
//   dw_k/dt = m_k,                    m_k white, spectral density M = other_accel_psd (per axis)
// v_i* is the commanded velocity, held constant between command samples (zero-order hold).
// Without a command (none yet, or the last one older than command_timeout_s) the flight
// controller is assumed to hover, v_i* = 0, as the project's flight controller does on a
// cmd_velocity deadline miss; set assume_hover_without_command = false to use v_i* = v_i
// (velocity held) instead.
// Discretised exactly for the mean over dt, with a = exp(-k dt), b = (1 - a) / k:
//   v_i' = a v_i + (1 - a) v_i*
//   p_k' = p_k + dt w_k - b v_i - (dt - b) v_i*
//   w_k' = w_k
// Process noise over dt (per axis, exact), with a2 = exp(-2k dt):
//   Q[v_i,v_i] = q_i (1 - a2) / (2k)
//   Q[p_k,v_i] = -q_i / k ((1 - a) / k - (1 - a2) / (2k))                  (-> -q_i dt^2/2)
//   Q[p_k,p_l] += q_i / k^2 (dt - 2 (1 - a) / k + (1 - a2) / (2k))  all k, l (-> q_i dt^3/3)
//   Q[p_k,p_k] += M dt^3/3              Q[p_k,w_k] = M dt^2/2      Q[w_k,w_k] = M dt
// (the k -> 0 limits in brackets are used when k dt < 1e-4 or the velocity is held).
//
// ## Measurement models
// Odometry (60 Hz): z = v_i + n, n ~ N(0, odometry_velocity_sigma^2 I); H = [I 0 ...].
// The attitude R_world_body of odometry is not a state: it is kept in a short buffer and
// interpolated (slerp) at each detection's stamp, or extrapolated at the body rate of the
// last two samples when the detection is newer than the newest odometry (by at most
// max_sample_lag_s); its error is not modelled (an attitude error e rad biases the pixel by
// about f e: at 1 mrad, 0.3 px on the AR.Drone camera).
//
// Detection of drone k (30 Hz): z = (u, v, d), pixel centre and range of one tag.
// With tau = t_filter - t_detection >= 0 (the detection's lag behind the filter), the
// drone's relative position at the detection time is p_k - tau (w_k - v_i). With the camera
// centre c = R_world_body t_body_camera and R_cam_world = R_body_cam^T R_world_body^T
// (R_body_cam and t_body_camera of the camera that took the frame, DetectionFrame::camera: a
// drone may carry a rig of several cameras, each with its own intrinsics and mount; the
// forward camera's R_body_cam is geometry::rotation_body_camera()):
//   r = p_k - tau (w_k - v_i) - c          line of sight, camera centre -> drone centre
//   q = R_cam_world r                       camera optical frame, q_z > 0 in view
//   u = fx q_x / q_z + cx,   v = fy q_y / q_z + cy    (the paper's b_j = R^T p f / (R^T p)_z)
//   d = |r| - hull_offset_m                 the tag sits on the hull face turned to the
//                                           camera, hull_offset_m nearer than the centre and
//                                           on the same line of sight, so u, v are unchanged
// Jacobians (rows of H for the blocks p_k, w_k, v_i; zero elsewhere):
//   du/dr = fx / q_z (e_x^T - (q_x / q_z) e_z^T) R_cam_world
//   dv/dr = fy / q_z (e_y^T - (q_y / q_z) e_z^T) R_cam_world
//   dd/dr = r^T / |r|
//   dr/dp_k = I,   dr/dw_k = -tau I,   dr/dv_i = +tau I
// ### Tags by their normals (tag_normal_placement; off by default, the paper's model above)
// A drone's tags sit on the vertical faces of a cube, hull_offset_m from its centre along each
// face's outward normal. Seen obliquely, a tag's centre is beside the line of sight to the
// drone's centre by hull_offset_m sin(theta) (theta: between the face normal and the line of
// sight; 9 cm at 45 degrees on the AR.Drone's 0.125 m), and two tags of one drone seen in the
// same frame place it 2 hull_offset_m sin(theta) apart: the filter, told each to within a few
// pixels, gates one, takes the other, and explains the jump between them as velocity (issue 15,
// swap_8: a track 5 m/s off for 1.8 s while measured every frame). With tag_normal_placement the
// normal of each tag's face is estimated from its corners (vision::tag_normal_camera), taken to
// world axes with the camera's mount, and levelled (the faces are vertical on the body, the
// other drone's tilt is not known and small); the tag's centre is then p_k + o, with
// o = hull_offset_m n_level, and the model above becomes
//   r = p_k + o - tau (w_k - v_i) - c,   d = |r|,   Jacobians unchanged (o is an input).
// The normal's error (and a flip of the square's mirror ambiguity when the tag is nearly
// face-on, where the two normals are close) moves the point by up to hull_offset_m times it:
// its variance (f hull_offset_m tag_normal_sigma_rad / d)^2 is added to each pixel's. A tag
// with no usable normal (seen edge-on, or within 30 degrees of vertical once levelled) falls
// back to the line-of-sight model.
// Noise: pixel sigma pixel_sigma_px on u and v; range sigma distance_sigma_abs_m +
// distance_sigma_rel * d_predicted.
// Each detection is gated: innovation y, S = H P H^T + R, rejected (and counted) when
// y^T S^-1 y > gate_chi2_detection (chi-square, 3 dof; 16.27 = 99.9 %). Odometry likewise
// with gate_chi2_odometry. After reinit_after_rejections consecutive gate rejections of one
// track the track is re-initialised from the measurement (the paper notes estimates can
// spike; this keeps a wrong track from locking out every later measurement).
//
// ## Tracks
// Born on the first accepted detection of a drone (the detector maps tag id -> drone name;
// a drone may carry several tags, each detection is one update): p from inverting the
// detection model, its covariance J R J^T through the inverse's Jacobian J, w_k = 0 with
// covariance initial_other_velocity_sigma_mps^2 I, uncorrelated with the rest.
// Tracked while the last accepted detection is at most coast_after_s old, coasting after
// (prediction only; covariance grows), dropped once it is older than drop_after_s.
//
// ## Time (stamps of samples, never the wall clock)
// The filter time is the newest accepted stamp. A sample newer than it first predicts the
// state to its stamp. A sample older by at most max_sample_lag_s is used without rewinding:
// a detection through the lag tau above, odometry velocity as a measurement of the current
// v_i (error <= k tau |v_i* - v_i|), its attitude stored at its own stamp, a command from the
// current time on. Older samples are rejected as stale (counted). A sample more than
// max_time_jump_s newer than the filter time is rejected (counted) so that one wrong stamp
// cannot push the filter into the future and lock every later sample out as stale; after
// reinit_after_rejections such samples in a row the jump is taken as real (e.g. a replay
// restarted): the filter moves there, which drops every track older than drop_after_s.
// Non-finite values,
// non-unit quaternions, ranges <= 0 and negative or non-finite stamps are rejected (counted).
//
// ## Blind cameras
// Each applied frame says whether its camera could have seen a tag (vision::DetectionFrame::
// camera_blind: no detection and a contrast too low for one, "Camera health" of the detector).
// A camera is reported blind (Snapshot::blind_cameras) once its applied frames have been judged
// blind for camera_blind_after_s in a row (the stamp of the newest minus that of the first of
// the run), so a frame or two of glare as the drone turns does not count; one frame that could
// see clears it (no hold: a camera that turns out of the sun sees at once). A gap of more than
// camera_blind_after_s between two of its blind frames starts a new run, and a run whose newest
// frame is more than camera_blind_after_s behind the filter time is not reported: a camera whose
// frames stopped is not known to be blind (the detections' own deadline covers a silent one). The filter itself does not use it (a blind frame is an empty frame, as the
// paper's): it is for the avoidance's gaze, which then looks with a camera that sees.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "orcamesh/geometry/geometry.hpp"
#include "orcamesh/vision/camera.hpp"
#include "orcamesh/vision/tag_detector.hpp"

namespace orcamesh::estimation {

using geometry::Mat3;
using geometry::Quat;
using geometry::Vec3;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// One camera of the drone's rig as the estimator needs it: the intrinsics of its detections'
/// pixels and its mount on the body.
struct CameraMount {
  vision::CameraModel camera;           ///< validated
  Vec3 t_body_camera_m = Vec3::Zero();  ///< camera centre in the body frame, m, |.| <= 2
  Mat3 r_body_camera = geometry::rotation_body_camera();  ///< optical axes in the body frame (a rotation)
};

struct EstimatorParams {
  std::string own_drone;  ///< this drone's name; detections of it are ignored. Non-empty.
  /// Camera 0 of the rig (the forward camera by default): intrinsics of its detections' pixels
  /// (validated), its centre in the body frame (m, |.| <= 2) and its mount rotation.
  vision::CameraModel camera;
  Vec3 t_body_camera_m = Vec3::Zero();
  Mat3 r_body_camera = geometry::rotation_body_camera();
  /// Cameras 1, 2, ... of the rig (none by default: the paper's single forward camera).
  std::vector<CameraMount> more_cameras;
  /// Camera c of the rig (0: the fields above); throws std::out_of_range.
  CameraMount mount(std::size_t c) const;
  std::size_t camera_count() const { return 1 + more_cameras.size(); }

  double velocity_gain_per_s = 2.0;  ///< k of dv_i/dt = k (v_i* - v_i), 1/s, in (0, 100]
  double own_accel_psd = 0.5;        ///< q_i, m^2/s^3, in (0, 100]
  double other_accel_psd = 1.0;      ///< M (per axis), m^2/s^3, in (0, 100]
  bool assume_hover_without_command = true;  ///< v_i* = 0 (true) or v_i (false) without command
  double command_timeout_s = 0.5;    ///< a command older than this is no longer applied, s, (0, 10]

  double odometry_velocity_sigma_mps = 0.1;  ///< m/s, in (0, 10]
  double pixel_sigma_px = 2.0;               ///< px, in (0, 100]
  double distance_sigma_abs_m = 0.05;        ///< m, in [0, 10]
  double distance_sigma_rel = 0.05;          ///< fraction of range, in [0, 1]; abs + rel > 0
  double hull_offset_m = 0.0;                ///< centre -> tag face along the sight line, m, [0, 2]
  /// Place the drone's centre behind each tag along the tag's own face normal (estimated from
  /// its corners, "Tags by their normals" above) instead of along the line of sight.
  bool tag_normal_placement = false;
  /// Uncertainty of that normal, rad, in (0, 1]: adds (f hull_offset_m sigma / d)^2 to the
  /// pixel variance of a detection placed by it.
  double tag_normal_sigma_rad = 0.1;

  double initial_own_velocity_sigma_mps = 1.0;    ///< prior of v_i, m/s, in (0, 100]
  double initial_other_velocity_sigma_mps = 1.5;  ///< prior of w_k at birth, m/s, in (0, 100]

  double gate_chi2_detection = 16.27;  ///< Mahalanobis^2 gate, 3 dof, > 0 (16.27 = 99.9 %)
  double gate_chi2_odometry = 16.27;   ///< Mahalanobis^2 gate, 3 dof, > 0
  int reinit_after_rejections = 5;     ///< consecutive gated detections before re-init, >= 1

  double coast_after_s = 0.2;     ///< s without an accepted detection before coasting, > 0
  double drop_after_s = 3.0;      ///< s without an accepted detection before dropping, > coast
  double max_sample_lag_s = 0.1;  ///< samples older than filter time - this are stale, [0, 5]
  double max_time_jump_s = 10.0;  ///< larger forward stamp jumps are refused (above), s, > 0
  double attitude_buffer_s = 1.0; ///< attitude history kept, s, >= max_sample_lag_s
  int max_tracks = 16;            ///< births beyond this are refused (counted), in [1, 64]
  /// A camera whose frames were judged blind this long in a row is reported blind ("Blind
  /// cameras" above), s, [0, 60]; 0: never reported.
  double camera_blind_after_s = 0.5;

  /// Throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

struct OdometrySample {
  double stamp_s = 0.0;
  Vec3 v_world_mps = Vec3::Zero();              ///< own velocity in world axes
  Quat q_world_body = Quat::Identity();         ///< attitude (unit quaternion)
  /// From a body-frame velocity (nav_msgs/Odometry's twist is in the child, body, frame).
  static OdometrySample from_body_velocity(double stamp_s, const Vec3& v_body_mps, const Quat& q_world_body);
};

struct CommandSample {
  double stamp_s = 0.0;
  Vec3 v_world_mps = Vec3::Zero();  ///< commanded velocity v_i*, world axes
};

enum class Outcome {
  kApplied,           ///< used by the filter
  kRejectedNonFinite, ///< NaN/inf or malformed (non-unit quaternion, range <= 0, bad stamp)
  kRejectedStale,     ///< older than filter time - max_sample_lag_s
  kRejectedTimeJump,  ///< newer than filter time + max_time_jump_s (see Time above)
  kRejectedGate,      ///< failed the Mahalanobis gate
  kNoAttitude,        ///< detection with no attitude at its stamp yet
  kIgnored,           ///< own drone, unmapped tag (empty drone name), behind the camera
  kRejectedCamera,    ///< a frame from a camera index the rig does not have (Counters::rejected_camera)
  kRefusedTrackLimit, ///< would be a new track beyond max_tracks
};

struct FrameOutcome {
  Outcome frame = Outcome::kApplied;  ///< of the frame as a whole (stamp, status)
  std::vector<Outcome> detections;    ///< one per detection, same order
};

enum class TrackStatus { kTracked, kCoasting };

struct RelativeState {
  std::string drone;
  Vec3 p_rel_world_m = Vec3::Zero();     ///< p_j - p_i
  Vec3 v_rel_world_mps = Vec3::Zero();   ///< v_j - v_i
  Vec3 v_other_world_mps = Vec3::Zero(); ///< v_j
  Mat6 covariance = Mat6::Zero();        ///< of (p_rel, v_rel)
  TrackStatus status = TrackStatus::kTracked;
  double age_s = 0.0;                    ///< filter time - last accepted detection stamp
  double born_s = 0.0;
  std::uint64_t updates = 0;
};

struct Snapshot {
  double stamp_s = 0.0;  ///< filter time the states refer to
  Vec3 v_own_world_mps = Vec3::Zero();
  Mat3 v_own_covariance = Mat3::Zero();
  std::vector<RelativeState> tracks;  ///< sorted by drone name
  /// Bit c set: camera c of the rig is blind ("Blind cameras" above). Bits at and above the
  /// rig's camera count are 0.
  std::uint32_t blind_cameras = 0;
};

struct Counters {
  std::uint64_t odometry_applied = 0, commands_applied = 0, frames_applied = 0, detections_applied = 0;
  std::uint64_t rejected_non_finite = 0, rejected_stale = 0, rejected_time_jump = 0, rejected_gate_detection = 0,
                rejected_gate_odometry = 0, no_attitude = 0, ignored = 0, refused_track_limit = 0;
  std::uint64_t rejected_camera = 0;  ///< frames from a camera index the rig does not have
  std::uint64_t tracks_born = 0, tracks_dropped = 0, tracks_reinitialised = 0;
  /// Sums of the normalised innovation squared (y^T S^-1 y) of accepted updates: divided by the
  /// matching *_applied count (minus births for detections) the mean is ~3 for a consistent filter.
  double detection_nis_sum = 0.0, odometry_nis_sum = 0.0;
};

/// Expected (u, v, d) of a detection by camera `camera` of the rig and, when `jacobian` is
/// non-null, its derivative with respect to (p_k, w_k, v_i) (3 x 9), per the model above.
/// With `tag_offset_world` (o of "Tags by their normals") the tag's centre is p_rel + o and d is
/// the range to it; without, the line-of-sight model with hull_offset_m.
/// Returns false (outputs untouched) when the drone is not in front of the camera
/// (q_z <= 1e-6) or r = 0. Throws std::out_of_range for a camera not in the rig.
bool predict_detection(const EstimatorParams& params, const Mat3& r_world_body, const Vec3& p_rel, const Vec3& w_other,
                       const Vec3& v_own, double lag_s, Eigen::Vector3d& uvd,
                       Eigen::Matrix<double, 3, 9>* jacobian = nullptr, std::size_t camera = 0,
                       const std::optional<Vec3>& tag_offset_world = std::nullopt);

/// Inverse of predict_detection at lag 0 with w_k = v_i: p_rel from (u, v, d), and
/// d p_rel / d (u, v, d) when `jacobian` is non-null.
Vec3 invert_detection(const EstimatorParams& params, const Mat3& r_world_body, const Eigen::Vector3d& uvd,
                      Mat3* jacobian = nullptr, std::size_t camera = 0,
                      const std::optional<Vec3>& tag_offset_world = std::nullopt);

/// o of "Tags by their normals" for a detection by camera `camera` of the rig: nullopt when
/// tag_normal_placement is off or the tag's normal is not usable (the line-of-sight model then).
std::optional<Vec3> tag_offset_world(const EstimatorParams& params, const Mat3& r_world_body,
                                     const vision::TagDetection& det, std::size_t camera = 0);

class RelativeEstimator {
 public:
  /// Validates params (std::invalid_argument naming the field).
  explicit RelativeEstimator(EstimatorParams params);

  Outcome add_odometry(const OdometrySample& s);
  Outcome add_command(const CommandSample& s);
  /// One camera frame's detections (also an empty frame: it advances time and ages tracks).
  FrameOutcome add_detections(const vision::DetectionFrame& frame);
  /// Predicts to `stamp_s` without a measurement (e.g. on a deadline miss); stale if older.
  Outcome advance_to(double stamp_s);

  /// The current estimate at the filter time.
  Snapshot snapshot() const;
  const Counters& counters() const { return counters_; }
  const EstimatorParams& params() const { return params_; }
  /// Filter time; nullopt before the first accepted sample.
  std::optional<double> time_s() const { return started_ ? std::optional<double>(t_s_) : std::nullopt; }
  /// Full joint state and covariance (layout above), for tests and logs.
  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return p_; }

 private:
  struct Track {
    std::string drone;
    double last_detection_s = 0.0;
    double born_s = 0.0;
    std::uint64_t updates = 0;
    int consecutive_rejections = 0;
  };
  struct Attitude {
    double stamp_s;
    Quat q_world_body;
  };

  // Moves the filter to stamp_s (predicting when newer); kApplied, kRejectedStale or
  // kRejectedTimeJump (counted here).
  Outcome move_to(double stamp_s);
  void predict(double dt);
  void drop_old_tracks();
  Vec3 command_now() const;
  std::optional<Mat3> attitude_at(double stamp_s) const;
  Outcome update_detection(const vision::TagDetection& det, double lag_s, const Mat3& r_world_body, std::size_t camera);
  void birth(const std::string& drone, const Eigen::Vector3d& uvd, double lag_s, const Mat3& r_world_body,
             std::size_t camera, const std::optional<Vec3>& offset);
  void init_track_block(std::size_t k, const Eigen::Vector3d& uvd, double lag_s, const Mat3& r_world_body,
                        std::size_t camera, const std::optional<Vec3>& offset);
  void remove_track(std::size_t k);
  Eigen::Matrix3d detection_noise(double predicted_range_m, std::size_t camera, bool by_normal) const;
  // Joseph-form update of the joint state with a 3-d measurement; returns false when gated.
  bool kalman_update(const Eigen::Vector3d& innovation, const Eigen::MatrixXd& h, const Eigen::Matrix3d& r,
                     double gate_chi2, double& nis);

  EstimatorParams params_;
  bool started_ = false;
  double t_s_ = 0.0;
  Eigen::VectorXd x_;
  Eigen::MatrixXd p_;
  std::vector<Track> tracks_;
  std::deque<Attitude> attitudes_;
  std::optional<CommandSample> command_;
  struct BlindRun {
    double first_s = 0.0, last_s = 0.0;  // stamps of the run's first and newest blind frame
  };
  std::vector<std::optional<BlindRun>> blind_runs_;  // per rig camera: its blind run, if in one
  int odometry_rejections_ = 0;
  int time_jump_rejections_ = 0;
  Counters counters_;
};

}  // namespace orcamesh::estimation
