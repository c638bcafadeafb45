#pragma once
// Pinhole camera model shared by the detector (pixels -> rays, tag distance) and the
// relative-state estimator (state -> expected pixel).
//
// Pixel convention: OpenCV's. The centre of pixel (col, row) is at (u, v) = (col, row);
// u grows to the right, v downwards. Camera optical frame: z forward, x right, y down.
//
//   u = fx * x / z + cx,   v = fy * y / z + cy          (x, y, z) in the camera frame, z > 0
//
// Lens distortion is NOT modelled: images are assumed rectified (the simulator renders an
// ideal pinhole; for a real camera rectify first or accept the error). Distortion
// coefficients from a camera-info message are ignored by design.

#include <Eigen/Core>

namespace orcamesh::vision {

struct CameraModel {
  double fx_px = 0.0;  ///< focal length along u, pixels, finite > 0
  double fy_px = 0.0;  ///< focal length along v, pixels, finite > 0
  double cx_px = 0.0;  ///< principal point u, pixels, finite, in [0, width]
  double cy_px = 0.0;  ///< principal point v, pixels, finite, in [0, height]
  int width_px = 0;    ///< image width, pixels, in [1, 16384]
  int height_px = 0;   ///< image height, pixels, in [1, 16384]

  /// Throws std::invalid_argument naming the first invalid field.
  void validate() const;

  /// Camera with square pixels, principal point at the image centre and the given full
  /// horizontal field of view (rad, in (0, pi)). The AR.Drone 2.0 front camera: 640x360, ~92 deg.
  static CameraModel from_horizontal_fov(int width_px, int height_px, double hfov_rad);

  /// Projects a camera-frame point; false (output untouched) when z <= 0.
  bool project(const Eigen::Vector3d& p_cam, Eigen::Vector2d& uv_px) const;
  /// Normalised image coordinates (x/z, y/z, 1) of the ray through pixel (u, v).
  Eigen::Vector3d ray(const Eigen::Vector2d& uv_px) const;
};

}  // namespace orcamesh::vision
