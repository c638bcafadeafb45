#pragma once
// How the mesh delivers one drone's samples between its processes, as the in-process runner
// models it: each hop (writer -> reader) takes a latency plus a jitter drawn uniformly from
// [0, jitter_s], and the detector takes its own time per frame before it writes. Nothing is
// lost and nothing is reordered within a hop (reliable, in-order topics; the camera's
// best-effort stream loses nothing on one host at these rates).
//
// Defaults: measured on this 2-core machine's mesh (deploy/run-experiment-mesh.sh, 4 trials of
// table1_head_on, two drones on one host, 2026-12-16; the figures are the services' own final
// lines): the simulator writes an image 1.4-1.5 ms after its stamp (camera_write_late, median;
// render + write), the detector takes 1.6-1.7 ms per frame (median_detect_ms), and the command
// takes effect at the vehicle 3.3 ms after the image's stamp (cmd_age, median). That leaves
// about 0.1 ms for each of the three SHM hops in between (detections, states, command).
// Odometry and the pilot's velocity go through the same writer paths as the image's
// (sensor thread; a time-shared pilot): a few tenths of a millisecond.
// Every hop's numbers are configurable (trial options, experiment `delivery:` section).
// Since the vehicle acts on a command a fixed dynamics.actuation_delay_s (10 ms) after its
// stamp, and each node decides on the data's stamps, these delays change nothing in a flight
// as long as image + detect + detections + states + command stays within that budget and no
// hop reorders two inputs of a node; they still order the inputs as the mesh does.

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
  Hop image{0.0012, 0.0004};       ///< sim (stamp: measurement) -> detector takes it
  double detect_s = 0.00165;       ///< detector's own time per frame, [0, 0.5]
  Hop detections{0.0001, 0.0001};  ///< detector -> estimator
  Hop states{0.0001, 0.0001};      ///< estimator -> avoidance
  Hop command{0.0001, 0.0001};     ///< avoidance -> vehicle (sim) and -> estimator
  Hop odometry{0.0003, 0.0003};    ///< sim (stamp: measurement) -> estimator, avoidance
  Hop preferred{0.0005, 0.0005};   ///< pilot (stamp: when written) -> avoidance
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
