#pragma once
// How the mesh delivers one drone's samples between its processes, as the in-process runner
// models it: each hop (writer -> reader) takes a latency plus a jitter drawn uniformly from
// [0, jitter_s], and the detector takes its own time per frame before it writes. Nothing is
// lost and nothing is reordered within a hop (reliable, in-order topics; the camera's
// best-effort stream loses nothing on one host at these rates).
//
// Defaults: this 2-core machine's mesh with two drones on one host (README "Scale", and
// tests/pipeline/latency_bench.sh): image stamp -> cmd_velocity written 2.7 ms median, of which
// the detector's own time per 640x360 frame is 1.8 ms (the rest: the sim's render and write,
// and three SHM hops of a few hundred microseconds each); command age when the simulator
// applies it 1.7 ms median. The jitter of each hop is of the order of its latency.
// Every hop's numbers are configurable (trial options, experiment `delivery:` section).

#include <cstdint>
#include <random>

namespace orcamesh::config {
class Node;
}

namespace orcamesh::trial {

struct Hop {
  double latency_s = 0.0;  ///< fixed part, [0, 0.5]
  double jitter_s = 0.0;   ///< uniform extra in [0, jitter_s], [0, 0.5]
};

struct DeliveryParams {
  Hop image{0.0006, 0.0004};       ///< sim (stamp: measurement) -> detector takes it
  double detect_s = 0.0018;        ///< detector's own time per frame, [0, 0.5]
  Hop detections{0.0002, 0.0002};  ///< detector -> estimator
  Hop states{0.0002, 0.0002};      ///< estimator -> avoidance
  Hop command{0.0002, 0.0002};     ///< avoidance -> vehicle (sim) and -> estimator
  Hop odometry{0.0003, 0.0002};    ///< sim (stamp: measurement) -> estimator, avoidance
  Hop preferred{0.0003, 0.0003};   ///< pilot (stamp: when written) -> avoidance
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Reads a `delivery:` section: keys image, detections, states, command, odometry, preferred
/// (each a map {latency_s, jitter_s}) and detect_s; every key optional. Throws
/// config::ConfigError naming the key.
DeliveryParams delivery_params_from_yaml(const config::Node& node);

/// Seeded draws of each hop's delay.
class Delivery {
 public:
  Delivery(DeliveryParams params, std::uint64_t seed);
  /// latency + U[0, jitter] of `hop`.
  double delay(const Hop& hop);
  const DeliveryParams& params() const { return params_; }

 private:
  DeliveryParams params_;
  std::mt19937_64 rng_;
};

}  // namespace orcamesh::trial
