// Per-frame time of the TagDetector core against the bare apriltag_detector_detect() on the
// same 640x360 frames (the AR.Drone camera). Frames are synthetic: a smooth, lightly textured
// background (no sensor noise: TOOLCHAIN.md shows noise in flat areas dominates AprilTag's
// cost, which is the same for both) with two tags at 1.5 m to 6 m.
//
//   build-*/common/vision/vision_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cmath>
#include <random>
#include <vector>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <benchmark/benchmark.h>

#include "frame_timing.hpp"
#include <opencv2/imgproc.hpp>

#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/vision/tag_render.hpp"

namespace {

using orcamesh::vision::CameraModel;

CameraModel camera() { return CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0); }

std::vector<cv::Mat> make_frames() {
  const CameraModel cam = camera();
  std::vector<cv::Mat> frames;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> depth(1.5, 6.0), lateral(-0.6, 0.6), level(60.0, 200.0);
  for (int f = 0; f < 16; ++f) {
    cv::Mat img(cam.height_px, cam.width_px, CV_8UC1);
    // Floor/wall-like smooth gradient with a few soft blocks (what a simple renderer draws).
    for (int r = 0; r < img.rows; ++r)
      for (int c = 0; c < img.cols; ++c)
        img.at<uint8_t>(r, c) = static_cast<uint8_t>(90 + 60.0 * r / img.rows + 20.0 * std::sin(c * 0.02 + f));
    for (int b = 0; b < 4; ++b) {
      const int x = static_cast<int>(rng() % 560), y = static_cast<int>(rng() % 300);
      cv::rectangle(img, cv::Rect(x, y, 40 + static_cast<int>(rng() % 60), 20 + static_cast<int>(rng() % 40)),
                    cv::Scalar(level(rng)), cv::FILLED);
    }
    cv::GaussianBlur(img, img, cv::Size(5, 5), 1.0);
    for (int t = 0; t < 2; ++t) {
      const double z = depth(rng);
      const Eigen::Vector3d centre(lateral(rng) * z, 0.3 * lateral(rng) * z, z);
      const double h = 0.5 * 0.15;
      const Eigen::Vector3d off[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
      std::array<Eigen::Vector2d, 4> corners;
      for (int k = 0; k < 4; ++k) cam.project(centre + off[k], corners[k]);
      orcamesh::vision::render_tag(img, "tag36h11", t + 2 * f, corners);
    }
    frames.push_back(img);
  }
  return frames;
}

const std::vector<cv::Mat>& frames() {
  static const std::vector<cv::Mat> f = make_frames();
  return f;
}

void BM_BareApriltag(benchmark::State& state) {
  apriltag_family_t* fam = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, fam, 2);
  td->quad_decimate = static_cast<float>(state.range(0));
  td->quad_sigma = 0.0f;
  td->nthreads = 1;
  td->refine_edges = true;
  td->decode_sharpening = 0.25;
  std::size_t found = 0;
  orcamesh::vision::bench::FrameTimes times;
  for (auto _ : state) {
    for (const cv::Mat& m : frames()) {
      times.time([&] {
        image_u8_t im{m.cols, m.rows, static_cast<int32_t>(m.step[0]), const_cast<uint8_t*>(m.ptr<uint8_t>(0))};
        zarray_t* dets = apriltag_detector_detect(td, &im);
        found += static_cast<std::size_t>(zarray_size(dets));
        apriltag_detections_destroy(dets);
      });
    }
  }
  state.counters["tags_per_frame"] =
      static_cast<double>(found) / static_cast<double>(state.iterations() * frames().size());
  times.report(state, frames().size());
  apriltag_detector_destroy(td);
  tag36h11_destroy(fam);
}

void BM_TagDetectorCore(benchmark::State& state) {
  orcamesh::vision::TagDetectorParams p;
  p.camera = camera();
  p.decimate = static_cast<double>(state.range(0));
  p.min_decision_margin = 0.0;  // keep every detection, as the bare loop does
  for (int id = 0; id < 40; ++id) p.tag_to_drone[id] = "drone" + std::to_string(id / 2 + 2);
  orcamesh::vision::TagDetector detector(p);
  std::size_t found = 0;
  double stamp = 0.0;
  orcamesh::vision::bench::FrameTimes times;
  for (auto _ : state) {
    for (const cv::Mat& m : frames()) {
      times.time([&] {
        const auto out = detector.detect(m, stamp += 1.0 / 30.0);
        found += out.detections.size();
        benchmark::DoNotOptimize(out);
      });
    }
  }
  state.counters["tags_per_frame"] =
      static_cast<double>(found) / static_cast<double>(state.iterations() * frames().size());
  times.report(state, frames().size());
}

}  // namespace

// The face normal of one detected tag (tag_normal_camera, IPPE): what the estimator pays per
// detection with tag_normal_placement on. A tag 1.2 m ahead turned 40 degrees.
void BM_TagNormal(benchmark::State& state) {
  const orcamesh::vision::CameraModel cam =
      orcamesh::vision::CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0);
  const double yaw = 40.0 * M_PI / 180.0, h = 0.1;
  const Eigen::Vector3d centre(0.1, 0.05, 1.2), right(std::cos(yaw), 0.0, std::sin(yaw)), down(0.0, 1.0, 0.0);
  std::array<Eigen::Vector2d, 4> corners;
  const Eigen::Vector3d offsets[4] = {-h * right + h * down, h * right + h * down, h * right - h * down,
                                      -h * right - h * down};
  for (int k = 0; k < 4; ++k) cam.project(centre + offsets[k], corners[k]);
  for (auto _ : state) benchmark::DoNotOptimize(orcamesh::vision::tag_normal_camera(cam, corners));
}

// A frame's contrast (image_contrast): what every detect() pays to judge its camera's health.
// The paper's 640 x 360 frame (arg 0) and a 1280 x 720 one (arg 1), a noisy gradient.
void BM_ImageContrast(benchmark::State& state) {
  const int w = state.range(0) == 0 ? 640 : 1280, h = state.range(0) == 0 ? 360 : 720;
  cv::Mat image(h, w, CV_8UC1);
  cv::randu(image, cv::Scalar(120), cv::Scalar(166));
  for (auto _ : state) benchmark::DoNotOptimize(orcamesh::vision::image_contrast(image));
}

BENCHMARK(BM_BareApriltag)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImageContrast)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TagNormal)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TagDetectorCore)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
