// Region-of-interest tracking of TagDetector (full_frame_period > 1): windowed searches give
// the full-frame answer, follow moving tags, fall back to a full-frame search when a tag is
// lost, and period 1 is exactly the untracked detector (the bare AprilTag library's output).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/vision/tag_render.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::vision {
namespace {

CameraModel ardrone_camera() { return CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0); }

TagDetectorParams params_with_period(int period) {
  TagDetectorParams p;
  p.camera = ardrone_camera();
  p.full_frame_period = period;
  return p;
}

// An upright square tag of edge `side` px with its top-left black corner at (x, y).
std::array<Eigen::Vector2d, 4> square(double x, double y, double side) {
  return {Eigen::Vector2d(x, y), Eigen::Vector2d(x + side, y), Eigen::Vector2d(x + side, y + side),
          Eigen::Vector2d(x, y + side)};
}

cv::Mat scene(const std::vector<std::pair<int, std::array<Eigen::Vector2d, 4>>>& tags) {
  cv::Mat image(360, 640, CV_8UC1, cv::Scalar(120));
  for (const auto& [id, corners] : tags) render_tag(image, "tag36h11", id, corners);
  return image;
}

const TagDetection* find_id(const DetectionFrame& f, int id) {
  for (const TagDetection& d : f.detections)
    if (d.tag_id == id) return &d;
  return nullptr;
}

double worst_corner_difference(const TagDetection& a, const TagDetection& b) {
  double worst = (a.centre_px - b.centre_px).norm();
  for (int k = 0; k < 4; ++k) worst = std::max(worst, (a.corners_px[k] - b.corners_px[k]).norm());
  return worst;
}

// drone1's forward camera in the paper's head-on encounter (the simulator's renderer with its
// blur and sensor noise), 30 Hz, the pair closing from 8 m at 1.4 m/s.
struct HeadOnFrames {
  std::vector<cv::Mat> frames;
  CameraModel camera;
};

const HeadOnFrames& head_on_frames() {
  static const HeadOnFrames f = [] {
    HeadOnFrames out;
    world::World w(world::head_on_scenario(7));
    const auto& k = w.camera_intrinsics();
    out.camera = {k.fx_px, k.fy_px, k.cx_px, k.cy_px, k.width_px, k.height_px};
    const std::size_t d1 = w.index_of("drone1"), d2 = w.index_of("drone2");
    while (w.time() < 9.0) {
      w.set_command(d1, w.time(), {0.7, 0.0, 0.0});
      w.set_command(d2, w.time(), {-0.7, 0.0, 0.0});
      if (w.step(1.0 / 60.0).camera_ticks > 0) {
        cv::Mat grey;
        w.render_camera(d1, grey);
        out.frames.push_back(grey.clone());
      }
    }
    return out;
  }();
  return f;
}

TagDetectorParams head_on_params(int period, double decimate, bool refine_edges = true) {
  TagDetectorParams p;
  p.camera = head_on_frames().camera;
  p.full_frame_period = period;
  p.decimate = decimate;
  p.refine_edges = refine_edges;
  p.default_tag_size_m = 0.2;
  return p;
}

// Largest corner/centre difference of windowed detections to the full-frame ones on the
// window-searched frames of the head-on sequence, with the ids checked on the way.
struct WindowedVsFull {
  std::vector<double> worst_px;  // one per windowed detection
  int windowed_frames = 0;
  int borderline_frames = 0;  // a tag found by the window search only
  double mean_pixels_searched = 0.0;
};

WindowedVsFull compare_on_head_on(double decimate, bool refine_edges) {
  const HeadOnFrames& f = head_on_frames();
  TagDetector full(head_on_params(1, decimate, refine_edges));
  TagDetector tracked(head_on_params(3, decimate, refine_edges));
  WindowedVsFull out;
  std::set<int> previous_full_ids;
  double stamp = 0.0, pixels = 0.0;
  for (std::size_t i = 0; i < f.frames.size(); ++i) {
    stamp += 1.0 / 30.0;
    const DetectionFrame a = full.detect(f.frames[i], stamp);
    const DetectionFrame b = tracked.detect(f.frames[i], stamp);
    EXPECT_EQ(a.search, SearchMode::kFullFrame);
    std::set<int> ids_a, ids_b;
    for (const auto& d : a.detections) ids_a.insert(d.tag_id);
    for (const auto& d : b.detections) ids_b.insert(d.tag_id);
    EXPECT_EQ(ids_b.size(), b.detections.size()) << "frame " << i << ": an id reported twice";
    if (b.search == SearchMode::kFullFrame) {
      EXPECT_EQ(ids_a, ids_b) << "frame " << i;
      for (const auto& d : b.detections) EXPECT_EQ(worst_corner_difference(*find_id(a, d.tag_id), d), 0.0);
    } else {
      ++out.windowed_frames;
      pixels += static_cast<double>(b.pixels_searched);
      EXPECT_GE(b.windows_searched, 1);
      // A window search cannot see a tag that just entered the view; every other tag the full
      // frame finds, it must find too.
      // A tag at the limit of detection (far, ~12 px) may be decoded by one search and not by
      // the other (the refined corners differ slightly, see below): the window search must
      // keep every tag the full frame finds, and may find such a tag the full frame misses.
      if (std::includes(previous_full_ids.begin(), previous_full_ids.end(), ids_a.begin(), ids_a.end())) {
        EXPECT_TRUE(std::includes(ids_b.begin(), ids_b.end(), ids_a.begin(), ids_a.end())) << "frame " << i;
        if (ids_a != ids_b) ++out.borderline_frames;
      }
      for (const auto& d : b.detections) {
        const TagDetection* ref = find_id(a, d.tag_id);
        if (ref == nullptr) continue;  // found by the window search only, see above
        out.worst_px.push_back(worst_corner_difference(*ref, d));
        EXPECT_NEAR(ref->distance_m, d.distance_m, 5e-3 * ref->distance_m) << "frame " << i;
      }
    }
    previous_full_ids = ids_a;
  }
  if (out.windowed_frames > 0) out.mean_pixels_searched = pixels / out.windowed_frames;
  std::sort(out.worst_px.begin(), out.worst_px.end());
  return out;
}

class WindowedOnHeadOn : public ::testing::TestWithParam<double> {};

TEST_P(WindowedOnHeadOn, GivenRenderedFramesWithoutEdgeRefinementWhenSearchedInWindowsThenCornersEqualTheFullFrames) {
  // AprilTag's quad fit is translation invariant up to its float storage of the corners
  // (seen: 1.7e-5 px).
  const WindowedVsFull r = compare_on_head_on(GetParam(), false);
  ASSERT_GT(r.worst_px.size(), 40u);
  EXPECT_LT(r.worst_px.back(), 1e-3);
  EXPECT_EQ(r.borderline_frames, 0);
  // The drones see each other from ~4.5 m: windowed frames search a small part of the image.
  EXPECT_GT(r.windowed_frames, 50);
  EXPECT_LT(r.mean_pixels_searched, 0.25 * 640.0 * 360.0);
}

TEST_P(WindowedOnHeadOn, GivenRenderedFramesWithEdgeRefinementWhenSearchedInWindowsThenCornersMatchTheFullFrames) {
  // refine_edges samples the image at (int)-truncated positions along each edge's normal; the
  // float rounding above moves a few samples across a pixel boundary, so refined corners of a
  // window search differ from the full frame's by a few hundredths of a pixel (seen: median
  // 0, p90 0.07, max 0.12 px), no more than the full frame's own sensitivity to sub-ulp changes.
  const WindowedVsFull r = compare_on_head_on(GetParam(), true);
  ASSERT_GT(r.worst_px.size(), 40u);
  EXPECT_LT(r.worst_px[r.worst_px.size() / 2], 0.05) << "median";
  EXPECT_LT(r.worst_px.back(), 0.2) << "max";
  const auto within = std::count_if(r.worst_px.begin(), r.worst_px.end(), [](double v) { return v <= 0.05; });
  EXPECT_GE(static_cast<double>(within), 0.5 * static_cast<double>(r.worst_px.size()));
  EXPECT_LE(r.borderline_frames, 2);
}

INSTANTIATE_TEST_SUITE_P(Decimate, WindowedOnHeadOn, ::testing::Values(1.0, 2.0));

TEST(TagTracking, GivenPeriodOneWhenDetectingRenderedFramesThenTheOutputIsExactlyTheBareLibrarysMinusHalfAPixel) {
  const HeadOnFrames& f = head_on_frames();
  TagDetectorParams p = head_on_params(1, 1.0);
  p.min_decision_margin = 0.0;  // keep every detection, as the bare library does
  TagDetector detector(p);
  apriltag_family_t* fam = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, fam, 2);
  td->quad_decimate = 1.0f;
  td->quad_sigma = 0.0f;
  td->nthreads = 1;
  td->refine_edges = true;
  td->decode_sharpening = 0.25;
  int tags = 0;
  for (std::size_t i = 0; i < f.frames.size(); i += 3) {
    const cv::Mat& m = f.frames[i];
    const DetectionFrame out = detector.detect(m, static_cast<double>(i));
    EXPECT_EQ(out.search, SearchMode::kFullFrame);
    EXPECT_EQ(out.pixels_searched, 640 * 360);
    image_u8_t im{m.cols, m.rows, static_cast<int32_t>(m.step[0]), const_cast<uint8_t*>(m.ptr<uint8_t>(0))};
    zarray_t* dets = apriltag_detector_detect(td, &im);
    ASSERT_EQ(out.detections.size(), static_cast<std::size_t>(zarray_size(dets))) << "frame " << i;
    for (int j = 0; j < zarray_size(dets); ++j) {
      apriltag_detection_t* det = nullptr;
      zarray_get(dets, j, &det);
      const TagDetection& d = out.detections[static_cast<std::size_t>(j)];
      EXPECT_EQ(d.tag_id, det->id);
      EXPECT_EQ(d.centre_px.x(), det->c[0] - 0.5);
      EXPECT_EQ(d.centre_px.y(), det->c[1] - 0.5);
      for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(d.corners_px[k].x(), det->p[k][0] - 0.5);
        EXPECT_EQ(d.corners_px[k].y(), det->p[k][1] - 0.5);
      }
      EXPECT_EQ(d.decision_margin, det->decision_margin);
      ++tags;
    }
    apriltag_detections_destroy(dets);
  }
  apriltag_detector_destroy(td);
  tag36h11_destroy(fam);
  EXPECT_GT(tags, 20);
}

TEST(TagTracking, GivenPeriodThreeAndAStillTagThenEveryThirdFrameIsAFullFrameSearch) {
  TagDetector detector(params_with_period(3));
  const cv::Mat image = scene({{5, square(300, 150, 50)}});
  std::vector<SearchMode> modes;
  for (int i = 0; i < 7; ++i) {
    const DetectionFrame f = detector.detect(image, i / 30.0);
    ASSERT_EQ(f.detections.size(), 1u) << "frame " << i;
    modes.push_back(f.search);
  }
  using S = SearchMode;
  EXPECT_EQ(modes, (std::vector<S>{S::kFullFrame, S::kWindows, S::kWindows, S::kFullFrame, S::kWindows,
                                   S::kWindows, S::kFullFrame}));
}

TEST(TagTracking, GivenNoTagInViewThenEveryFrameIsAFullFrameSearch) {
  TagDetector detector(params_with_period(3));
  const cv::Mat image = scene({});
  for (int i = 0; i < 4; ++i) {
    const DetectionFrame f = detector.detect(image, i / 30.0);
    EXPECT_EQ(f.search, SearchMode::kFullFrame);
    EXPECT_EQ(f.windows_searched, 0);
    EXPECT_EQ(f.pixels_searched, 640 * 360);
  }
}

class MovingTag : public ::testing::TestWithParam<bool> {};

TEST_P(MovingTag, GivenATagMovingWithinTheMarginThenTheWindowSearchKeepsItWithFullFrameCorners) {
  // 48 px tag: margin max(0.5 * 48, 24) = 24 px; it moves 14 px right and 8 px down per frame
  // (its one-cell white ring, 6 px, stays inside the window).
  TagDetectorParams p = params_with_period(30);
  p.refine_edges = GetParam();
  TagDetector tracked(p);
  p.full_frame_period = 1;
  TagDetector full(p);
  for (int i = 0; i < 6; ++i) {
    const auto corners = square(200.3 + 14.0 * i, 100.6 + 8.0 * i, 48.0);
    const cv::Mat image = scene({{9, corners}});
    const DetectionFrame b = tracked.detect(image, i / 30.0);
    const DetectionFrame a = full.detect(image, i / 30.0);
    EXPECT_EQ(b.search, i == 0 ? SearchMode::kFullFrame : SearchMode::kWindows) << "frame " << i;
    ASSERT_EQ(b.detections.size(), 1u) << "frame " << i;
    ASSERT_EQ(a.detections.size(), 1u);
    EXPECT_EQ(b.detections[0].tag_id, 9);
    // Within the refinement's rounding (see WindowedOnHeadOn) of the full frame, and as close
    // to the drawn corners (top-left as printed is AprilTag's corner 3).
    EXPECT_LT(worst_corner_difference(a.detections[0], b.detections[0]), 0.2) << "frame " << i;
    EXPECT_LT((b.detections[0].corners_px[3] - corners[0]).norm(), 0.5) << "frame " << i;
    EXPECT_LT((b.detections[0].corners_px[1] - corners[2]).norm(), 0.5) << "frame " << i;
    if (!p.refine_edges) {
      EXPECT_LT(worst_corner_difference(a.detections[0], b.detections[0]), 1e-3);
    }
    if (i > 0) {
      EXPECT_EQ(b.windows_searched, 1);
      EXPECT_LT(b.pixels_searched, 640 * 360 / 10);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RefineEdges, MovingTag, ::testing::Bool());

TEST(TagTracking, GivenATagJumpingOutOfItsWindowThenItIsLostForOneFrameAndFoundByTheFullFrameFallback) {
  TagDetector detector(params_with_period(30));
  const cv::Mat before = scene({{4, square(60, 60, 50)}});
  const cv::Mat after = scene({{4, square(450, 220, 50)}});
  const DetectionFrame f0 = detector.detect(before, 0.0);
  ASSERT_EQ(f0.detections.size(), 1u);
  const DetectionFrame f1 = detector.detect(after, 1 / 30.0);
  EXPECT_EQ(f1.search, SearchMode::kWindows);
  EXPECT_TRUE(f1.detections.empty());
  const DetectionFrame f2 = detector.detect(after, 2 / 30.0);
  EXPECT_EQ(f2.search, SearchMode::kFullFrame);
  ASSERT_EQ(f2.detections.size(), 1u);
  EXPECT_EQ(f2.detections[0].tag_id, 4);
  EXPECT_NEAR(f2.detections[0].corners_px[3].x(), 450.0, 0.5);  // top-left as printed
  EXPECT_NEAR(f2.detections[0].corners_px[3].y(), 220.0, 0.5);
  // Tracked again from there.
  EXPECT_EQ(detector.detect(after, 3 / 30.0).search, SearchMode::kWindows);
}

TEST(TagTracking, GivenOneOfTwoTagsLeavingThenTheOtherIsKeptAndTheNextFrameSearchesTheWholeImage) {
  TagDetector detector(params_with_period(30));
  ASSERT_EQ(detector.detect(scene({{1, square(60, 60, 50)}, {2, square(400, 200, 50)}}), 0.0).detections.size(), 2u);
  const DetectionFrame f1 = detector.detect(scene({{1, square(60, 60, 50)}}), 1 / 30.0);
  EXPECT_EQ(f1.search, SearchMode::kWindows);
  EXPECT_EQ(f1.windows_searched, 2);
  ASSERT_EQ(f1.detections.size(), 1u);
  EXPECT_EQ(f1.detections[0].tag_id, 1);
  EXPECT_EQ(detector.detect(scene({{1, square(60, 60, 50)}}), 2 / 30.0).search, SearchMode::kFullFrame);
}

TEST(TagTracking, GivenTwoTagsWhoseWindowsOverlapThenOneMergedWindowReportsEachTagOnce) {
  // 50 px tags 30 px apart: their 25 px margins overlap.
  TagDetector tracked(params_with_period(30));
  TagDetector full(params_with_period(1));
  const cv::Mat image = scene({{3, square(200, 120, 50)}, {8, square(280, 130, 50)}});
  const DetectionFrame f0 = tracked.detect(image, 0.0);
  ASSERT_EQ(f0.detections.size(), 2u);
  const DetectionFrame a = full.detect(image, 0.0);
  for (int i = 1; i < 4; ++i) {
    const DetectionFrame b = tracked.detect(image, i / 30.0);
    EXPECT_EQ(b.search, SearchMode::kWindows);
    EXPECT_EQ(b.windows_searched, 1);
    ASSERT_EQ(b.detections.size(), 2u);
    EXPECT_EQ(b.detections[0].tag_id, 3);
    EXPECT_EQ(b.detections[1].tag_id, 8);
    for (const auto& d : b.detections) EXPECT_LT(worst_corner_difference(*find_id(a, d.tag_id), d), 0.2);
  }
}

TEST(TagTracking, GivenATagAtTheImageBorderThenItsClippedWindowStillFindsIt) {
  TagDetector tracked(params_with_period(30));
  TagDetector full(params_with_period(1));
  const cv::Mat image = scene({{6, square(580, 300, 50)}});  // white ring ends 3.75 px from the edges
  const DetectionFrame a = full.detect(image, 0.0);
  ASSERT_EQ(a.detections.size(), 1u);
  ASSERT_EQ(tracked.detect(image, 0.0).detections.size(), 1u);
  const DetectionFrame b = tracked.detect(image, 1 / 30.0);
  EXPECT_EQ(b.search, SearchMode::kWindows);
  ASSERT_EQ(b.detections.size(), 1u);
  EXPECT_LT(worst_corner_difference(a.detections[0], b.detections[0]), 0.2);
}

TEST(TagTracking, GivenResetOrABadImageThenTheNextFrameIsAFullFrameSearch) {
  TagDetector detector(params_with_period(30));
  const cv::Mat image = scene({{5, square(300, 150, 50)}});
  detector.detect(image, 0.0);
  EXPECT_EQ(detector.detect(image, 0.1).search, SearchMode::kWindows);
  detector.reset_tracking();
  EXPECT_EQ(detector.detect(image, 0.2).search, SearchMode::kFullFrame);
  EXPECT_EQ(detector.detect(cv::Mat(), 0.3).status, FrameStatus::kBadImage);
  EXPECT_EQ(detector.detect(image, 0.4).search, SearchMode::kFullFrame);
}

TEST(TagTracking, InvalidPeriodOrMarginIsRejectedNamingTheField) {
  auto expect_throw_naming = [](TagDetectorParams p, const std::string& field) {
    try {
      TagDetector d(std::move(p));
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("TagDetectorParams." + field), std::string::npos) << e.what();
    }
  };
  expect_throw_naming(params_with_period(0), "full_frame_period");
  expect_throw_naming(params_with_period(31), "full_frame_period");
  expect_throw_naming(params_with_period(-3), "full_frame_period");
  TagDetectorParams p = params_with_period(3);
  p.roi_margin_fraction = -0.1;
  expect_throw_naming(p, "roi_margin_fraction");
  p = params_with_period(3);
  p.roi_margin_min_px = NAN;
  expect_throw_naming(p, "roi_margin_min_px");
  EXPECT_NO_THROW(TagDetector(params_with_period(1)));
  EXPECT_NO_THROW(TagDetector(params_with_period(30)));
}

}  // namespace
}  // namespace orcamesh::vision
