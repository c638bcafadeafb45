#include "orcamesh/vision/tag_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include "orcamesh/vision/tag_render.hpp"

namespace orcamesh::vision {
namespace {

CameraModel ardrone_camera() { return CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0); }

TagDetectorParams default_params() {
  TagDetectorParams p;
  p.camera = ardrone_camera();
  return p;
}

// Corners (top-left, top-right, bottom-right, bottom-left as printed) of an upright tag of edge
// `size_m` whose centre is at `centre_cam` (camera frame) and whose plane is perpendicular to
// the optical axis.
std::array<Eigen::Vector2d, 4> fronto_parallel_corners(const CameraModel& cam, const Eigen::Vector3d& centre_cam,
                                                       double size_m) {
  const double h = 0.5 * size_m;
  const Eigen::Vector3d offsets[4] = {{-h, -h, 0.0}, {h, -h, 0.0}, {h, h, 0.0}, {-h, h, 0.0}};
  std::array<Eigen::Vector2d, 4> out;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector2d uv;
    EXPECT_TRUE(cam.project(centre_cam + offsets[k], uv));
    out[k] = uv;
  }
  return out;
}

cv::Mat grey_background(const CameraModel& cam, uint8_t level = 128) {
  return cv::Mat(cam.height_px, cam.width_px, CV_8UC1, cv::Scalar(level));
}

// Largest distance from each expected corner to the nearest detected corner.
double worst_corner_error(const std::array<Eigen::Vector2d, 4>& expected, const std::array<Eigen::Vector2d, 4>& got) {
  double worst = 0.0;
  for (const auto& e : expected) {
    double best = 1e18;
    for (const auto& g : got) best = std::min(best, (e - g).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(TagDetector, GivenARenderedTagAtKnownPixelsWhenDetectedThenIdCornersAndCentreMatchWithinHalfAPixel) {
  TagDetector detector(default_params());
  cv::Mat image = grey_background(detector.params().camera);
  const std::array<Eigen::Vector2d, 4> corners{
      Eigen::Vector2d(250.3, 120.7), Eigen::Vector2d(330.1, 118.2), Eigen::Vector2d(334.6, 199.9),
      Eigen::Vector2d(247.2, 196.4)};
  render_tag(image, "tag36h11", 7, corners);
  const DetectionFrame frame = detector.detect(image, 12.5);
  EXPECT_EQ(frame.status, FrameStatus::kOk);
  EXPECT_DOUBLE_EQ(frame.stamp_s, 12.5);
  ASSERT_EQ(frame.detections.size(), 1u);
  const TagDetection& d = frame.detections[0];
  EXPECT_EQ(d.tag_id, 7);
  EXPECT_EQ(d.hamming, 0);
  EXPECT_LT(worst_corner_error(corners, d.corners_px), 0.5);
  // AprilTag's documented order: counter-clockwise in the image, starting bottom-left.
  EXPECT_LT((d.corners_px[0] - corners[3]).norm(), 0.5);
  EXPECT_LT((d.corners_px[1] - corners[2]).norm(), 0.5);
  EXPECT_LT((d.corners_px[2] - corners[1]).norm(), 0.5);
  EXPECT_LT((d.corners_px[3] - corners[0]).norm(), 0.5);
  // The projective centre is the intersection of the diagonals.
  const Eigen::Vector2d a = corners[0], b = corners[2], c = corners[1], e = corners[3];
  const Eigen::Matrix2d m = (Eigen::Matrix2d() << b - a, -(e - c)).finished();
  const Eigen::Vector2d t = m.inverse() * (c - a);
  EXPECT_LT((d.centre_px - (a + t.x() * (b - a))).norm(), 0.5);
  EXPECT_GT(d.decision_margin, 20.0);
}

// Detectors share their family's decode table (one per family and error budget, see
// tag_detector.cpp): one going away leaves the others' table intact, and detectors with
// different budgets each decode with their own.
TEST(TagDetector, GivenDetectorsSharingTheDecodeTableWhenOneIsDestroyedThenTheOthersStillDecodeWithTheirOwnBudget) {
  const std::array<Eigen::Vector2d, 4> corners{Eigen::Vector2d(100.0, 100.0), Eigen::Vector2d(180.0, 100.0),
                                               Eigen::Vector2d(180.0, 180.0), Eigen::Vector2d(100.0, 180.0)};
  cv::Mat clean = grey_background(ardrone_camera());
  render_tag(clean, "tag36h11", 5, corners);
  // The same tag with its first data cell (10 x 10 px, inside the one-cell black border) inverted.
  cv::Mat one_bit_off = clean.clone();
  cv::Mat cell = one_bit_off(cv::Rect(110, 110, 10, 10));
  cell = cv::Scalar(255) - cell;

  TagDetectorParams exact = default_params();
  exact.max_hamming = 0;
  TagDetectorParams tolerant = default_params();
  tolerant.max_hamming = 2;
  auto first = std::make_unique<TagDetector>(tolerant);
  TagDetector second(tolerant);
  TagDetector strict(exact);
  ASSERT_EQ(first->detect(one_bit_off, 0.0).detections.size(), 1u);
  first.reset();

  const DetectionFrame corrected = second.detect(one_bit_off, 1.0);
  ASSERT_EQ(corrected.detections.size(), 1u);
  EXPECT_EQ(corrected.detections[0].tag_id, 5);
  EXPECT_EQ(corrected.detections[0].hamming, 1);
  EXPECT_TRUE(strict.detect(one_bit_off, 2.0).detections.empty()) << "a 0-bit budget decoded a flipped bit";
  const DetectionFrame exact_frame = strict.detect(clean, 3.0);
  ASSERT_EQ(exact_frame.detections.size(), 1u);
  EXPECT_EQ(exact_frame.detections[0].hamming, 0);
  TagDetector later(tolerant);  // after a detector went away, a new one still finds the table
  EXPECT_EQ(later.detect(one_bit_off, 4.0).detections.size(), 1u);
}

class TagAtDistance : public ::testing::TestWithParam<double> {};

TEST_P(TagAtDistance, GivenAFrontoParallelTagWhenDetectedThenTheRangeFromItsSizeIsWithinTwoPercent) {
  const double depth_m = GetParam();
  TagDetectorParams p = default_params();
  p.default_tag_size_m = 0.2;
  p.tag_sizes_m = {{3, 0.3}};
  p.tag_to_drone = {{3, "drone2"}};
  TagDetector detector(p);
  // Off-axis, so the along-the-ray part of the model matters.
  const Eigen::Vector3d centre(0.25 * depth_m, -0.1 * depth_m, depth_m);
  cv::Mat image = grey_background(p.camera, 100);
  const auto corners = fronto_parallel_corners(p.camera, centre, 0.3);
  render_tag(image, "tag36h11", 3, corners);
  const DetectionFrame frame = detector.detect(image, 0.0);
  ASSERT_EQ(frame.detections.size(), 1u) << "depth " << depth_m;
  const TagDetection& d = frame.detections[0];
  EXPECT_EQ(d.tag_id, 3);
  EXPECT_EQ(d.drone, "drone2");
  EXPECT_DOUBLE_EQ(d.tag_size_m, 0.3);
  EXPECT_LT(worst_corner_error(corners, d.corners_px), 0.5);
  EXPECT_NEAR(d.distance_m, centre.norm(), 0.02 * centre.norm());
  EXPECT_NEAR(d.edge_px, p.camera.fx_px * 0.3 / depth_m, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Depths, TagAtDistance, ::testing::Values(1.0, 2.0, 3.5, 5.0));

TEST(DistanceModel, TagTurnedAboutItsVerticalAxisKeepsTheUnforeshortenedEdges) {
  const CameraModel cam = ardrone_camera();
  // A tag at depth 3 m turned 40 deg about the camera's y axis: its vertical edges keep
  // (about) their length, its horizontal ones shrink by cos(40 deg).
  const double s = 0.2, z = 3.0, yaw = 40.0 * M_PI / 180.0;
  const Eigen::Vector3d c(0.0, 0.0, z);
  const Eigen::Vector3d ex(std::cos(yaw) * s / 2, 0.0, std::sin(yaw) * s / 2), ey(0.0, s / 2, 0.0);
  std::array<Eigen::Vector2d, 4> corners;
  const Eigen::Vector3d pts[4] = {c - ex - ey, c + ex - ey, c + ex + ey, c - ex + ey};
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(cam.project(pts[k], corners[k]));
  Eigen::Vector2d centre;
  ASSERT_TRUE(cam.project(c, centre));
  const double d = distance_from_tag_size(cam, corners, centre, s);
  // Perspective makes the vertical edges z/(z +- ex_z) as long; their mean is within 0.3 %.
  EXPECT_NEAR(d, z, 0.003 * z);
}

TEST(TagDetector, GivenAnEmptySceneWhenDetectedThenTheFrameIsOkWithNoDetections) {
  TagDetector detector(default_params());
  cv::Mat image = grey_background(detector.params().camera);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int r = 0; r < image.rows; ++r)
    for (int col = 0; col < image.cols; ++col)
      image.at<uint8_t>(r, col) = cv::saturate_cast<uint8_t>(128.0 + noise(rng));
  const DetectionFrame frame = detector.detect(image, 1.0);
  EXPECT_EQ(frame.status, FrameStatus::kOk);
  EXPECT_TRUE(frame.detections.empty());
}

TEST(TagDetector, GivenAWrongImageWhenDetectedThenTheFrameIsMarkedBadAndEmpty) {
  TagDetector detector(default_params());
  EXPECT_EQ(detector.detect(cv::Mat(), 0.0).status, FrameStatus::kBadImage);
  EXPECT_EQ(detector.detect(cv::Mat(360, 640, CV_8UC3, cv::Scalar::all(0)), 0.0).status, FrameStatus::kBadImage);
  EXPECT_EQ(detector.detect(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), 0.0).status, FrameStatus::kBadImage);
}

TEST(TagDetector, GivenARegionOfInterestViewWhenDetectedThenTheStrideIsHonouredWithoutACopy) {
  TagDetectorParams p = default_params();
  cv::Mat big(p.camera.height_px + 40, p.camera.width_px + 64, CV_8UC1, cv::Scalar(90));
  cv::Mat view = big(cv::Rect(32, 20, p.camera.width_px, p.camera.height_px));
  ASSERT_FALSE(view.isContinuous());
  const std::array<Eigen::Vector2d, 4> corners{Eigen::Vector2d(100, 100), Eigen::Vector2d(160, 100),
                                               Eigen::Vector2d(160, 160), Eigen::Vector2d(100, 160)};
  render_tag(view, "tag36h11", 11, corners);
  TagDetector detector(p);
  const DetectionFrame frame = detector.detect(view, 0.0);
  ASSERT_EQ(frame.detections.size(), 1u);
  EXPECT_EQ(frame.detections[0].tag_id, 11);
  EXPECT_LT(worst_corner_error(corners, frame.detections[0].corners_px), 0.5);
}

TEST(TagDetector, GivenTwoTagsWhenOneIsUnmappedAndUnmappedAreDroppedThenOnlyTheMappedOneIsReported) {
  TagDetectorParams p = default_params();
  p.tag_to_drone = {{1, "drone3"}};
  p.drop_unmapped_tags = true;
  TagDetector detector(p);
  cv::Mat image = grey_background(p.camera);
  render_tag(image, "tag36h11", 1,
             {Eigen::Vector2d(50, 50), Eigen::Vector2d(120, 50), Eigen::Vector2d(120, 120), Eigen::Vector2d(50, 120)});
  render_tag(image, "tag36h11", 2,
             {Eigen::Vector2d(300, 50), Eigen::Vector2d(370, 50), Eigen::Vector2d(370, 120), Eigen::Vector2d(300, 120)});
  const DetectionFrame frame = detector.detect(image, 0.0);
  ASSERT_EQ(frame.detections.size(), 1u);
  EXPECT_EQ(frame.detections[0].drone, "drone3");
  EXPECT_EQ(frame.dropped_unmapped, 1);
}

TEST(TagDetector, GivenAnImpossibleMarginThresholdWhenATagIsSeenThenItIsDroppedAndCounted) {
  TagDetectorParams p = default_params();
  p.min_decision_margin = 255.0;
  TagDetector detector(p);
  cv::Mat image = grey_background(p.camera);
  render_tag(image, "tag36h11", 0,
             {Eigen::Vector2d(50, 50), Eigen::Vector2d(120, 50), Eigen::Vector2d(120, 120), Eigen::Vector2d(50, 120)});
  const DetectionFrame frame = detector.detect(image, 0.0);
  EXPECT_TRUE(frame.detections.empty());
  EXPECT_EQ(frame.dropped_low_margin, 1);
}

// The simulator's sky-to-floor background: 165 at the top row to 120 at the bottom.
cv::Mat gradient_background(const CameraModel& cam) {
  cv::Mat image(cam.height_px, cam.width_px, CV_8UC1);
  for (int r = 0; r < image.rows; ++r) image.row(r).setTo(cv::Scalar(165.0 - 45.0 * r / (image.rows - 1)));
  return image;
}

// Veiling glare g (world.cpp's back-lit camera): (1 - g) I + 255 g.
cv::Mat glared(const cv::Mat& image, double g) {
  cv::Mat out;
  image.convertTo(out, CV_8UC1, 1.0 - g, 255.0 * g);
  return out;
}

TEST(ImageContrast, IsTheSpreadBetweenThe1stAnd99thPercentileOfTheGreyLevels) {
  EXPECT_EQ(image_contrast(cv::Mat(100, 100, CV_8UC1, cv::Scalar(77))), 0.0);
  cv::Mat halves(100, 100, CV_8UC1, cv::Scalar(100));
  halves.colRange(50, 100).setTo(cv::Scalar(200));
  EXPECT_EQ(image_contrast(halves), 100.0);
  // Under 1 % of the pixels at 0 and 255 (a hot pixel, a speck) do not count.
  cv::Mat specks = halves.clone();
  for (int k = 0; k < 20; ++k) {
    specks.at<std::uint8_t>(2 * k, 0) = 0;
    specks.at<std::uint8_t>(2 * k, 98) = 255;
  }
  EXPECT_EQ(image_contrast(specks), 100.0);
  // A region of interest with its parent's stride reads its own pixels.
  cv::Mat wide(100, 300, CV_8UC1, cv::Scalar(0));
  wide.colRange(100, 200).setTo(cv::Scalar(40));
  wide.colRange(150, 200).setTo(cv::Scalar(90));
  EXPECT_EQ(image_contrast(wide.colRange(100, 200)), 50.0);
  EXPECT_EQ(image_contrast(cv::Mat()), 0.0);
  EXPECT_EQ(image_contrast(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(9))), 0.0);
}

TEST(TagDetector, GivenABackLitSceneThenItsContrastIsLowAndAFrameWithNoTagIsJudgedBlind) {
  TagDetector detector(default_params());
  const CameraModel& cam = detector.params().camera;
  cv::Mat empty = gradient_background(cam);
  const DetectionFrame lit_empty = detector.detect(empty, 1.0);
  EXPECT_TRUE(lit_empty.detections.empty());
  EXPECT_GT(lit_empty.image_contrast, 40.0) << "the lit background alone";
  EXPECT_FALSE(lit_empty.camera_blind) << "nobody in view, but it could have seen one";

  cv::Mat scene = empty.clone();
  render_tag(scene, "tag36h11", 7, fronto_parallel_corners(cam, Eigen::Vector3d(0.1, 0.0, 1.5), 0.2));
  const DetectionFrame lit = detector.detect(scene, 2.0);
  ASSERT_EQ(lit.detections.size(), 1u);
  EXPECT_FALSE(lit.camera_blind);
  for (double g : {0.85, 0.9, 0.97}) {
    // The contrast is low at every glare; a tag this near (41 px, pure black on white) can still
    // be decoded through the lighter ones, and a frame that holds it is not blind.
    const DetectionFrame backlit = detector.detect(glared(scene, g), 3.0 + g);
    EXPECT_LT(backlit.image_contrast, 20.0) << "glare " << g;
    EXPECT_EQ(backlit.camera_blind, backlit.detections.empty()) << "glare " << g;
  }
  // At 0.97 the tag's black and white are 8 levels apart: nothing is decoded, the frame is blind.
  const DetectionFrame backlit = detector.detect(glared(scene, 0.97), 4.5);
  EXPECT_TRUE(backlit.detections.empty());
  EXPECT_TRUE(backlit.camera_blind);
  EXPECT_TRUE(detector.detect(glared(empty, 0.85), 4.6).camera_blind) << "nobody in view, and it could not see one";
  // The judgement can be turned off.
  TagDetectorParams never = default_params();
  never.blind_contrast_levels = 0.0;
  TagDetector off(never);
  EXPECT_FALSE(off.detect(glared(scene, 0.97), 5.0).camera_blind);
  // A frame with a detection is never blind, however low its contrast.
  TagDetectorParams high = default_params();
  high.blind_contrast_levels = 255.0;
  TagDetector strict(high);
  const DetectionFrame seen = strict.detect(scene, 6.0);
  ASSERT_EQ(seen.detections.size(), 1u);
  EXPECT_FALSE(seen.camera_blind);
  EXPECT_TRUE(strict.detect(empty, 7.0).camera_blind);
}

TEST(TagDetectorParams, BadParametersThrowNamingTheField) {
  auto expect_throw_naming = [](TagDetectorParams p, const std::string& field) {
    try {
      TagDetector d(std::move(p));
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TagDetectorParams p = default_params();
  p.family = "tag99h99";
  expect_throw_naming(p, "family");
  p = default_params();
  p.decimate = 0.5;
  expect_throw_naming(p, "decimate");
  p = default_params();
  p.blind_contrast_levels = -1.0;
  expect_throw_naming(p, "blind_contrast_levels");
  p.blind_contrast_levels = std::nan("");
  expect_throw_naming(p, "blind_contrast_levels");
  p = default_params();
  p.threads = 0;
  expect_throw_naming(p, "threads");
  p = default_params();
  p.quad_sigma = -1.0;
  expect_throw_naming(p, "quad_sigma");
  p = default_params();
  p.min_decision_margin = NAN;
  expect_throw_naming(p, "min_decision_margin");
  p = default_params();
  p.tag_sizes_m = {{4, 0.0}};
  expect_throw_naming(p, "tag_sizes_m[4]");
  p = default_params();
  p.tag_to_drone = {{4, ""}};
  expect_throw_naming(p, "tag_to_drone[4]");
  p = default_params();
  p.camera.fx_px = -1.0;
  expect_throw_naming(p, "camera.fx_px");
  TagDetector ok(default_params());
  CameraModel bad = ardrone_camera();
  bad.width_px = 0;
  EXPECT_THROW(ok.set_camera(bad), std::invalid_argument);
}

TEST(TagRender, UnknownFamilyOrIdOutOfRangeThrows) {
  cv::Mat image(10, 10, CV_8UC1, cv::Scalar(0));
  const std::array<Eigen::Vector2d, 4> c{Eigen::Vector2d(1, 1), Eigen::Vector2d(8, 1), Eigen::Vector2d(8, 8),
                                         Eigen::Vector2d(1, 8)};
  EXPECT_THROW(render_tag(image, "nope", 0, c), std::invalid_argument);
  EXPECT_THROW(render_tag(image, "tag36h11", tag_layout("tag36h11").code_count, c), std::invalid_argument);
  EXPECT_EQ(tag_layout("tag36h11").total_width_cells, 10);
  EXPECT_EQ(tag_layout("tag36h11").border_width_cells, 8);
}

// A tag of edge `size_m` centred at `centre_cam` (camera frame) on a vertical face whose outward
// normal, turned `yaw` about the camera's vertical axis from facing it, is also returned; corners
// in AprilTag's detected order (bottom-left, bottom-right, top-right, top-left of the upright tag).
struct TurnedTag {
  Eigen::Vector3d normal_cam;
  std::array<Eigen::Vector2d, 4> corners_px;  // AprilTag's order
};
TurnedTag turned_tag(const CameraModel& cam, const Eigen::Vector3d& centre_cam, double yaw, double pitch,
                     double size_m) {
  // Facing the camera the normal is -z; turned about the vertical (-y) by yaw, then tilted.
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  const Eigen::Vector3d normal = r * Eigen::Vector3d(0.0, 0.0, -1.0);
  const Eigen::Vector3d right = r * Eigen::Vector3d::UnitX(), down = r * Eigen::Vector3d::UnitY();
  const double h = 0.5 * size_m;
  const Eigen::Vector3d offsets[4] = {-h * right + h * down, h * right + h * down, h * right - h * down,
                                      -h * right - h * down};
  TurnedTag t{normal, {}};
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(cam.project(centre_cam + offsets[k], t.corners_px[k]));
  return t;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

TEST(TagNormal, GivenExactCornersOfTurnedAndTiltedTagsThenTheOutwardNormalIsRecovered) {
  const CameraModel cam = ardrone_camera();
  for (const double yaw_deg : {-70.0, -45.0, -20.0, 0.0, 10.0, 45.0, 70.0}) {
    for (const double pitch_deg : {-15.0, 0.0, 15.0}) {
      const TurnedTag t = turned_tag(cam, Eigen::Vector3d(0.3, -0.1, 1.4), yaw_deg * M_PI / 180.0,
                                     pitch_deg * M_PI / 180.0, 0.2);
      const std::optional<Eigen::Vector3d> n = tag_normal_camera(cam, t.corners_px);
      ASSERT_TRUE(n.has_value()) << yaw_deg << " " << pitch_deg;
      EXPECT_NEAR(n->norm(), 1.0, 1e-12);
      EXPECT_LT(angle_between(*n, t.normal_cam), 1e-6) << yaw_deg << " " << pitch_deg;
    }
  }
}

TEST(TagNormal, GivenNonFiniteOrEdgeOnCornersThenThereIsNoNormal) {
  const CameraModel cam = ardrone_camera();
  TurnedTag t = turned_tag(cam, Eigen::Vector3d(0.0, 0.0, 1.5), 0.3, 0.0, 0.2);
  t.corners_px[2].x() = std::nan("");
  EXPECT_FALSE(tag_normal_camera(cam, t.corners_px).has_value());
  t.corners_px[2].x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(tag_normal_camera(cam, t.corners_px).has_value());
  // Seen 88 degrees off its normal: the square is a sliver, its normal worth nothing.
  const TurnedTag edge_on = turned_tag(cam, Eigen::Vector3d(0.0, 0.0, 1.5), 88.0 * M_PI / 180.0, 0.0, 0.2);
  EXPECT_FALSE(tag_normal_camera(cam, edge_on.corners_px).has_value());
  // Four corners on one point.
  const std::array<Eigen::Vector2d, 4> point{Eigen::Vector2d(300, 200), Eigen::Vector2d(300, 200),
                                             Eigen::Vector2d(300, 200), Eigen::Vector2d(300, 200)};
  EXPECT_FALSE(tag_normal_camera(cam, point).has_value());
}

TEST(TagNormal, GivenArbitraryCornersFromTheWireThenTheAnswerIsNoneOrAFiniteUnitNormal) {
  // Corners cross process boundaries (orcamesh_msgs TagDetection): any finite values may come.
  const CameraModel cam = ardrone_camera();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> exponent(-3.0, 12.0), sign(-1.0, 1.0);
  int normals = 0;
  for (int k = 0; k < 2000; ++k) {
    std::array<Eigen::Vector2d, 4> c;
    for (auto& p : c) {
      p = Eigen::Vector2d(std::copysign(std::pow(10.0, exponent(rng)), sign(rng)),
                          std::copysign(std::pow(10.0, exponent(rng)), sign(rng)));
      if (k % 2 == 0) p = Eigen::Vector2d(320.0 + 100.0 * sign(rng), 180.0 + 100.0 * sign(rng));
    }
    const std::optional<Eigen::Vector3d> n = tag_normal_camera(cam, c);
    if (!n) continue;
    ++normals;
    ASSERT_TRUE(n->allFinite());
    EXPECT_NEAR(n->norm(), 1.0, 1e-9);
  }
  EXPECT_GT(normals, 0) << "some random quadrilaterals are squares in perspective";
}

TEST(TagNormal, GivenARenderedTagTurnedAboutItsVerticalAxisWhenDetectedThenItsNormalIsWithinThreeDegrees) {
  TagDetector detector(default_params());
  const CameraModel& cam = detector.params().camera;
  for (const double yaw_deg : {-50.0, -30.0, 30.0, 50.0}) {
    const TurnedTag t = turned_tag(cam, Eigen::Vector3d(0.1, 0.05, 1.2), yaw_deg * M_PI / 180.0, 0.0, 0.2);
    // render_tag takes the printed order (top-left, top-right, bottom-right, bottom-left).
    cv::Mat image = grey_background(cam);
    render_tag(image, "tag36h11", 5, {t.corners_px[3], t.corners_px[2], t.corners_px[1], t.corners_px[0]});
    const DetectionFrame f = detector.detect(image, 0.0);
    ASSERT_EQ(f.detections.size(), 1u) << yaw_deg;
    const std::optional<Eigen::Vector3d> n = tag_normal_camera(cam, f.detections[0].corners_px);
    ASSERT_TRUE(n.has_value()) << yaw_deg;
    EXPECT_LT(angle_between(*n, t.normal_cam), 3.0 * M_PI / 180.0) << yaw_deg;
    // The mirror solution would be about 2 yaw away.
    EXPECT_GT(angle_between(*n, Eigen::Vector3d(-t.normal_cam.x(), t.normal_cam.y(), t.normal_cam.z())),
              std::abs(yaw_deg) * M_PI / 180.0);
  }
}

}  // namespace
}  // namespace orcamesh::vision
