#include "orcamesh/vision/camera.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::vision {
namespace {

TEST(CameraModel, HorizontalFovOf92DegreesGivesTheArDroneFocalLength) {
  const CameraModel c = CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0);
  EXPECT_NEAR(c.fx_px, 320.0 / std::tan(46.0 * M_PI / 180.0), 1e-9);
  EXPECT_DOUBLE_EQ(c.fx_px, c.fy_px);
  EXPECT_DOUBLE_EQ(c.cx_px, 319.5);
  EXPECT_DOUBLE_EQ(c.cy_px, 179.5);
}

TEST(CameraModel, ProjectionAndRayAreInverse) {
  const CameraModel c{400.0, 410.0, 320.0, 180.0, 640, 360};
  const Eigen::Vector3d p(0.3, -0.2, 2.5);
  Eigen::Vector2d uv;
  ASSERT_TRUE(c.project(p, uv));
  EXPECT_NEAR(uv.x(), 400.0 * 0.3 / 2.5 + 320.0, 1e-12);
  EXPECT_NEAR(uv.y(), 410.0 * -0.2 / 2.5 + 180.0, 1e-12);
  const Eigen::Vector3d r = c.ray(uv);
  EXPECT_NEAR((r * 2.5 - p).norm(), 0.0, 1e-12);
}

TEST(CameraModel, PointBehindTheCameraIsNotProjected) {
  const CameraModel c{400.0, 400.0, 320.0, 180.0, 640, 360};
  Eigen::Vector2d uv(7.0, 7.0);
  EXPECT_FALSE(c.project(Eigen::Vector3d(0.0, 0.0, -1.0), uv));
  EXPECT_FALSE(c.project(Eigen::Vector3d(0.0, 0.0, 0.0), uv));
  EXPECT_EQ(uv, Eigen::Vector2d(7.0, 7.0));
}

TEST(CameraModel, InvalidIntrinsicsThrowNamingTheField) {
  CameraModel c{400.0, 400.0, 320.0, 180.0, 640, 360};
  EXPECT_NO_THROW(c.validate());
  c.fx_px = NAN;
  try {
    c.validate();
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fx_px"), std::string::npos);
  }
  c = {400.0, 400.0, 320.0, 180.0, 0, 360};
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {400.0, 400.0, 700.0, 180.0, 640, 360};
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_THROW(CameraModel::from_horizontal_fov(640, 360, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::vision
