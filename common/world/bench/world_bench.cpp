// Render cost per 640x360 frame and world step cost, for 2 and 8 drones.
#include <benchmark/benchmark.h>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include "orcamesh/world/pilot.hpp"
#include "orcamesh/world/world.hpp"

namespace {

using orcamesh::world::Scenario;
using orcamesh::world::Vec3;
using orcamesh::world::World;

// Head-on pair with drone2 at `range_m` in front of drone1's camera.
World head_on_at(double range_m) {
  Scenario s = orcamesh::world::head_on_scenario(1);
  s.drones[1].start_position_m = Vec3(-4.0 + range_m, 0.1, 2.05);
  return World(s);
}

void BM_RenderHeadOn(benchmark::State& state) {
  World w = head_on_at(static_cast<double>(state.range(0)) / 10.0);
  w.step(0.1);
  cv::Mat img;
  for (auto _ : state) {
    w.render_camera(0, img);
    benchmark::DoNotOptimize(img.data);
  }
  state.SetLabel("drone2 at " + std::to_string(static_cast<double>(state.range(0)) / 10.0).substr(0, 3) + " m");
}
BENCHMARK(BM_RenderHeadOn)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

// 8 drones on a 3 m circle: drone1 sees the others spread across its view.
void BM_RenderCircle8(benchmark::State& state) {
  World w(orcamesh::world::circle_scenario(8, 3.0, 1));
  w.step(0.1);
  cv::Mat img;
  for (auto _ : state) {
    w.render_camera(0, img);
    benchmark::DoNotOptimize(img.data);
  }
}
BENCHMARK(BM_RenderCircle8)->Unit(benchmark::kMillisecond);

// One camera period of truth (1/30 s = 20 physics steps, sensors included), N drones flying.
void BM_WorldStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  World w(orcamesh::world::circle_scenario(n, 4.0, 1));
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) w.set_command(i, w.time(), Vec3(0.3, -0.2, 0.0));
    benchmark::DoNotOptimize(w.step(1.0 / 30.0));
  }
  state.SetLabel("1/30 s of simulated time");
}
BENCHMARK(BM_WorldStep)->Arg(2)->Arg(8)->Unit(benchmark::kMicrosecond);

// AprilTag detection on a rendered frame, for comparison with the render cost.
void BM_DetectRendered(benchmark::State& state) {
  World w = head_on_at(2.0);
  w.step(0.1);
  cv::Mat img;
  w.render_camera(0, img);
  apriltag_family_t* fam = tag36h11_create();
  apriltag_detector_t* det = apriltag_detector_create();
  apriltag_detector_add_family(det, fam);
  det->quad_decimate = static_cast<float>(state.range(0));
  det->nthreads = 1;
  image_u8_t im{img.cols, img.rows, static_cast<int32_t>(img.step), img.data};
  for (auto _ : state) {
    zarray_t* found = apriltag_detector_detect(det, &im);
    benchmark::DoNotOptimize(zarray_size(found));
    apriltag_detections_destroy(found);
  }
  apriltag_detector_destroy(det);
  tag36h11_destroy(fam);
  state.SetLabel("quad_decimate " + std::to_string(state.range(0)));
}
BENCHMARK(BM_DetectRendered)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
