#include "orcamesh/geometry/geometry.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::geometry {
namespace {

TEST(Ellipsoid, InvalidSemiAxesAreRefused) {
  EXPECT_THROW((Ellipsoid{0.0, 1.0}.validate()), std::invalid_argument);
  EXPECT_THROW((Ellipsoid{1.0, NAN}.validate()), std::invalid_argument);
  EXPECT_NO_THROW((Ellipsoid{0.3, 0.6}.validate()));
}

TEST(Ellipsoid, MinkowskiSumOfIdenticalEllipsoidsIsExact) {
  const Ellipsoid e{0.4, 0.8};
  const Ellipsoid s = minkowski_bound(e, e);
  EXPECT_DOUBLE_EQ(s.radius_xy_m, 0.8);
  EXPECT_DOUBLE_EQ(s.half_height_m, 1.6);
  // Touching side by side and one above the other: exactly on the bound's surface.
  EXPECT_NEAR(normalized_distance(Vec3(0.8, 0.0, 0.0), s), 1.0, 1e-12);
  EXPECT_NEAR(normalized_distance(Vec3(0.0, 0.0, 1.6), s), 1.0, 1e-12);
}

TEST(Ellipsoid, MinkowskiBoundOfDifferentShapesContainsEveryContactOffset) {
  const Ellipsoid a{0.3, 0.9};
  const Ellipsoid b{0.5, 0.5};
  const Ellipsoid s = minkowski_bound(a, b);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    // The contact offset in direction d is the sum of both support points in d.
    Vec3 d(n(rng), n(rng), n(rng));
    d.normalize();
    const Eigen::Vector3d qa(a.radius_xy_m * a.radius_xy_m, a.radius_xy_m * a.radius_xy_m, a.half_height_m * a.half_height_m);
    const Eigen::Vector3d qb(b.radius_xy_m * b.radius_xy_m, b.radius_xy_m * b.radius_xy_m, b.half_height_m * b.half_height_m);
    const Vec3 support_a = qa.cwiseProduct(d) / std::sqrt(d.dot(qa.cwiseProduct(d)));
    const Vec3 support_b = qb.cwiseProduct(d) / std::sqrt(d.dot(qb.cwiseProduct(d)));
    EXPECT_LE(normalized_distance(support_a + support_b, s), 1.0 + 1e-9);
  }
}

TEST(Frames, CameraForwardIsBodyForwardAndCameraDownIsBodyDown) {
  const Mat3 r = rotation_body_camera();
  EXPECT_TRUE((r * Vec3::UnitZ()).isApprox(Vec3::UnitX()));
  EXPECT_TRUE((r * Vec3::UnitY()).isApprox(-Vec3::UnitZ()));
  EXPECT_TRUE((r * Vec3::UnitX()).isApprox(-Vec3::UnitY()));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

TEST(Frames, YawRoundTripsThroughRpy) {
  for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.9}) {
    EXPECT_NEAR(yaw_of(quaternion_from_rpy(0.1, -0.05, yaw)), yaw, 0.02);
    EXPECT_NEAR(yaw_of(quaternion_from_rpy(0.0, 0.0, yaw)), yaw, 1e-12);
  }
}

}  // namespace
}  // namespace orcamesh::geometry
