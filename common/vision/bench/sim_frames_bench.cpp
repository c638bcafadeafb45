// Per-frame time of the TagDetector core against the bare apriltag_detector_detect() on the
// simulator's own rendered frames (common/world: the paper's head-on pair, drone1's forward
// camera, 640x360, with the renderer's blur and sensor noise), 8 m down to ~1.5 m apart.
//
//   build-*/common/vision/vision_sim_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// On the shared 2-core machine wall and even thread-CPU times of the two loops differ by tens
// of percent from run to run whatever the order. The wrapper's own cost is better read as
// instructions (repeatable):
//   valgrind --tool=callgrind vision_sim_bench --benchmark_filter='BM_TagDetectorCoreSimFrames/1'
//            --benchmark_min_time=0.0001   (one command line)
//   callgrind_annotate --inclusive=yes callgrind.out.* | grep -E 'TagDetector::detect|apriltag_detector_detect'
// (seen: 4,953,374,834 vs 4,953,175,358 over 271 frames: the wrapper adds 0.004 %).
//
// Region-of-interest tracking (TagDetectorParams::full_frame_period, args: decimate, period) on
// the same consecutive frames, each benchmark iteration from a fresh detector so the schedule
// of full-frame and window searches is the same every time:
//   vision_sim_bench --benchmark_filter=BM_TagDetectorTrackingSimFrames --benchmark_repetitions=5
//                    --benchmark_report_aggregates_only=true   (one command line)
// Counters: median/p99/mean CPU ms per frame, median over the window-searched frames, tags_per_frame, windowed_fraction (frames searched in
// windows) and searched_fraction (mean share of the image handed to AprilTag).
#include <algorithm>
#include <vector>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <benchmark/benchmark.h>

#include "frame_timing.hpp"

#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/world/world.hpp"

namespace {

struct SimFrames {
  std::vector<cv::Mat> frames;
  orcamesh::vision::CameraModel camera;
};

const SimFrames& sim_frames() {
  static const SimFrames f = [] {
    SimFrames out;
    orcamesh::world::World world(orcamesh::world::head_on_scenario(7));
    const auto& k = world.camera_intrinsics();
    out.camera = {k.fx_px, k.fy_px, k.cx_px, k.cy_px, k.width_px, k.height_px};
    const std::size_t d1 = world.index_of("drone1"), d2 = world.index_of("drone2");
    while (world.time() < 9.0) {
      world.set_command(d1, world.time(), {0.7, 0.0, 0.0});
      world.set_command(d2, world.time(), {-0.7, 0.0, 0.0});
      const auto report = world.step(1.0 / 60.0);
      if (report.camera_ticks > 0) {
        cv::Mat grey;
        world.render_camera(d1, grey);
        out.frames.push_back(grey.clone());
      }
    }
    return out;
  }();
  return f;
}

void BM_BareApriltagSimFrames(benchmark::State& state) {
  const SimFrames& f = sim_frames();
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
    for (const cv::Mat& m : f.frames) {
      times.time([&] {
        image_u8_t im{m.cols, m.rows, static_cast<int32_t>(m.step[0]), const_cast<uint8_t*>(m.ptr<uint8_t>(0))};
        zarray_t* dets = apriltag_detector_detect(td, &im);
        found += static_cast<std::size_t>(zarray_size(dets));
        apriltag_detections_destroy(dets);
      });
    }
  }
  state.counters["tags_per_frame"] =
      static_cast<double>(found) / static_cast<double>(state.iterations() * f.frames.size());
  times.report(state, f.frames.size());
  apriltag_detector_destroy(td);
  tag36h11_destroy(fam);
}

void BM_TagDetectorCoreSimFrames(benchmark::State& state) {
  const SimFrames& f = sim_frames();
  orcamesh::vision::TagDetectorParams p;
  p.camera = f.camera;
  p.decimate = static_cast<double>(state.range(0));
  p.min_decision_margin = 0.0;  // keep every detection, as the bare loop does
  p.default_tag_size_m = 0.2;
  for (int id = 0; id < 16; ++id) p.tag_to_drone[id] = "drone" + std::to_string(id / 4 + 1);
  orcamesh::vision::TagDetector detector(p);
  std::size_t found = 0;
  double stamp = 0.0;
  orcamesh::vision::bench::FrameTimes times;
  for (auto _ : state) {
    for (const cv::Mat& m : f.frames) {
      times.time([&] {
        const auto out = detector.detect(m, stamp += 1.0 / 30.0);
        found += out.detections.size();
        benchmark::DoNotOptimize(out);
      });
    }
  }
  state.counters["tags_per_frame"] =
      static_cast<double>(found) / static_cast<double>(state.iterations() * f.frames.size());
  times.report(state, f.frames.size());
}

void BM_TagDetectorTrackingSimFrames(benchmark::State& state) {
  const SimFrames& f = sim_frames();
  orcamesh::vision::TagDetectorParams p;
  p.camera = f.camera;
  p.decimate = static_cast<double>(state.range(0));
  p.full_frame_period = static_cast<int>(state.range(1));
  p.default_tag_size_m = 0.2;
  for (int id = 0; id < 16; ++id) p.tag_to_drone[id] = "drone" + std::to_string(id / 4 + 1);
  std::size_t found = 0, windowed = 0;
  double searched = 0.0, total_ms = 0.0;
  std::vector<double> windowed_ms;
  orcamesh::vision::bench::FrameTimes times;
  for (auto _ : state) {
    orcamesh::vision::TagDetector detector(p);
    double stamp = 0.0;
    for (const cv::Mat& m : f.frames) {
      orcamesh::vision::DetectionFrame out;
      const double ms = times.time([&] {
        out = detector.detect(m, stamp += 1.0 / 30.0);
        benchmark::DoNotOptimize(out);
      });
      found += out.detections.size();
      searched += static_cast<double>(out.pixels_searched) / (m.cols * m.rows);
      total_ms += ms;
      if (out.search == orcamesh::vision::SearchMode::kWindows) {
        ++windowed;
        windowed_ms.push_back(ms);
      }
    }
  }
  const double frames = static_cast<double>(state.iterations() * f.frames.size());
  state.counters["tags_per_frame"] = static_cast<double>(found) / frames;
  state.counters["windowed_fraction"] = static_cast<double>(windowed) / frames;
  state.counters["searched_fraction"] = searched / frames;
  state.counters["mean_frame_cpu_ms"] = total_ms / frames;
  if (!windowed_ms.empty()) {
    std::nth_element(windowed_ms.begin(), windowed_ms.begin() + windowed_ms.size() / 2, windowed_ms.end());
    state.counters["median_windowed_frame_cpu_ms"] = windowed_ms[windowed_ms.size() / 2];
  }
  times.report(state, f.frames.size());
}

}  // namespace

BENCHMARK(BM_TagDetectorTrackingSimFrames)
    ->Args({1, 1})
    ->Args({1, 3})
    ->Args({1, 10})
    ->Args({2, 1})
    ->Args({2, 3})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BareApriltagSimFrames)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TagDetectorCoreSimFrames)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
