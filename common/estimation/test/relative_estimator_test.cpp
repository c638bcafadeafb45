// Tests of the relative-state EKF against a small sensor simulator (truth integrated at
// 600 Hz with the paper's dynamics; odometry 60 Hz, commands 30 Hz, detections 30 Hz).
#include "orcamesh/estimation/relative_estimator.hpp"

#include <cmath>
#include <map>
#include <random>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

namespace orcamesh::estimation {
namespace {

using vision::DetectionFrame;
using vision::TagDetection;

EstimatorParams test_params() {
  EstimatorParams p;
  p.own_drone = "drone1";
  p.camera = vision::CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0);
  p.t_body_camera_m = Vec3(0.2, 0.0, 0.0);
  p.hull_offset_m = 0.25;
  p.own_accel_psd = 0.2;
  p.other_accel_psd = 0.02;
  return p;
}

// Chi-square quantile by the Wilson-Hilferty approximation (good to ~0.1 % for dof > 50).
double chi2_quantile(double dof, double z) {
  const double c = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
}

// Truth and sensors of one observing drone (drone1) and one other (drone2).
struct Simulator {
  static constexpr int kRate = 600;  // truth steps per second
  EstimatorParams params;
  std::mt19937 rng;
  std::normal_distribution<double> n01{0.0, 1.0};
  Vec3 v_own, w_other, p_rel, v_cmd;
  double yaw_amplitude_rad = 0.3;
  double detection_latency_s = 0.0;  // detections delivered this late (after newer odometry)
  bool detections_on = true;
  bool random_commands = true;  // new random command every second (else constant)
  long next_step = 0;           // run() continues the same clock

  struct Truth {
    Vec3 p_rel, v_rel;
  };
  std::map<long, Truth> truth;  // by step

  Simulator(EstimatorParams p, unsigned seed, Vec3 p0, Vec3 w0, Vec3 v0)
      : params(std::move(p)), rng(seed), v_own(v0), w_other(w0), p_rel(p0), v_cmd(v0) {}

  Vec3 gauss3(double sigma) { return Vec3(n01(rng), n01(rng), n01(rng)) * sigma; }
  Quat attitude(double t) const { return geometry::quaternion_from_rpy(0.0, 0.0, yaw_amplitude_rad * std::sin(0.4 * t)); }

  // Independent of the estimator's model code: project the tag (on the hull, on the sight line).
  bool detect(double t, TagDetection& d) {
    const Mat3 r_wb = attitude(t).toRotationMatrix();
    const Vec3 sight = p_rel - r_wb * params.t_body_camera_m;
    const Vec3 q = geometry::rotation_body_camera().transpose() * (r_wb.transpose() * sight);
    Eigen::Vector2d uv;
    if (!params.camera.project(q, uv)) return false;
    if (uv.x() < 0 || uv.y() < 0 || uv.x() > params.camera.width_px - 1 || uv.y() > params.camera.height_px - 1)
      return false;
    const double range = sight.norm() - params.hull_offset_m;
    const double sd = params.distance_sigma_abs_m + params.distance_sigma_rel * range;
    d.tag_id = 4;
    d.drone = "drone2";
    d.centre_px = uv + Eigen::Vector2d(n01(rng), n01(rng)) * params.pixel_sigma_px;
    d.distance_m = range + sd * n01(rng);
    return true;
  }

  // Runs [0, duration] feeding `est`; calls `on_step(t)` after each delivery.
  template <typename F>
  void run(RelativeEstimator& est, double duration_s, F&& on_update) {
    std::multimap<double, std::function<void()>> pending;  // delivery time -> delivery
    const double k = params.velocity_gain_per_s;
    const double dt = 1.0 / kRate;
    std::uniform_real_distribution<double> cmd(-0.4, 0.4);
    const long end = next_step + static_cast<long>(duration_s * kRate);
    for (long i = next_step; i <= end; ++i) {
      const double t = static_cast<double>(i) / kRate;
      truth[i] = {p_rel, w_other - v_own};
      if (random_commands && i % kRate == 0 && i > 0) v_cmd = Vec3(0.3 + cmd(rng), cmd(rng), 0.3 * cmd(rng));
      if (i % 20 == 0) {  // 30 Hz commands
        const CommandSample c{t, v_cmd};
        pending.emplace(t, [&est, c] { est.add_command(c); });
      }
      if (i % 10 == 0) {  // 60 Hz odometry
        const OdometrySample o{t, v_own + gauss3(params.odometry_velocity_sigma_mps), attitude(t)};
        pending.emplace(t + 1e-9, [&est, o] { est.add_odometry(o); });
      }
      if (i % 20 == 5) {  // 30 Hz frames, offset from the commands
        DetectionFrame f;
        f.stamp_s = t;
        TagDetection d;
        if (detections_on && detect(t, d)) f.detections.push_back(d);
        pending.emplace(t + detection_latency_s, [&est, f] { est.add_detections(f); });
      }
      while (!pending.empty() && pending.begin()->first <= t + 1e-6) {
        pending.begin()->second();
        pending.erase(pending.begin());
        on_update();
      }
      // Truth dynamics (Euler at 600 Hz), the paper's model.
      v_own += k * (v_cmd - v_own) * dt + gauss3(std::sqrt(params.own_accel_psd * dt));
      w_other += gauss3(std::sqrt(params.other_accel_psd * dt));
      p_rel += (w_other - v_own) * dt;
    }
    next_step = end + 1;
  }

  const Truth& truth_at(double stamp_s) const { return truth.at(std::lround(stamp_s * kRate)); }
};

double nees(const RelativeState& s, const Simulator::Truth& truth) {
  Eigen::Matrix<double, 6, 1> e;
  e << s.p_rel_world_m - truth.p_rel, s.v_rel_world_mps - truth.v_rel;
  return e.dot(s.covariance.ldlt().solve(e));
}


struct NeesResult { std::vector<double> total, pos, vel; std::vector<int> count; };
NeesResult mean_nees(const EstimatorParams& params, int runs, double latency, const std::vector<double>& times,
                     double w_scale, unsigned seed0) {
  NeesResult r{std::vector<double>(times.size()), std::vector<double>(times.size()), std::vector<double>(times.size()),
               std::vector<int>(times.size())};
  for (int run = 0; run < runs; ++run) {
    std::mt19937 init(seed0 + 1000 + run);
    std::normal_distribution<double> n(0.0, 1.0);
    const double sw = params.initial_other_velocity_sigma_mps * w_scale;
    const Vec3 w0(n(init) * sw, n(init) * sw * 0.2, n(init) * sw * 0.1);
    Simulator sim(params, seed0 + 77 + run, Vec3(9.0, 0.3 * n(init), 0.2 * n(init)), w0, Vec3(0.3, 0.0, 0.0));
    sim.detection_latency_s = latency;
    RelativeEstimator est(params);
    std::size_t next = 0;
    sim.run(est, times.back() + 0.01, [&] {
      if (next >= times.size()) return;
      const Snapshot s = est.snapshot();
      if (s.stamp_s + 1e-9 < times[next]) return;
      if (!s.tracks.empty() && s.tracks[0].status == TrackStatus::kTracked) {
        const auto& tr = sim.truth_at(s.stamp_s);
        const auto& st = s.tracks[0];
        r.total[next] += nees(st, tr);
        const Vec3 ep = st.p_rel_world_m - tr.p_rel, ev = st.v_rel_world_mps - tr.v_rel;
        r.pos[next] += ep.dot(st.covariance.block<3,3>(0,0).ldlt().solve(ep));
        r.vel[next] += ev.dot(st.covariance.block<3,3>(3,3).ldlt().solve(ev));
        ++r.count[next];
      }
      ++next;
    });
  }
  for (std::size_t c = 0; c < times.size(); ++c) {
    r.total[c] /= r.count[c]; r.pos[c] /= r.count[c]; r.vel[c] /= r.count[c];
  }
  return r;
}

TEST(DetectionModel, GivenADroneStraightAheadThenItProjectsOnThePrincipalPointAtItsRangeMinusTheHullOffset) {
  EstimatorParams p = test_params();
  Eigen::Vector3d uvd;
  // Own drone yawed 90 deg (facing +y world); other 5 m along +y, camera 0.2 m ahead of centre.
  const Mat3 r = geometry::quaternion_from_rpy(0, 0, M_PI / 2).toRotationMatrix();
  ASSERT_TRUE(predict_detection(p, r, Vec3(0.0, 5.2, 0.0), Vec3::Zero(), Vec3::Zero(), 0.0, uvd));
  EXPECT_NEAR(uvd.x(), p.camera.cx_px, 1e-9);
  EXPECT_NEAR(uvd.y(), p.camera.cy_px, 1e-9);
  EXPECT_NEAR(uvd.z(), 5.0 - 0.25, 1e-12);
  // 1 m to the drone's left (world -x when facing +y) and 0.5 m up: left of and above centre.
  ASSERT_TRUE(predict_detection(p, r, Vec3(-1.0, 5.2, 0.5), Vec3::Zero(), Vec3::Zero(), 0.0, uvd));
  EXPECT_NEAR(uvd.x(), p.camera.cx_px - p.camera.fx_px * 1.0 / 5.0, 1e-9);
  EXPECT_NEAR(uvd.y(), p.camera.cy_px - p.camera.fy_px * 0.5 / 5.0, 1e-9);
  // Behind the camera: no prediction.
  EXPECT_FALSE(predict_detection(p, r, Vec3(0.0, -3.0, 0.0), Vec3::Zero(), Vec3::Zero(), 0.0, uvd));
}

TEST(DetectionModel, AnalyticJacobianMatchesCentralDifferences) {
  EstimatorParams p = test_params();
  const Mat3 r = geometry::quaternion_from_rpy(0.05, -0.1, 0.7).toRotationMatrix();
  Eigen::Matrix<double, 9, 1> x0;
  x0 << 3.0, 4.0, 0.4, -0.5, 0.2, 0.1, 0.6, -0.3, 0.05;  // p, w, v
  const double lag = 0.03;
  auto h = [&](const Eigen::Matrix<double, 9, 1>& x) {
    Eigen::Vector3d z;
    EXPECT_TRUE(predict_detection(p, r, x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), lag, z));
    return z;
  };
  Eigen::Vector3d z;
  Eigen::Matrix<double, 3, 9> j;
  ASSERT_TRUE(predict_detection(p, r, x0.segment<3>(0), x0.segment<3>(3), x0.segment<3>(6), lag, z, &j));
  for (int c = 0; c < 9; ++c) {
    const double eps = 1e-6;
    Eigen::Matrix<double, 9, 1> xp = x0, xm = x0;
    xp(c) += eps;
    xm(c) -= eps;
    const Eigen::Vector3d num = (h(xp) - h(xm)) / (2 * eps);
    for (int rr = 0; rr < 3; ++rr) EXPECT_NEAR(j(rr, c), num(rr), 1e-5 * std::max(1.0, std::abs(num(rr))));
  }
}

TEST(DetectionModel, InverseRecoversThePositionAndItsJacobianMatchesCentralDifferences) {
  EstimatorParams p = test_params();
  const Mat3 r = geometry::quaternion_from_rpy(0.0, 0.1, -0.4).toRotationMatrix();
  const Vec3 p_rel(4.0, -1.5, 0.7);
  Eigen::Vector3d uvd;
  ASSERT_TRUE(predict_detection(p, r, p_rel, Vec3::Zero(), Vec3::Zero(), 0.0, uvd));
  Mat3 j;
  EXPECT_NEAR((invert_detection(p, r, uvd, &j) - p_rel).norm(), 0.0, 1e-9);
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d a = uvd, b = uvd;
    a(c) += 1e-5;
    b(c) -= 1e-5;
    const Vec3 num = (invert_detection(p, r, a) - invert_detection(p, r, b)) / 2e-5;
    EXPECT_NEAR((j.col(c) - num).norm(), 0.0, 1e-6 * std::max(1.0, num.norm()));
  }
}

TEST(RelativeEstimator, GivenNoisyDetectionsOfAnApproachingDroneWhenFilteredThenItConvergesToTheTruth) {
  // GIVEN drone2 8 m ahead closing at about 0.8 m/s, seen at 30 Hz.
  Simulator sim(test_params(), 42, Vec3(8.0, 0.5, 0.2), Vec3(-0.5, 0.0, 0.0), Vec3(0.3, 0.0, 0.0));
  RelativeEstimator est(sim.params);
  double first_error = -1.0;
  // WHEN it is filtered for 6 s
  sim.run(est, 6.0, [&] {
    const Snapshot s = est.snapshot();
    if (first_error < 0 && !s.tracks.empty())
      first_error = (s.tracks[0].p_rel_world_m - sim.truth_at(s.stamp_s).p_rel).norm();
  });
  // THEN the estimate is near the truth, far better than the velocity prior (1.5 m/s).
  const Snapshot s = est.snapshot();
  ASSERT_EQ(s.tracks.size(), 1u);
  const RelativeState& t = s.tracks[0];
  const auto& truth = sim.truth_at(s.stamp_s);
  EXPECT_EQ(t.drone, "drone2");
  EXPECT_EQ(t.status, TrackStatus::kTracked);
  EXPECT_LT((t.p_rel_world_m - truth.p_rel).norm(), 0.25);
  EXPECT_LT((t.v_rel_world_mps - truth.v_rel).norm(), 0.3);
  EXPECT_LT(std::sqrt(t.covariance.block<3, 3>(3, 3).trace()), 0.5);
  EXPECT_GT(first_error, 0.0);
  EXPECT_EQ(est.counters().tracks_born, 1u);
  EXPECT_GT(est.counters().detections_applied, 150u);
}

class NeesAtLatency : public ::testing::TestWithParam<double> {};

TEST_P(NeesAtLatency, GivenSeededRunsThenTheMeanNeesLiesWithinTheChiSquare95PercentBounds) {
  // GIVEN 40 seeded runs whose truth follows the filter's model (other drone's initial velocity
  // drawn from the filter's own prior), detections delivered GetParam() s late (0.025 s: after
  // newer odometry, so the lag path and attitude interpolation are exercised; 0: before the
  // next odometry, so attitude extrapolation is)
  constexpr int kRuns = 40;
  const std::vector<double> times{0.5, 1.0, 2.0};
  // WHEN filtered
  const NeesResult r = mean_nees(test_params(), kRuns, GetParam(), times, 1.0, 5);
  // THEN at each check time the mean NEES of (p_rel, v_rel) (6 dof) is inside the two-sided
  // 95 % interval of chi-square(6 kRuns) / kRuns.
  const double dof = 6.0 * kRuns;
  const double lo = chi2_quantile(dof, -1.959964) / kRuns, hi = chi2_quantile(dof, 1.959964) / kRuns;
  for (std::size_t c = 0; c < times.size(); ++c) {
    std::printf("latency %.3f s, t = %.1f s: mean NEES %.2f (95 %% bounds [%.2f, %.2f])\n", GetParam(), times[c],
                r.total[c], lo, hi);
    ASSERT_EQ(r.count[c], kRuns) << "every run must still track at t = " << times[c];
    EXPECT_GT(r.total[c], lo) << "t = " << times[c];
    EXPECT_LT(r.total[c], hi) << "t = " << times[c];
  }
}

INSTANTIATE_TEST_SUITE_P(Latencies, NeesAtLatency, ::testing::Values(0.0, 0.025));

TEST(RelativeEstimator, GivenSeededRunsThenTheMeanNormalisedInnovationIsNearThree) {
  EstimatorParams params = test_params();
  double nis_sum = 0.0;
  std::uint64_t n = 0;
  for (int run = 0; run < 10; ++run) {
    Simulator sim(params, 500 + run, Vec3(7.0, 0.2, 0.0), Vec3(-0.3, 0.0, 0.0), Vec3(0.3, 0.0, 0.0));
    RelativeEstimator est(params);
    sim.run(est, 3.0, [] {});
    nis_sum += est.counters().detection_nis_sum;
    n += est.counters().detections_applied - est.counters().tracks_born;
  }
  ASSERT_GT(n, 500u);
  // chi-square(3) mean 3; the 99.9 % gate trims the tail slightly. Standard error ~0.1.
  EXPECT_NEAR(nis_sum / static_cast<double>(n), 3.0, 0.3);
}

TEST(RelativeEstimator, GivenATrackWhenTheDroneLeavesTheViewThenItCoastsWithGrowingCovarianceAndIsDropped) {
  EstimatorParams params = test_params();
  params.coast_after_s = 0.2;
  params.drop_after_s = 2.0;
  Simulator sim(params, 3, Vec3(6.0, 0.0, 0.0), Vec3(-0.3, 0.0, 0.0), Vec3(0.2, 0.0, 0.0));
  RelativeEstimator est(params);
  // GIVEN a track born and followed for 2 s
  sim.run(est, 2.0, [] {});
  Snapshot s = est.snapshot();
  ASSERT_EQ(s.tracks.size(), 1u);
  EXPECT_EQ(s.tracks[0].status, TrackStatus::kTracked);
  EXPECT_GT(s.tracks[0].born_s, 0.0);
  EXPECT_LT(s.tracks[0].born_s, 0.05);
  const double trace_tracked = s.tracks[0].covariance.block<3, 3>(0, 0).trace();
  const double last_seen = s.stamp_s - s.tracks[0].age_s;
  // WHEN nothing is seen any more (empty frames keep coming)
  sim.detections_on = false;
  std::vector<double> traces;
  bool coasting_seen = false, dropped = false;
  double dropped_at = -1.0;
  sim.run(est, 2.5, [&] {
    const Snapshot now = est.snapshot();
    if (now.tracks.empty()) {
      if (!dropped) dropped_at = now.stamp_s;
      dropped = true;
      return;
    }
    if (now.tracks[0].status == TrackStatus::kCoasting) {
      coasting_seen = true;
      EXPECT_GT(now.tracks[0].age_s, params.coast_after_s);
      traces.push_back(now.tracks[0].covariance.block<3, 3>(0, 0).trace());
    }
  });
  // THEN it coasts, its position covariance grows (odometry updates may trim it a little
  // between frames, so compare 0.25 s apart), and it is dropped 2 s after the last sighting.
  EXPECT_TRUE(coasting_seen);
  ASSERT_GT(traces.size(), 100u);
  for (std::size_t i = 30; i < traces.size(); i += 30) EXPECT_GT(traces[i], traces[i - 30]);
  EXPECT_GT(traces.back(), 2.0 * trace_tracked);
  EXPECT_TRUE(dropped);
  EXPECT_NEAR(dropped_at, last_seen + params.drop_after_s, 0.02);
  EXPECT_EQ(est.counters().tracks_dropped, 1u);
}

TEST(RelativeEstimator, GivenAnOutlierDistanceWhenItArrivesThenTheGateRejectsAndCountsItAndTheStateIsUnchanged) {
  EstimatorParams params = test_params();
  Simulator sim(params, 8, Vec3(5.0, 0.2, 0.0), Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 0.0));
  RelativeEstimator est(params);
  sim.run(est, 2.0, [] {});
  ASSERT_EQ(est.snapshot().tracks.size(), 1u);
  const Eigen::VectorXd x_before = est.state();
  const double t = *est.time_s();
  // GIVEN a detection 3 m too far at the filter time
  Eigen::Vector3d uvd;
  const Mat3 r = sim.attitude(t).toRotationMatrix();
  ASSERT_TRUE(predict_detection(params, r, x_before.segment<3>(3), x_before.segment<3>(6), x_before.segment<3>(0), 0.0,
                                uvd));
  DetectionFrame f;
  f.stamp_s = t;
  TagDetection d;
  d.drone = "drone2";
  d.centre_px = uvd.head<2>();
  d.distance_m = uvd.z() + 3.0;
  f.detections.push_back(d);
  const auto gated_before = est.counters().rejected_gate_detection;
  // WHEN it is added
  const FrameOutcome out = est.add_detections(f);
  // THEN it is rejected by the gate, counted, and nothing moved
  ASSERT_EQ(out.detections.size(), 1u);
  EXPECT_EQ(out.detections[0], Outcome::kRejectedGate);
  EXPECT_EQ(est.counters().rejected_gate_detection, gated_before + 1);
  EXPECT_EQ((est.state() - x_before).norm(), 0.0);
  // AND a consistent detection at the same time passes the gate.
  f.detections[0].distance_m = uvd.z() + 0.05;
  EXPECT_EQ(est.add_detections(f).detections[0], Outcome::kApplied);
}

TEST(RelativeEstimator, GivenPersistentlyInconsistentDetectionsThenTheTrackIsReinitialisedFromThem) {
  EstimatorParams params = test_params();
  params.reinit_after_rejections = 3;
  RelativeEstimator est(params);
  ASSERT_EQ(est.add_odometry({0.0, Vec3::Zero(), Quat::Identity()}), Outcome::kApplied);
  auto frame = [](double t, double u, double dist) {
    DetectionFrame f;
    f.stamp_s = t;
    TagDetection d;
    d.drone = "drone2";
    d.centre_px = Eigen::Vector2d(u, 179.5);
    d.distance_m = dist;
    f.detections.push_back(d);
    return f;
  };
  ASSERT_EQ(est.add_detections(frame(0.01, 319.5, 5.0)).detections[0], Outcome::kApplied);
  // The drone "jumps" to 2 m (e.g. the first sighting was a misdetection).
  EXPECT_EQ(est.add_detections(frame(0.02, 319.5, 2.0)).detections[0], Outcome::kRejectedGate);
  EXPECT_EQ(est.add_detections(frame(0.03, 319.5, 2.0)).detections[0], Outcome::kRejectedGate);
  EXPECT_EQ(est.add_detections(frame(0.04, 319.5, 2.0)).detections[0], Outcome::kApplied);
  EXPECT_EQ(est.counters().tracks_reinitialised, 1u);
  EXPECT_NEAR(est.snapshot().tracks[0].p_rel_world_m.x(), 2.0 + params.hull_offset_m + 0.2, 0.05);
}

TEST(RelativeEstimator, GivenNonFiniteOrMalformedInputsThenTheyAreRejectedCountedAndTheStateStaysFinite) {
  RelativeEstimator est(test_params());
  ASSERT_EQ(est.add_odometry({0.0, Vec3(0.1, 0, 0), Quat::Identity()}), Outcome::kApplied);
  EXPECT_EQ(est.add_odometry({0.1, Vec3(NAN, 0, 0), Quat::Identity()}), Outcome::kRejectedNonFinite);
  EXPECT_EQ(est.add_odometry({0.1, Vec3::Zero(), Quat(2.0, 0, 0, 0)}), Outcome::kRejectedNonFinite);
  EXPECT_EQ(est.add_odometry({INFINITY, Vec3::Zero(), Quat::Identity()}), Outcome::kRejectedNonFinite);
  EXPECT_EQ(est.add_command({NAN, Vec3::Zero()}), Outcome::kRejectedNonFinite);
  EXPECT_EQ(est.add_command({0.1, Vec3(0, INFINITY, 0)}), Outcome::kRejectedNonFinite);
  DetectionFrame f;
  f.stamp_s = 0.1;
  TagDetection d;
  d.drone = "drone2";
  d.centre_px = Eigen::Vector2d(NAN, 100.0);
  d.distance_m = 3.0;
  f.detections.push_back(d);
  d.centre_px = Eigen::Vector2d(300.0, 100.0);
  d.distance_m = -1.0;
  f.detections.push_back(d);
  d.distance_m = NAN;
  f.detections.push_back(d);
  const FrameOutcome out = est.add_detections(f);
  for (const Outcome o : out.detections) EXPECT_EQ(o, Outcome::kRejectedNonFinite);
  f.stamp_s = NAN;
  EXPECT_EQ(est.add_detections(f).frame, Outcome::kRejectedNonFinite);
  EXPECT_EQ(est.counters().rejected_non_finite, 9u);
  EXPECT_TRUE(est.state().allFinite());
  EXPECT_TRUE(est.covariance().allFinite());
  EXPECT_TRUE(est.snapshot().tracks.empty());
}

TEST(RelativeEstimator, GivenOneSampleFarInTheFutureThenItIsRefusedAndLaterSamplesStillApply) {
  EstimatorParams params = test_params();
  params.max_time_jump_s = 5.0;
  params.reinit_after_rejections = 3;
  RelativeEstimator est(params);
  ASSERT_EQ(est.add_odometry({10.0, Vec3::Zero(), Quat::Identity()}), Outcome::kApplied);
  // GIVEN one sample stamped an hour ahead (a bad clock)
  EXPECT_EQ(est.add_odometry({3610.0, Vec3::Zero(), Quat::Identity()}), Outcome::kRejectedTimeJump);
  // THEN the filter stays put and the next normal samples apply
  EXPECT_DOUBLE_EQ(*est.time_s(), 10.0);
  EXPECT_EQ(est.add_odometry({10.02, Vec3::Zero(), Quat::Identity()}), Outcome::kApplied);
  EXPECT_EQ(est.counters().rejected_time_jump, 1u);
  // AND a jump confirmed by reinit_after_rejections samples in a row is taken as real.
  EXPECT_EQ(est.add_odometry({100.0, Vec3::Zero(), Quat::Identity()}), Outcome::kRejectedTimeJump);
  EXPECT_EQ(est.add_odometry({100.02, Vec3::Zero(), Quat::Identity()}), Outcome::kRejectedTimeJump);
  EXPECT_EQ(est.add_odometry({100.04, Vec3::Zero(), Quat::Identity()}), Outcome::kApplied);
  EXPECT_DOUBLE_EQ(*est.time_s(), 100.04);
}

TEST(RelativeEstimator, GivenNoMeasurementsThenOneLongPredictionEqualsManyShortOnesBecauseTheDiscretisationIsExact) {
  EstimatorParams params = test_params();
  params.drop_after_s = 100.0;
  RelativeEstimator a(params);
  a.add_odometry({0.0, Vec3(0.2, 0.0, 0.0), Quat::Identity()});
  a.add_command({0.0, Vec3(1.0, 0.5, 0.0)});
  DetectionFrame f;
  f.stamp_s = 0.01;
  TagDetection d;
  d.drone = "drone2";
  d.centre_px = Eigen::Vector2d(300.0, 170.0);
  d.distance_m = 4.0;
  f.detections.push_back(d);
  ASSERT_EQ(a.add_detections(f).detections[0], Outcome::kApplied);
  RelativeEstimator b = a;
  // WHEN one copy predicts 0.4 s in one step and the other in 40 steps (command still fresh)
  ASSERT_EQ(a.advance_to(0.41), Outcome::kApplied);
  for (int i = 1; i <= 40; ++i) ASSERT_EQ(b.advance_to(0.01 + 0.01 * i), Outcome::kApplied);
  // THEN mean and covariance agree to rounding
  EXPECT_LT((a.state() - b.state()).norm(), 1e-12);
  EXPECT_LT((a.covariance() - b.covariance()).norm(), 1e-12 * a.covariance().norm());
}

TEST(RelativeEstimator, GivenSamplesOlderThanTheLagLimitThenTheyAreRejectedAsStale) {
  EstimatorParams params = test_params();
  params.max_sample_lag_s = 0.1;
  RelativeEstimator est(params);
  ASSERT_EQ(est.add_odometry({1.0, Vec3::Zero(), Quat::Identity()}), Outcome::kApplied);
  EXPECT_EQ(est.add_odometry({0.95, Vec3::Zero(), Quat::Identity()}), Outcome::kApplied);  // within the lag
  EXPECT_EQ(est.add_odometry({0.8, Vec3::Zero(), Quat::Identity()}), Outcome::kRejectedStale);
  DetectionFrame f;
  f.stamp_s = 0.5;
  EXPECT_EQ(est.add_detections(f).frame, Outcome::kRejectedStale);
  EXPECT_EQ(est.counters().rejected_stale, 2u);
  EXPECT_DOUBLE_EQ(*est.time_s(), 1.0);
}

TEST(RelativeEstimator, GivenDetectionsOfItselfOrUnmappedTagsOrBeforeAnyAttitudeThenTheyAreNotUsed) {
  RelativeEstimator est(test_params());
  DetectionFrame f;
  f.stamp_s = 0.0;
  TagDetection d;
  d.centre_px = Eigen::Vector2d(320, 180);
  d.distance_m = 3.0;
  d.drone = "drone2";
  f.detections.push_back(d);  // no attitude yet
  d.drone = "drone1";
  f.detections.push_back(d);  // itself (a mirror?)
  d.drone = "";
  f.detections.push_back(d);  // unmapped tag
  const FrameOutcome out = est.add_detections(f);
  EXPECT_EQ(out.detections[0], Outcome::kNoAttitude);
  EXPECT_EQ(out.detections[1], Outcome::kIgnored);
  EXPECT_EQ(out.detections[2], Outcome::kIgnored);
  EXPECT_TRUE(est.snapshot().tracks.empty());
}

TEST(RelativeEstimator, GivenMoreDronesThanTheTrackLimitThenExtraBirthsAreRefusedAndCounted) {
  EstimatorParams params = test_params();
  params.max_tracks = 2;
  RelativeEstimator est(params);
  est.add_odometry({0.0, Vec3::Zero(), Quat::Identity()});
  DetectionFrame f;
  f.stamp_s = 0.01;
  for (int i = 2; i <= 4; ++i) {
    TagDetection d;
    d.drone = "drone" + std::to_string(i);
    d.centre_px = Eigen::Vector2d(100.0 * i, 180);
    d.distance_m = 2.0 + i;
    f.detections.push_back(d);
  }
  const FrameOutcome out = est.add_detections(f);
  EXPECT_EQ(out.detections[2], Outcome::kRefusedTrackLimit);
  EXPECT_EQ(est.snapshot().tracks.size(), 2u);
  EXPECT_EQ(est.counters().refused_track_limit, 1u);
  EXPECT_EQ(est.state().size(), 3 + 12);
}

TEST(RelativeEstimator, GivenACommandThenTheOwnVelocityConvergesToItWithTheModelsTimeConstant) {
  EstimatorParams params = test_params();
  params.velocity_gain_per_s = 2.0;
  RelativeEstimator est(params);
  est.add_odometry({0.0, Vec3::Zero(), Quat::Identity()});
  est.add_command({0.0, Vec3(1.0, 0.0, 0.0)});
  est.advance_to(0.5);
  // v(t) = 1 - exp(-k t): no measurement, pure prediction.
  EXPECT_NEAR(est.snapshot().v_own_world_mps.x(), 1.0 - std::exp(-1.0), 1e-12);
  // After the command times out (0.5 s) the model assumes hover: v decays towards 0.
  est.advance_to(1.0);  // command still applied during [0.5, 1.0]? it is 0.5 s old at 0.5 -> yes
  const double v1 = est.snapshot().v_own_world_mps.x();
  EXPECT_NEAR(v1, 1.0 - std::exp(-2.0), 1e-12);
  est.advance_to(1.5);
  EXPECT_NEAR(est.snapshot().v_own_world_mps.x(), v1 * std::exp(-1.0), 1e-12);
}

TEST(EstimatorParams, BadParametersThrowNamingTheField) {
  auto expect_throw_naming = [](EstimatorParams p, const std::string& field) {
    try {
      RelativeEstimator e(std::move(p));
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  EstimatorParams p = test_params();
  p.own_drone = "";
  expect_throw_naming(p, "own_drone");
  p = test_params();
  p.velocity_gain_per_s = 0.0;
  expect_throw_naming(p, "velocity_gain_per_s");
  p = test_params();
  p.drop_after_s = p.coast_after_s;
  expect_throw_naming(p, "drop_after_s");
  p = test_params();
  p.pixel_sigma_px = NAN;
  expect_throw_naming(p, "pixel_sigma_px");
  p = test_params();
  p.camera.fy_px = 0.0;
  expect_throw_naming(p, "camera");
  p = test_params();
  p.max_tracks = 0;
  expect_throw_naming(p, "max_tracks");
}

}  // namespace
}  // namespace orcamesh::estimation
