#pragma once
// Geometry and frames shared by every orcamesh core.
//
// Frames (SI units throughout):
//  - world: right-handed, z up (motion capture, simulation).
//  - body:  x forward, y left, z up (a drone's own frame).
//  - camera optical: z forward (along body x), x right (body -y), y down (body -z).
// Quaternions are Eigen::Quaterniond, stored (w, x, y, z); q_a_b rotates b-frame vectors into a.
//
// Relative states everywhere follow one convention: for an observing drone i and another
// drone j, p_rel = p_j - p_i and v_rel = v_j - v_i, in world-aligned axes (z up, the heading
// the drone's own attitude estimate gives).

#include <Eigen/Geometry>

namespace orcamesh::geometry {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// A z-aligned ellipsoid of revolution: the shape the paper gives each quadrotor, elongated
/// along z against flying in another's downwash. Semi-axes radius_xy_m (x and y) and
/// half_height_m (z), both > 0 and finite.
struct Ellipsoid {
  double radius_xy_m = 0.0;
  double half_height_m = 0.0;

  /// Throws std::invalid_argument unless both semi-axes are finite and > 0.
  void validate() const;
  /// Scale that maps this ellipsoid onto a sphere of radius radius_xy_m: z' = z * z_scale().
  double z_scale() const { return radius_xy_m / half_height_m; }
};

/// An ellipsoid that contains the Minkowski sum of a and b (the set of centre offsets at which
/// they touch or overlap). Exact, (ra+rb, ha+hb), when a and b have the same aspect ratio
/// (in particular for identical drones); otherwise the tightest member of the family
/// Q = Qa/l + Qb/(1-l) for the trace-optimal l, which is conservative.
Ellipsoid minkowski_bound(const Ellipsoid& a, const Ellipsoid& b);

/// sqrt((dx^2+dy^2)/r^2 + dz^2/h^2): < 1 inside `e` centred at the origin, 1 on its surface.
double normalized_distance(const Vec3& offset, const Ellipsoid& e);

/// True when ellipsoids centred at p_a and p_b overlap (normalized distance of the offset in
/// their Minkowski bound below 1).
bool overlaps(const Vec3& p_a, const Ellipsoid& a, const Vec3& p_b, const Ellipsoid& b);

/// Rotation taking camera-optical vectors into the body frame (fixed forward camera).
Mat3 rotation_body_camera();

/// Yaw (rad, about world z) of a body orientation q_world_body.
double yaw_of(const Quat& q_world_body);

/// q_world_body from roll, pitch, yaw (rad; z-y-x intrinsic, the aerospace convention).
Quat quaternion_from_rpy(double roll_rad, double pitch_rad, double yaw_rad);

/// True when every component is finite.
bool all_finite(const Vec3& v);

}  // namespace orcamesh::geometry
