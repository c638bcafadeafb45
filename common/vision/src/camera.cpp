#include "orcamesh/vision/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace orcamesh::vision {
namespace {
void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string("CameraModel.") + field + ": " + what);
}
}  // namespace

void CameraModel::validate() const {
  require(std::isfinite(fx_px) && fx_px > 0.0, "fx_px", "must be finite and > 0");
  require(std::isfinite(fy_px) && fy_px > 0.0, "fy_px", "must be finite and > 0");
  require(width_px >= 1 && width_px <= 16384, "width_px", "must be in [1, 16384]");
  require(height_px >= 1 && height_px <= 16384, "height_px", "must be in [1, 16384]");
  require(std::isfinite(cx_px) && cx_px >= 0.0 && cx_px <= width_px, "cx_px", "must be in [0, width_px]");
  require(std::isfinite(cy_px) && cy_px >= 0.0 && cy_px <= height_px, "cy_px", "must be in [0, height_px]");
}

CameraModel CameraModel::from_horizontal_fov(int width_px, int height_px, double hfov_rad) {
  if (!(std::isfinite(hfov_rad) && hfov_rad > 0.0 && hfov_rad < M_PI)) {
    throw std::invalid_argument("CameraModel.hfov_rad: must be in (0, pi)");
  }
  CameraModel c;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  c.fy_px = c.fx_px;
  // Pixel centres at integers: the image spans [-0.5, width - 0.5], its middle is (width-1)/2.
  c.cx_px = 0.5 * (width_px - 1);
  c.cy_px = 0.5 * (height_px - 1);
  c.validate();
  return c;
}

bool CameraModel::project(const Eigen::Vector3d& p_cam, Eigen::Vector2d& uv_px) const {
  if (!(p_cam.z() > 0.0)) return false;
  uv_px = Eigen::Vector2d(fx_px * p_cam.x() / p_cam.z() + cx_px, fy_px * p_cam.y() / p_cam.z() + cy_px);
  return true;
}

Eigen::Vector3d CameraModel::ray(const Eigen::Vector2d& uv_px) const {
  return Eigen::Vector3d((uv_px.x() - cx_px) / fx_px, (uv_px.y() - cy_px) / fy_px, 1.0);
}

}  // namespace orcamesh::vision
