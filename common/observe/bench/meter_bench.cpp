// Cost of counting one sample in the monitor's DDS callback (TopicMeter::add), and of a
// snapshot for the live view.
#include <benchmark/benchmark.h>

#include "orcamesh/observe/meter.hpp"

namespace {

void BM_TopicMeterAdd(benchmark::State& state) {
  orcamesh::observe::TopicMeter meter;
  double t = 1000.0;
  for (auto _ : state) {
    t += 1.0 / 30.0;
    meter.add(t + 0.001, t + 0.0002, t);
  }
}
BENCHMARK(BM_TopicMeterAdd);

void BM_TopicMeterSnapshot(benchmark::State& state) {
  orcamesh::observe::TopicMeter meter;
  double t = 1000.0;
  for (int i = 0; i < 10000; ++i) {
    t += 1.0 / 30.0;
    meter.add(t + 0.001, t + 0.0002, t);
  }
  for (auto _ : state) benchmark::DoNotOptimize(meter.snapshot(t));
}
BENCHMARK(BM_TopicMeterSnapshot);

}  // namespace
