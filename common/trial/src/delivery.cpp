#include "orcamesh/trial/delivery.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "orcamesh/config/config.hpp"

namespace orcamesh::trial {

namespace {

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

void check_hop(const Hop& h, const char* name) {
  if (!in(h.latency_s, 0.0, 0.5)) {
    throw std::invalid_argument(std::string("DeliveryParams.") + name + ".latency_s: must be in [0, 0.5]");
  }
  if (!in(h.jitter_s, 0.0, 0.5)) {
    throw std::invalid_argument(std::string("DeliveryParams.") + name + ".jitter_s: must be in [0, 0.5]");
  }
}

Hop hop_from_yaml(const config::Node& parent, const char* key, Hop fallback) {
  const std::optional<config::Node> n = parent.optional_child(key);
  if (!n) return fallback;
  fallback.latency_s = n->number_in("latency_s", fallback.latency_s, 0.0, 0.5);
  fallback.jitter_s = n->number_in("jitter_s", fallback.jitter_s, 0.0, 0.5);
  return fallback;
}

}  // namespace

void DeliveryParams::validate() const {
  check_hop(image, "image");
  check_hop(detections, "detections");
  check_hop(states, "states");
  check_hop(command, "command");
  check_hop(odometry, "odometry");
  check_hop(preferred, "preferred");
  if (!in(detect_s, 0.0, 0.5)) throw std::invalid_argument("DeliveryParams.detect_s: must be in [0, 0.5]");
}

DeliveryParams delivery_params_from_yaml(const config::Node& node) {
  DeliveryParams d;
  d.image = hop_from_yaml(node, "image", d.image);
  d.detections = hop_from_yaml(node, "detections", d.detections);
  d.states = hop_from_yaml(node, "states", d.states);
  d.command = hop_from_yaml(node, "command", d.command);
  d.odometry = hop_from_yaml(node, "odometry", d.odometry);
  d.preferred = hop_from_yaml(node, "preferred", d.preferred);
  d.detect_s = node.number_in("detect_s", d.detect_s, 0.0, 0.5);
  return d;
}

Delivery::Delivery(DeliveryParams params, std::uint64_t seed) : params_((params.validate(), params)), rng_(seed) {}

double Delivery::delay(const Hop& hop) {
  if (hop.jitter_s <= 0.0) return hop.latency_s;
  return hop.latency_s + std::uniform_real_distribution<double>(0.0, hop.jitter_s)(rng_);
}

}  // namespace orcamesh::trial
