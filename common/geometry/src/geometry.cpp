#include "orcamesh/geometry/geometry.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace orcamesh::geometry {

void Ellipsoid::validate() const {
  if (!std::isfinite(radius_xy_m) || radius_xy_m <= 0.0 || !std::isfinite(half_height_m) ||
      half_height_m <= 0.0) {
    throw std::invalid_argument("Ellipsoid: semi-axes must be finite and > 0 (radius_xy_m=" +
                                std::to_string(radius_xy_m) +
                                ", half_height_m=" + std::to_string(half_height_m) + ")");
  }
}

Ellipsoid minkowski_bound(const Ellipsoid& a, const Ellipsoid& b) {
  a.validate();
  b.validate();
  // Same aspect ratio: b is a scaled copy of a, and the sum is exactly the scaled copy with
  // summed semi-axes.
  if (std::abs(a.radius_xy_m * b.half_height_m - b.radius_xy_m * a.half_height_m) <=
      1e-12 * (a.radius_xy_m * b.half_height_m)) {
    return {a.radius_xy_m + b.radius_xy_m, a.half_height_m + b.half_height_m};
  }
  // For shape matrices Qa, Qb (squared semi-axes), Qa/l + Qb/(1-l) contains the Minkowski sum
  // for every l in (0,1); l = sqrt(tr Qa)/(sqrt(tr Qa)+sqrt(tr Qb)) minimises the trace.
  const double ta = std::sqrt(2.0 * a.radius_xy_m * a.radius_xy_m + a.half_height_m * a.half_height_m);
  const double tb = std::sqrt(2.0 * b.radius_xy_m * b.radius_xy_m + b.half_height_m * b.half_height_m);
  const double l = ta / (ta + tb);
  const double r2 = a.radius_xy_m * a.radius_xy_m / l + b.radius_xy_m * b.radius_xy_m / (1.0 - l);
  const double h2 = a.half_height_m * a.half_height_m / l + b.half_height_m * b.half_height_m / (1.0 - l);
  return {std::sqrt(r2), std::sqrt(h2)};
}

double normalized_distance(const Vec3& offset, const Ellipsoid& e) {
  const double qx = offset.x() / e.radius_xy_m;
  const double qy = offset.y() / e.radius_xy_m;
  const double qz = offset.z() / e.half_height_m;
  return std::sqrt(qx * qx + qy * qy + qz * qz);
}

bool overlaps(const Vec3& p_a, const Ellipsoid& a, const Vec3& p_b, const Ellipsoid& b) {
  return normalized_distance(p_b - p_a, minkowski_bound(a, b)) < 1.0;
}

Mat3 rotation_body_camera() {
  Mat3 r;
  // Columns: the camera's x (right), y (down), z (forward) axes in body coordinates.
  r.col(0) = Vec3(0.0, -1.0, 0.0);
  r.col(1) = Vec3(0.0, 0.0, -1.0);
  r.col(2) = Vec3(1.0, 0.0, 0.0);
  return r;
}

double yaw_of(const Quat& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

Quat quaternion_from_rpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll_rad, Vec3::UnitX()));
}

bool all_finite(const Vec3& v) { return v.allFinite(); }

}  // namespace orcamesh::geometry
