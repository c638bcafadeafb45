#include "orcamesh/wire/relative_states.hpp"

#include <algorithm>
#include <stdexcept>

#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {
namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("encode_relative_states: " + what);
}

bool other_ok(const std::string& other, std::string_view observer) {
  return other.empty() || (is_valid_drone_name(other) && other != observer);
}

void set(geometry_msgs::msg::Vector3& out, const geometry::Vec3& v) {
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
}
geometry::Vec3 vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

orcamesh_msgs::msg::RelativeStates header(double stamp_s, std::string_view observer, std::size_t n,
                                          std::uint32_t blind_cameras) {
  require(is_valid_drone_name(observer), "observer '" + std::string(observer) + "' is not a valid drone name");
  require(n <= kMaxStates, std::to_string(n) + " tracks, more than " + std::to_string(kMaxStates));
  require(blind_cameras_ok(blind_cameras), "blind_cameras names a camera above the rig's at most 8");
  orcamesh_msgs::msg::RelativeStates m;
  m.header().stamp(from_seconds(stamp_s));
  m.header().frame_id(std::string(kWorldFrame));
  m.drone(std::string(observer));
  m.states().reserve(n);
  m.blind_cameras(blind_cameras);
  return m;
}

orcamesh_msgs::msg::RelativeState state(const std::string& drone, std::string_view observer, const geometry::Vec3& p,
                                        const geometry::Vec3& v, const Mat6& cov) {
  require(other_ok(drone, observer), "track drone '" + drone + "' is neither empty nor a valid name other than the observer");
  orcamesh_msgs::msg::RelativeState r;
  r.other_drone(drone);
  r.other_tag_id(-1);
  set(r.p_rel_world(), p);
  set(r.v_rel_world(), v);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) r.covariance()[static_cast<std::size_t>(6 * i + j)] = cov(i, j);
  return r;
}

Mat6 covariance(const orcamesh_msgs::msg::RelativeState& s) {
  Mat6 c;
  for (int k = 0; k < 36; ++k) c(k / 6, k % 6) = s.covariance()[static_cast<std::size_t>(k)];
  return c;
}

// The checks both decodes share; the stamp on success.
Decoded<double> check(const orcamesh_msgs::msg::RelativeStates& m) {
  const auto stamp = decode_stamp(m.header().stamp());
  if (!stamp) return Decoded<double>::refused("header.stamp malformed");
  if (m.states().size() > kMaxStates) {
    return Decoded<double>::refused(std::to_string(m.states().size()) + " states, more than " + std::to_string(kMaxStates));
  }
  if (!blind_cameras_ok(m.blind_cameras())) {
    return Decoded<double>::refused("blind_cameras names a camera above the rig's at most 8");
  }
  for (std::size_t i = 0; i < m.states().size(); ++i) {
    if (!other_ok(m.states()[i].other_drone(), m.drone())) {
      return Decoded<double>::refused("states[" + std::to_string(i) +
                                      "]: other_drone is neither empty nor a valid drone name other than the observer");
    }
  }
  return Decoded<double>::ok(*stamp);
}

}  // namespace

orcamesh_msgs::msg::RelativeStates encode_relative_states(const estimation::Snapshot& s, std::string_view observer,
                                                          const std::map<std::string, int>& tag_of) {
  orcamesh_msgs::msg::RelativeStates m = header(s.stamp_s, observer, s.tracks.size(), s.blind_cameras);
  for (const estimation::RelativeState& t : s.tracks) {
    orcamesh_msgs::msg::RelativeState r = state(t.drone, observer, t.p_rel_world_m, t.v_rel_world_mps, t.covariance);
    if (const auto it = tag_of.find(t.drone); it != tag_of.end()) r.other_tag_id(it->second);
    r.tracked(t.status == estimation::TrackStatus::kTracked);
    r.age_s(t.age_s);
    r.track_duration_s(std::max(0.0, s.stamp_s - t.born_s));
    m.states().push_back(std::move(r));
  }
  return m;
}

orcamesh_msgs::msg::RelativeStates encode_relative_states(const avoidance::RelativeStates& s, std::string_view observer) {
  orcamesh_msgs::msg::RelativeStates m = header(s.stamp_s, observer, s.tracks.size(), s.blind_cameras);
  for (const avoidance::RelativeTrack& t : s.tracks) {
    orcamesh_msgs::msg::RelativeState r = state(t.drone, observer, t.p_rel_world_m, t.v_rel_world_mps, t.covariance);
    r.tracked(!t.coasting);
    r.age_s(t.age_s);
    r.track_duration_s(0.0);
    m.states().push_back(std::move(r));
  }
  return m;
}

Decoded<avoidance::RelativeStates> decode_relative_states(const orcamesh_msgs::msg::RelativeStates& m) {
  const Decoded<double> stamp = check(m);
  if (!stamp) return Decoded<avoidance::RelativeStates>::refused(stamp.reason());
  avoidance::RelativeStates out;
  out.stamp_s = *stamp;
  out.blind_cameras = m.blind_cameras();
  out.tracks.reserve(m.states().size());
  for (const auto& s : m.states()) {
    avoidance::RelativeTrack t;
    t.drone = s.other_drone();
    t.p_rel_world_m = vec(s.p_rel_world());
    t.v_rel_world_mps = vec(s.v_rel_world());
    t.covariance = covariance(s);
    t.coasting = !s.tracked();
    t.age_s = s.age_s();
    out.tracks.push_back(std::move(t));
  }
  return Decoded<avoidance::RelativeStates>::ok(std::move(out));
}

Decoded<estimation::Snapshot> decode_snapshot(const orcamesh_msgs::msg::RelativeStates& m) {
  const Decoded<double> stamp = check(m);
  if (!stamp) return Decoded<estimation::Snapshot>::refused(stamp.reason());
  estimation::Snapshot out;
  out.stamp_s = *stamp;
  out.blind_cameras = m.blind_cameras();
  out.tracks.reserve(m.states().size());
  for (const auto& s : m.states()) {
    estimation::RelativeState t;
    t.drone = s.other_drone();
    t.p_rel_world_m = vec(s.p_rel_world());
    t.v_rel_world_mps = vec(s.v_rel_world());
    t.covariance = covariance(s);
    t.status = s.tracked() ? estimation::TrackStatus::kTracked : estimation::TrackStatus::kCoasting;
    t.age_s = s.age_s();
    t.born_s = *stamp - s.track_duration_s();
    out.tracks.push_back(std::move(t));
  }
  return Decoded<estimation::Snapshot>::ok(std::move(out));
}

}  // namespace orcamesh::wire
