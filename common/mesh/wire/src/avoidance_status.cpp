#include "orcamesh/wire/avoidance_status.hpp"

#include <stdexcept>
#include <string>

#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {
namespace {

namespace C = orcamesh_msgs::msg::AvoidanceStatus_Constants;

constexpr avoidance::Mode kModes[] = {avoidance::Mode::kAvoiding, avoidance::Mode::kHoverNoPreferred,
                                      avoidance::Mode::kHoverNoOdometry, avoidance::Mode::kHoverStaleRelative,
                                      avoidance::Mode::kHoverSolverRefused};

std::uint8_t mode_byte(avoidance::Mode mode, bool has_neighbours) {
  if (mode != avoidance::Mode::kAvoiding) return C::MODE_HOVER_FAILSAFE;
  return has_neighbours ? C::MODE_NORMAL : C::MODE_PASSTHROUGH;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("encode_status: " + what);
}

void set(geometry_msgs::msg::Vector3& out, const geometry::Vec3& v) {
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
}
geometry::Vec3 vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

orcamesh_msgs::msg::AvoidanceStatus encode_status(const avoidance::Decision& d, std::string_view observer) {
  require(is_valid_drone_name(observer), "observer '" + std::string(observer) + "' is not a valid drone name");
  require(d.neighbors.size() <= kMaxNeighbours,
          std::to_string(d.neighbors.size()) + " neighbours, more than " + std::to_string(kMaxNeighbours));
  orcamesh_msgs::msg::AvoidanceStatus st;
  st.header().stamp(from_seconds(d.stamp_s));
  st.header().frame_id(std::string(kWorldFrame));
  st.drone(std::string(observer));
  st.mode(mode_byte(d.mode, !d.neighbors.empty()));
  st.mode_reason(avoidance::to_string(d.mode));
  set(st.v_pref_world(), d.preferred_velocity_mps);
  set(st.v_cmd_world(), d.cmd_velocity_mps);
  st.feasible(d.feasible);
  st.largest_violation_mps(d.largest_violation_mps);
  st.neighbours().reserve(d.neighbors.size());
  for (const avoidance::NeighborStatus& n : d.neighbors) {
    require(n.drone.empty() || is_valid_drone_name(n.drone), "neighbour '" + n.drone + "' is not a valid drone name");
    orcamesh_msgs::msg::NeighbourConstraint c;
    c.other_drone(n.drone);
    c.other_tag_id(-1);
    set(c.u(), n.constraint.u_mps);
    set(c.plane_point(), n.constraint.plane.point_mps);
    set(c.plane_normal(), n.constraint.plane.normal);
    c.active(n.constraint.active);
    c.violation_mps(n.constraint.violation_mps);
    st.neighbours().push_back(std::move(c));
  }
  return st;
}

Decoded<avoidance::Decision> decode_status(const orcamesh_msgs::msg::AvoidanceStatus& m) {
  using D = Decoded<avoidance::Decision>;
  const auto stamp = decode_stamp(m.header().stamp());
  if (!stamp) return D::refused("header.stamp malformed");
  if (m.neighbours().size() > kMaxNeighbours) {
    return D::refused(std::to_string(m.neighbours().size()) + " neighbours, more than " + std::to_string(kMaxNeighbours));
  }
  avoidance::Decision d;
  bool known = false;
  for (avoidance::Mode mode : kModes) {
    if (m.mode_reason() == avoidance::to_string(mode)) {
      d.mode = mode;
      known = true;
    }
  }
  if (!known) return D::refused("mode_reason '" + m.mode_reason().substr(0, kMaxModeReason) + "' names no avoidance mode");
  if (m.mode() != mode_byte(d.mode, !m.neighbours().empty())) {
    return D::refused("mode " + std::to_string(m.mode()) + " does not match mode_reason '" + m.mode_reason() + "'");
  }
  d.stamp_s = *stamp;
  d.preferred_velocity_mps = vec(m.v_pref_world());
  d.cmd_velocity_mps = vec(m.v_cmd_world());
  d.feasible = m.feasible();
  d.largest_violation_mps = m.largest_violation_mps();
  d.neighbors.reserve(m.neighbours().size());
  for (const auto& c : m.neighbours()) {
    avoidance::NeighborStatus n;
    n.drone = c.other_drone();
    n.constraint.u_mps = vec(c.u());
    n.constraint.plane.point_mps = vec(c.plane_point());
    n.constraint.plane.normal = vec(c.plane_normal());
    n.constraint.active = c.active();
    n.constraint.violation_mps = c.violation_mps();
    d.neighbors.push_back(std::move(n));
  }
  return D::ok(std::move(d));
}

}  // namespace orcamesh::wire
