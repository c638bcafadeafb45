#include "orcamesh/world/camera_geometry.hpp"

#include <cmath>

namespace orcamesh::world {

CameraIntrinsics CameraIntrinsics::from_hfov(int width_px, int height_px, double hfov_rad) {
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  k.fy_px = k.fx_px;
  k.cx_px = 0.5 * (width_px - 1);
  k.cy_px = 0.5 * (height_px - 1);
  return k;
}

Vec3 TagCubeGeometry::face_normal_body(Face face) {
  switch (face) {
    case Face::front: return Vec3(1, 0, 0);
    case Face::left: return Vec3(0, 1, 0);
    case Face::back: return Vec3(-1, 0, 0);
    case Face::right: return Vec3(0, -1, 0);
  }
  return Vec3(1, 0, 0);
}

Vec3 TagCubeGeometry::face_right_body(Face face) {
  // Looking at the face from outside (along -n) with z up, "right" is z x n.
  return Vec3::UnitZ().cross(face_normal_body(face));
}

Vec3 TagCubeGeometry::tag_centre_body(Face face, double tag_size_m) {
  return face_normal_body(face) * (0.5 * cube_edge_m(tag_size_m));
}

}  // namespace orcamesh::world
