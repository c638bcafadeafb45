#pragma once
// The forward camera: a pinhole model and a renderer that draws the other drones, with their
// real tag36h11 AprilTags, into an 8-bit grey image.
//
// Rendering model (per frame):
//  1. Background: one grey level per image row from the elevation of that row's central ray
//     (lighter above the horizon, darker floor below, a gentle linear ramp so that it is no
//     work for a detector; the camera's roll is ignored here).
//  2. Each other drone in view, far to near (painter's order; drones do not interpenetrate
//     unless they collide): its tag cube (edge = 1.25 * tag size, so that each side face is a
//     tag panel: a white margin of one cell around the 8x8-cell black-bordered tag) on top of
//     a flat rotor frame. Each visible (front-facing) planar face is drawn by per-pixel inverse
//     mapping: the face's plane-to-image homography H = K [R*U | R*V | R*o + t] is inverted, each
//     pixel of the face's projected bounding box is mapped back to face coordinates (u, v) in
//     [0, 1]^2, the tag texture is sampled bilinearly from a box-filtered pyramid level whose
//     texel is about one pixel (antialiasing), and the face's outline is antialiased with the
//     pixel's signed distance to each edge (|grad u| from the homography's Jacobian).
//     Shading: grey = 255 * exposure_gain * albedo * (0.55 + 0.45 * max(0, n . light)).
//  3. Motion blur along the drone's image motion during the exposure, then Gaussian optical
//     blur, both only inside the drawn drones' bounding boxes (the background is smooth).
//  4. Additive Gaussian noise from a pre-drawn table at a random offset per frame
//     (cheap: two saturating SIMD passes), quantised to 8 bits.
// Only pixels whose rays hit a face in front of the camera are touched, so nothing outside
// the field of view appears.

#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "orcamesh/geometry/geometry.hpp"
#include "orcamesh/world/camera_geometry.hpp"  // CameraIntrinsics, TagCubeGeometry
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::world {

using geometry::Mat3;
using geometry::Quat;

/// What the renderer needs of one other drone.
struct RenderTarget {
  Vec3 p_world_m;
  Quat q_world_body;
  Vec3 v_world_mps{0.0, 0.0, 0.0};  ///< for motion blur
  double tag_size_m = 0.2;
  const std::vector<TagSpec>* tags = nullptr;  ///< faces without a tag are plain body colour
};

/// Pose of a camera: optical frame in the world, and the camera's own velocity (motion blur).
struct CameraPose {
  Vec3 p_world_cam_m;
  Mat3 R_world_cam;
  Vec3 v_world_cam_mps{0.0, 0.0, 0.0};
};

/// Corners (image, OpenCV convention) of a tag's black square as the renderer projects it, in
/// the order top-left, top-right, bottom-right, bottom-left as seen looking at the tag face
/// from outside (tag "up" is body +z). Helper for tests and the detector's checks.
struct ProjectedTag {
  bool in_front = false;
  double corners_px[4][2] = {};
  double centre_px[2] = {};
};

/// Draws other drones as a camera sees them. Thread-compatible: one Renderer per thread, or
/// const use from many threads with separate rngs and outputs.
class Renderer {
 public:
  /// Builds the pyramid of every tag id in `tag_ids` (all must be valid tag36h11 ids) and
  /// a noise table drawn from `noise_seed`. Throws std::invalid_argument on bad params.
  Renderer(const CameraParams& camera, const BodyParams& body, const std::vector<int>& tag_ids,
           std::uint64_t noise_seed);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  /// Renders `targets` seen from `pose` into `out` (reallocated to CV_8UC1 height x width if
  /// needed). `rng` draws the frame's noise offset. Returns the number of targets drawn.
  int render(const CameraPose& pose, const std::vector<RenderTarget>& targets, std::mt19937_64& rng,
             cv::Mat& out) const;

  /// Projection of the black square of the tag on `face` of a drone at (p, q), without
  /// drawing. in_front is false when any corner is behind the camera.
  ProjectedTag project_tag(const CameraPose& pose, const Vec3& p_world_m, const Quat& q_world_body,
                           Face face, double tag_size_m) const;

 private:
  struct Impl;
  CameraIntrinsics intrinsics_;
  std::unique_ptr<Impl> impl_;
};

/// Camera pose of a drone from its body pose and the camera mount: the forward camera at
/// camera.position_body_m, or a camera of the rig (its position and mount rotation).
CameraPose camera_pose(const Vec3& p_world_body, const Quat& q_world_body, const Vec3& v_world,
                       const CameraParams& camera);
CameraPose camera_pose(const Vec3& p_world_body, const Quat& q_world_body, const Vec3& v_world,
                       const RigCamera& camera);

/// The tag36h11 code of `id` as a 10x10 cell grid (row-major, top row first; 1 = white,
/// 0 = black), built from libapriltag's code words and bit positions. Throws for a bad id.
std::vector<std::uint8_t> tag36h11_cells(int id);

}  // namespace orcamesh::world
