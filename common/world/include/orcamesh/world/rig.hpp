#pragma once
// A drone's camera rig: one or more cameras mounted on the body, each with its own mounting
// yaw and pitch, field of view, resolution and rate. Every drone of a scenario carries the
// same rig (scenario key `rig:`); without one it carries the paper's single forward camera,
// the `camera:` section's geometry, so a scenario without `rig:` flies as before.
//
// Mount (body frame x forward, y left, z up; camera optical frame z forward, x right, y down):
//   R_body_cam = Rz(yaw) * Ry(-pitch) * geometry::rotation_body_camera()
// yaw turns the optical axis to the left (+90 deg: looking along body +y), pitch up.
// A camera with yaw = pitch = 0 has exactly rotation_body_camera().
//
// The photometric settings (exposure, blur, noise, background, back-lit trials) stay the
// `camera:` section's for every camera of the rig.
//
// YAML (each camera's keys optional except `name`; unset ones take the `camera:` section's):
//   rig:
//     - {name: front}
//     - {name: left, yaw_deg: 90, hfov_deg: 92, width_px: 640, height_px: 360, rate_hz: 30,
//        pitch_deg: 0, position_body_m: [0, 0.16, 0]}

#include <cstddef>
#include <string>
#include <vector>

#include "orcamesh/geometry/geometry.hpp"

namespace YAML {
class Emitter;
}

namespace orcamesh::config {
class Node;
}

namespace orcamesh::world {

using geometry::Vec3;
struct CameraParams;  // scenario.hpp, which includes this header
struct Scenario;

/// Cameras a rig may have (vision::kMaxRigCameras on board: common/drone checks they agree).
inline constexpr std::size_t kMaxRigCameras = 8;

/// One camera of the rig.
struct RigCamera {
  /// Names the camera on the mesh (rt/<drone>/camera/<name>/image): [a-z0-9_], 1-32 chars,
  /// unique in the rig.
  std::string name = "front";
  double yaw_deg = 0.0;    ///< mounting yaw about body z, left positive, [-180, 180]
  double pitch_deg = 0.0;  ///< mounting pitch, up positive, [-60, 60]
  int width_px = 640;      ///< [16, 4096]
  int height_px = 360;     ///< [16, 4096]
  double hfov_deg = 92.0;  ///< horizontal field of view (deg), [10, 170]
  double rate_hz = 30.0;   ///< (0, 1000]
  Vec3 position_body_m{0.16, 0.0, 0.0};  ///< optical centre in the body frame (m), finite

  /// Throws std::invalid_argument naming `field` + "." + the member.
  void validate(const std::string& field) const;
  /// R_body_cam of the mount (above).
  geometry::Mat3 rotation_body_camera() const;
  /// `photometric` with this camera's geometry (size, field of view, rate, position).
  CameraParams params(const CameraParams& photometric) const;
};

/// The forward camera the `camera:` section describes, named "front".
RigCamera forward_camera(const CameraParams& camera);

/// The rig every drone of `s` carries: s.rig, or {forward_camera(s.camera)} when it is empty.
std::vector<RigCamera> rig_of(const Scenario& s);
/// The frame rate of camera 0 of the rig (the camera: section's without a rig:), Hz: the rate
/// the on-board timing (frames missing, decide alone, ORCA's time step) is derived from.
double first_camera_rate_hz(const Scenario& s);

/// Checks a rig (each camera, unique names); throws std::invalid_argument naming "rig[k]...".
void validate_rig(const std::vector<RigCamera>& rig);

/// Reads the `rig:` sequence; unset keys take `defaults`' geometry. Throws config::ConfigError
/// naming the key.
std::vector<RigCamera> rig_from_yaml(const config::Node& node, const CameraParams& defaults);

/// Writes `rig` as the value of a `rig:` key (every field, exact numbers): rig_from_yaml reads
/// it back to an equal rig.
void emit_rig(YAML::Emitter& out, const std::vector<RigCamera>& rig);

}  // namespace orcamesh::world
