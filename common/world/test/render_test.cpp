// Camera rendering against the real AprilTag detector: ids, corner accuracy, distance error
// growing with range (from pixels alone), field of view, occlusion and determinism.
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "orcamesh/world/camera.hpp"

namespace orcamesh::world {
namespace {

struct Detection {
  int id;
  double corners[4][2];  // OpenCV pixel convention
  double centre[2];
};

class TagDetector {
 public:
  TagDetector() : family_(tag36h11_create()), detector_(apriltag_detector_create()) {
    apriltag_detector_add_family(detector_, family_);
    detector_->quad_decimate = 1.0f;
    detector_->quad_sigma = 0.0f;
    detector_->nthreads = 1;
    detector_->refine_edges = 1;
  }
  ~TagDetector() {
    apriltag_detector_destroy(detector_);
    tag36h11_destroy(family_);
  }
  std::vector<Detection> detect(const cv::Mat& gray) {
    image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
    zarray_t* found = apriltag_detector_detect(detector_, &im);
    std::vector<Detection> out;
    for (int i = 0; i < zarray_size(found); ++i) {
      apriltag_detection_t* det = nullptr;
      zarray_get(found, i, &det);
      Detection d{};
      d.id = det->id;
      // AprilTag puts the centre of pixel (0,0) at (0.5, 0.5).
      for (int k = 0; k < 4; ++k) {
        d.corners[k][0] = det->p[k][0] - 0.5;
        d.corners[k][1] = det->p[k][1] - 0.5;
      }
      d.centre[0] = det->c[0] - 0.5;
      d.centre[1] = det->c[1] - 0.5;
      out.push_back(d);
    }
    apriltag_detections_destroy(found);
    return out;
  }

 private:
  apriltag_family_t* family_;
  apriltag_detector_t* detector_;
};

// Observer camera at the origin of a drone at (0, 0, 2) facing +x.
CameraPose observer() {
  CameraPose pose;
  pose.R_world_cam = geometry::rotation_body_camera();
  pose.p_world_cam_m = Vec3(0.0, 0.0, 2.0);
  return pose;
}

std::vector<int> all_ids() { return {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}; }

// A target whose front tag (face front) faces the observer with its plane at `range_m`.
RenderTarget facing_target(double range_m, double lateral_m, double yaw_offset_rad, const std::vector<TagSpec>* tags,
                           double tag_size_m = 0.2) {
  RenderTarget t;
  const double half = 0.5 * TagCubeGeometry::cube_edge_m(tag_size_m);
  t.p_world_m = Vec3(range_m + half, lateral_m, 2.0);
  t.q_world_body = geometry::quaternion_from_rpy(0.0, 0.0, M_PI + yaw_offset_rad);
  t.tag_size_m = tag_size_m;
  t.tags = tags;
  return t;
}

double max_corner_error(const Detection& d, const ProjectedTag& p) {
  double worst = 0.0;
  for (const auto& c : d.corners) {
    double best = 1e9;
    for (const auto& e : p.corners_px) best = std::min(best, std::hypot(c[0] - e[0], c[1] - e[1]));
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(Intrinsics, NinetyTwoDegreeHorizontalFovGivesFocalLengthOfHalfWidthOverTan46) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 360, 92.0 * M_PI / 180.0);
  EXPECT_NEAR(k.fx_px, 320.0 / std::tan(46.0 * M_PI / 180.0), 1e-9);
  EXPECT_DOUBLE_EQ(k.fx_px, k.fy_px);
  EXPECT_DOUBLE_EQ(k.cx_px, 319.5);
  EXPECT_DOUBLE_EQ(k.cy_px, 179.5);
}

TEST(TagCells, BadIdIsRefused) {
  EXPECT_THROW(tag36h11_cells(-1), std::invalid_argument);
  EXPECT_THROW(tag36h11_cells(587), std::invalid_argument);
  const std::vector<std::uint8_t> cells = tag36h11_cells(0);
  ASSERT_EQ(cells.size(), 100u);
  // White quiet margin, black border ring.
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(cells[i], 1);
    EXPECT_EQ(cells[90 + i], 1);
  }
  for (int i = 1; i < 9; ++i) {
    EXPECT_EQ(cells[10 + i], 0);
    EXPECT_EQ(cells[80 + i], 0);
  }
}

TEST(Render, TagAtTwoMetresIsDetectedWithRightIdAndCornersWithinHalfPixel) {
  const std::vector<TagSpec> tags = default_tags(1);  // ids 4..7
  Renderer r(CameraParams{}, BodyParams{}, all_ids(), 11);
  TagDetector det;
  std::mt19937_64 rng(3);
  for (double yaw_off : {0.0, 0.35, -0.5}) {
    const RenderTarget t = facing_target(2.0, 0.1, yaw_off, &tags);
    cv::Mat img;
    ASSERT_EQ(r.render(observer(), {t}, rng, img), 1);
    const std::vector<Detection> found = det.detect(img);
    const ProjectedTag expected = r.project_tag(observer(), t.p_world_m, t.q_world_body, Face::front, 0.2);
    ASSERT_TRUE(expected.in_front);
    const Detection* front = nullptr;
    for (const Detection& d : found) {
      if (d.id == 4) front = &d;
      EXPECT_GE(d.id, 4);
      EXPECT_LE(d.id, 7);
    }
    ASSERT_NE(front, nullptr) << "yaw offset " << yaw_off;
    EXPECT_LT(max_corner_error(*front, expected), 0.5) << "yaw offset " << yaw_off;
    EXPECT_LT(std::hypot(front->centre[0] - expected.centre_px[0], front->centre[1] - expected.centre_px[1]), 0.5);
  }
}

TEST(Render, DistanceFromTagSizeErrorGrowsWithRangeFromPixelsAlone) {
  // The paper estimates range from the tag's size in pixels: d = f * s / side_px. Nothing but
  // the rendered pixels (sampling, blur, noise) makes it wrong; the error must grow with range.
  const std::vector<TagSpec> tags = default_tags(1);
  Renderer r(CameraParams{}, BodyParams{}, all_ids(), 5);
  TagDetector det;
  std::mt19937_64 rng(8);
  std::mt19937_64 pose_rng(21);
  std::uniform_real_distribution<double> lateral(-0.3, 0.3);
  std::uniform_real_distribution<double> yaw(-0.15, 0.15);
  const double f = r.intrinsics().fx_px;
  std::vector<double> ranges = {1.5, 3.0, 5.0};
  std::vector<double> rms;
  for (double range : ranges) {
    double sum_sq = 0.0;
    int n = 0;
    for (int k = 0; k < 12; ++k) {
      const RenderTarget t = facing_target(range, lateral(pose_rng), yaw(pose_rng), &tags);
      cv::Mat img;
      r.render(observer(), {t}, rng, img);
      for (const Detection& d : det.detect(img)) {
        if (d.id != 4) continue;
        double side = 0.0;
        for (int c = 0; c < 4; ++c) {
          const int e = (c + 1) % 4;
          side += 0.25 * std::hypot(d.corners[e][0] - d.corners[c][0], d.corners[e][1] - d.corners[c][1]);
        }
        const Vec3 centre_world = t.p_world_m + t.q_world_body * TagCubeGeometry::tag_centre_body(Face::front, 0.2);
        const double truth = (centre_world - observer().p_world_cam_m).norm();
        const double est = f * 0.2 / side;
        sum_sq += (est - truth) * (est - truth);
        ++n;
      }
    }
    ASSERT_GE(n, 10) << "range " << range;
    rms.push_back(std::sqrt(sum_sq / n));
  }
  EXPECT_LT(rms[0], 0.03);
  EXPECT_GT(rms[1], rms[0]);
  EXPECT_GT(rms[2], rms[1]);
  EXPECT_GT(rms[2], 2.0 * rms[0]);
}

TEST(Render, NothingOutsideTheFieldOfViewIsDrawn) {
  const std::vector<TagSpec> tags = default_tags(1);
  Renderer r(CameraParams{}, BodyParams{}, all_ids(), 2);
  cv::Mat empty;
  std::mt19937_64 rng_a(9);
  r.render(observer(), {}, rng_a, empty);
  // Behind the camera, and beside it just beyond the 46 deg half-angle plus its size.
  for (const Vec3& p : {Vec3(-3.0, 0.0, 2.0), Vec3(2.0, 2.0 * std::tan(46.0 * M_PI / 180.0) + 0.6, 2.0),
                        Vec3(2.0, -2.0 * std::tan(46.0 * M_PI / 180.0) - 0.6, 2.0), Vec3(2.0, 0.0, 5.0)}) {
    RenderTarget t = facing_target(2.0, 0.0, 0.0, &tags);
    t.p_world_m = p;
    cv::Mat img;
    std::mt19937_64 rng_b(9);
    EXPECT_EQ(r.render(observer(), {t}, rng_b, img), 0);
    EXPECT_EQ(cv::norm(img, empty, cv::NORM_INF), 0.0) << p.transpose();
  }
  // Just inside the edge of the view: drawn, and only near the edge of the image.
  RenderTarget t = facing_target(2.0, 0.0, 0.0, &tags);
  t.p_world_m = Vec3(2.0, 2.0 * std::tan(46.0 * M_PI / 180.0), 2.0);  // centre on the left border
  cv::Mat img;
  std::mt19937_64 rng_c(9);
  EXPECT_EQ(r.render(observer(), {t}, rng_c, img), 1);
  cv::Mat diff;
  cv::absdiff(img, empty, diff);
  EXPECT_GT(cv::countNonZero(diff), 100);
  EXPECT_EQ(cv::countNonZero(diff(cv::Rect(200, 0, 440, 360))), 0);
}

TEST(Render, NearDroneOccludesFarDroneWhateverTheirOrder) {
  std::vector<TagSpec> near_tags = default_tags(1);  // ids 4..7
  std::vector<TagSpec> far_tags = default_tags(2);   // ids 8..11
  Renderer r(CameraParams{}, BodyParams{}, all_ids(), 4);
  TagDetector det;
  std::mt19937_64 rng(5);
  const RenderTarget near_t = facing_target(2.0, 0.0, 0.0, &near_tags);
  RenderTarget far_t = facing_target(4.0, 0.0, 0.0, &far_tags);
  for (bool far_last : {true, false}) {
    std::vector<RenderTarget> targets = far_last ? std::vector<RenderTarget>{near_t, far_t}
                                                 : std::vector<RenderTarget>{far_t, near_t};
    cv::Mat img;
    r.render(observer(), targets, rng, img);
    std::vector<int> ids;
    for (const Detection& d : det.detect(img)) ids.push_back(d.id);
    EXPECT_NE(std::find(ids.begin(), ids.end(), 4), ids.end());
    EXPECT_EQ(std::find(ids.begin(), ids.end(), 8), ids.end()) << "far tag must be hidden";
  }
  // Moved aside, the far drone is seen too.
  far_t.p_world_m.y() = 1.2;
  cv::Mat img;
  r.render(observer(), {near_t, far_t}, rng, img);
  std::vector<int> ids;
  for (const Detection& d : det.detect(img)) ids.push_back(d.id);
  EXPECT_NE(std::find(ids.begin(), ids.end(), 4), ids.end());
  EXPECT_NE(std::find(ids.begin(), ids.end(), 8), ids.end());
}

TEST(Render, SideFaceTagIsSeenWhenDronesCross) {
  // A drone crossing from left to right in front of the observer (flying towards world -y)
  // turns its right face to the observer.
  const std::vector<TagSpec> tags = default_tags(1);
  Renderer r(CameraParams{}, BodyParams{}, all_ids(), 4);
  TagDetector det;
  std::mt19937_64 rng(6);
  RenderTarget t;
  t.p_world_m = Vec3(2.5, 0.0, 2.0);
  t.q_world_body = geometry::quaternion_from_rpy(0.0, 0.0, -M_PI / 2);  // flying towards -y
  t.tags = &tags;
  cv::Mat img;
  r.render(observer(), {t}, rng, img);
  bool right = false;
  for (const Detection& d : det.detect(img)) right = right || d.id == 4 + static_cast<int>(Face::right);
  EXPECT_TRUE(right);
}

TEST(Render, SameRngSameImageAndNoiseChangesWithTheRng) {
  const std::vector<TagSpec> tags = default_tags(1);
  Renderer r(CameraParams{}, BodyParams{}, all_ids(), 4);
  const RenderTarget t = facing_target(3.0, 0.2, 0.1, &tags);
  cv::Mat a, b, c;
  std::mt19937_64 r1(1), r2(1), r3(2);
  r.render(observer(), {t}, r1, a);
  r.render(observer(), {t}, r2, b);
  r.render(observer(), {t}, r3, c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  EXPECT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(a.cols, 640);
  EXPECT_EQ(a.rows, 360);
}

TEST(Render, MotionBlurSmearsAFastCrossingDrone) {
  const std::vector<TagSpec> tags = default_tags(1);
  CameraParams cam;
  cam.noise_sigma = 0.0;
  cam.exposure_time_s = 0.02;
  Renderer r(cam, BodyParams{}, all_ids(), 4);
  RenderTarget still = facing_target(2.0, 0.0, 0.0, &tags);
  RenderTarget moving = still;
  moving.v_world_mps = Vec3(0.0, 3.0, 0.0);  // 20 ms at 3 m/s and 2 m: ~9 px of smear
  cv::Mat a, b;
  std::mt19937_64 rng(1);
  r.render(observer(), {still}, rng, a);
  r.render(observer(), {moving}, rng, b);
  // Smearing lowers the horizontal gradient energy.
  cv::Mat ga, gb;
  cv::Mat a16, b16;
  a.convertTo(a16, CV_32F);
  b.convertTo(b16, CV_32F);
  cv::Mat dxa = a16(cv::Rect(1, 0, 639, 360)) - a16(cv::Rect(0, 0, 639, 360));
  cv::Mat dxb = b16(cv::Rect(1, 0, 639, 360)) - b16(cv::Rect(0, 0, 639, 360));
  EXPECT_LT(cv::norm(dxb), 0.8 * cv::norm(dxa));
}

}  // namespace
}  // namespace orcamesh::world
