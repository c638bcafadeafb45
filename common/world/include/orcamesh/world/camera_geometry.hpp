#pragma once
// The geometry of the world's cameras and tag cubes, without rendering: what the renderer
// draws with, and what the on-board setup (common/drone) derives its parameters from. Part of
// the scenario library (orcamesh::world_scenario), which links no OpenCV and no AprilTag.

#include "orcamesh/geometry/geometry.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::world {

/// Pinhole intrinsics in OpenCV's pixel convention (the centre of pixel (0,0) is (0,0)).
/// u = fx * x/z + cx, v = fy * y/z + cy for a point (x, y, z) in the camera optical frame.
struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  /// Square pixels, principal point at the image centre ((w-1)/2, (h-1)/2), and
  /// fx = (w/2) / tan(hfov/2).
  static CameraIntrinsics from_hfov(int width_px, int height_px, double hfov_rad);
};

/// Geometry of the tag cube, shared by the renderer and users that need where a tag sits.
struct TagCubeGeometry {
  /// Edge of the cube for a tag of the given black-square size: 10/8 of it.
  static double cube_edge_m(double tag_size_m) { return tag_size_m * 10.0 / 8.0; }
  /// Centre of the tag on `face`, in the body frame (m).
  static Vec3 tag_centre_body(Face face, double tag_size_m);
  /// Outward normal of `face` in the body frame.
  static Vec3 face_normal_body(Face face);
  /// Unit vector along the tag's image columns (left to right as seen from outside).
  static Vec3 face_right_body(Face face);
};

}  // namespace orcamesh::world
