#include "orcamesh/node/counters.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace orcamesh::node {

namespace {

bool good_name(std::string_view s) {
  if (s.empty()) return false;
  for (char ch : s) {
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_')) return false;
  }
  return true;
}

std::string number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

}  // namespace

std::optional<double> CountersLine::get(std::string_view key) const {
  for (const auto& [k, v] : fields) {
    if (k == key) return v;
  }
  return std::nullopt;
}

CountersLine& CountersLine::add(std::string key, double value) {
  if (!good_name(key)) throw std::invalid_argument("CountersLine.add: malformed key '" + key + "'");
  if (!std::isfinite(value)) throw std::invalid_argument("CountersLine.add: " + key + " is not finite");
  fields.emplace_back(std::move(key), value);
  return *this;
}

std::string format_counters_line(const CountersLine& line) {
  if (!good_name(line.service)) throw std::invalid_argument("CountersLine.service: malformed '" + line.service + "'");
  if (!good_name(line.drone)) throw std::invalid_argument("CountersLine.drone: malformed '" + line.drone + "'");
  std::string out = "counters " + line.service + " " + line.drone + ":";
  for (const auto& [k, v] : line.fields) out += " " + k + "=" + number(v);
  return out;
}

std::optional<CountersLine> parse_counters_line(std::string_view text) {
  constexpr std::string_view kPrefix = "counters ";
  if (text.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  text.remove_prefix(kPrefix.size());
  CountersLine line;
  const std::size_t space = text.find(' ');
  if (space == std::string_view::npos) return std::nullopt;
  line.service = std::string(text.substr(0, space));
  text.remove_prefix(space + 1);
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  line.drone = std::string(text.substr(0, colon));
  text.remove_prefix(colon + 1);
  if (!good_name(line.service) || !good_name(line.drone)) return std::nullopt;
  while (!text.empty()) {
    if (text.front() != ' ') return std::nullopt;
    text.remove_prefix(1);
    const std::size_t end = std::min(text.find(' '), text.size());
    const std::string_view field = text.substr(0, end);
    text.remove_prefix(end);
    const std::size_t eq = field.find('=');
    if (eq == std::string_view::npos || !good_name(field.substr(0, eq))) return std::nullopt;
    double v = 0.0;
    const std::string_view num = field.substr(eq + 1);
    const auto r = std::from_chars(num.data(), num.data() + num.size(), v);
    if (r.ec != std::errc() || r.ptr != num.data() + num.size() || !std::isfinite(v)) return std::nullopt;
    line.fields.emplace_back(std::string(field.substr(0, eq)), v);
  }
  return line;
}

#define ORCAMESH_FIELD(obj, member) line.add(#member, static_cast<double>((obj).member))

void add_fields(CountersLine& line, const DetectorNodeCounters& c) {
  ORCAMESH_FIELD(c, images_in);
  ORCAMESH_FIELD(c, detected);
  ORCAMESH_FIELD(c, bad_images);
  ORCAMESH_FIELD(c, skipped_stamp_ahead);
  ORCAMESH_FIELD(c, skipped_too_old);
  ORCAMESH_FIELD(c, skipped_out_of_order);
  ORCAMESH_FIELD(c, tracking_resets);
  ORCAMESH_FIELD(c, detections);
  ORCAMESH_FIELD(c, full_frame_searches);
  ORCAMESH_FIELD(c, window_searches);
  ORCAMESH_FIELD(c, camera_info_seen);
  ORCAMESH_FIELD(c, camera_info_mismatches);
}

void add_fields(CountersLine& line, const EstimatorNodeCounters& c) {
  ORCAMESH_FIELD(c, frames_in);
  ORCAMESH_FIELD(c, odometry_in);
  ORCAMESH_FIELD(c, commands_in);
  ORCAMESH_FIELD(c, published_on_frames);
  ORCAMESH_FIELD(c, published_on_odometry);
  ORCAMESH_FIELD(c, withheld);
  ORCAMESH_FIELD(c, odometry_applied_frames_missing);
  ORCAMESH_FIELD(c, dropped_stamp_ahead);
  ORCAMESH_FIELD(c, dropped_stamp_old);
  ORCAMESH_FIELD(c, odometry_lost_episodes);
  ORCAMESH_FIELD(c, detections_lost_episodes);
  ORCAMESH_FIELD(c.core, odometry_applied);
  ORCAMESH_FIELD(c.core, commands_applied);
  ORCAMESH_FIELD(c.core, frames_applied);
  ORCAMESH_FIELD(c.core, detections_applied);
  ORCAMESH_FIELD(c.core, rejected_non_finite);
  ORCAMESH_FIELD(c.core, rejected_stale);
  ORCAMESH_FIELD(c.core, rejected_time_jump);
  ORCAMESH_FIELD(c.core, rejected_gate_detection);
  ORCAMESH_FIELD(c.core, rejected_camera);
  ORCAMESH_FIELD(c.core, no_attitude);
  ORCAMESH_FIELD(c.core, tracks_born);
  ORCAMESH_FIELD(c.core, tracks_dropped);
}

void add_fields(CountersLine& line, const AvoidanceNodeCounters& c) {
  ORCAMESH_FIELD(c, odometry_in);
  ORCAMESH_FIELD(c, preferred_in);
  ORCAMESH_FIELD(c, states_in);
  ORCAMESH_FIELD(c, decisions_on_states);
  ORCAMESH_FIELD(c, decisions_alone);
  ORCAMESH_FIELD(c, decisions_alone_between_states);
  ORCAMESH_FIELD(c, dropped_stamp_ahead);
  ORCAMESH_FIELD(c, dropped_stamp_old);
  ORCAMESH_FIELD(c, dropped_by_core);
  ORCAMESH_FIELD(c, lost_episodes);
  ORCAMESH_FIELD(c.core, updates);
  ORCAMESH_FIELD(c.core, hovers);
  ORCAMESH_FIELD(c.core, infeasible);
  ORCAMESH_FIELD(c.core, keep_right_engagements);
  ORCAMESH_FIELD(c.core, dropped_out_of_order);
}

#undef ORCAMESH_FIELD

}  // namespace orcamesh::node
