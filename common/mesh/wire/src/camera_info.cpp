#include "orcamesh/wire/camera_info.hpp"

#include <stdexcept>
#include <string>

#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {

sensor_msgs::msg::CameraInfo encode_camera_info(const vision::CameraModel& c, double stamp_s, std::string_view drone) {
  c.validate();
  sensor_msgs::msg::CameraInfo info;
  info.header().stamp(from_seconds(stamp_s));
  info.header().frame_id(camera_frame(drone));
  info.height(static_cast<std::uint32_t>(c.height_px));
  info.width(static_cast<std::uint32_t>(c.width_px));
  info.distortion_model("");  // ideal pinhole, d empty
  info.d().clear();
  info.k() = {c.fx_px, 0.0, c.cx_px, 0.0, c.fy_px, c.cy_px, 0.0, 0.0, 1.0};
  info.r() = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.p() = {c.fx_px, 0.0, c.cx_px, 0.0, 0.0, c.fy_px, c.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

Decoded<vision::CameraModel> decode_camera_info(const sensor_msgs::msg::CameraInfo& m) {
  if (m.width() < 1 || m.height() < 1 || m.width() > kCameraImageBounds.max_width_px ||
      m.height() > kCameraImageBounds.max_height_px) {
    return Decoded<vision::CameraModel>::refused("camera size " + std::to_string(m.width()) + "x" +
                                                 std::to_string(m.height()) + " outside the camera image bound");
  }
  vision::CameraModel c;
  c.width_px = static_cast<int>(m.width());
  c.height_px = static_cast<int>(m.height());
  c.fx_px = m.k()[0];
  c.fy_px = m.k()[4];
  c.cx_px = m.k()[2];
  c.cy_px = m.k()[5];
  try {
    c.validate();
  } catch (const std::exception& e) {
    return Decoded<vision::CameraModel>::refused(std::string("camera model not valid: ") + e.what());
  }
  return Decoded<vision::CameraModel>::ok(c);
}

}  // namespace orcamesh::wire
