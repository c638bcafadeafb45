#pragma once
// sensor_msgs/CameraInfo <-> vision::CameraModel (the pinhole model of the detector and the
// estimator). The wire's convention (idl/sensor_msgs/msg/CameraInfo.idl): k = [fx 0 cx; 0 fy cy;
// 0 0 1], r = identity, p = [fx 0 cx 0; 0 fy cy 0; 0 0 1 0], distortion_model "" with d empty.

#include <string_view>

#include "orcamesh/vision/camera.hpp"
#include "orcamesh/wire/decoded.hpp"
#include "sensor_msgs/msg/CameraInfo.h"

namespace orcamesh::wire {

/// The CameraInfo of `camera` (an ideal pinhole: no distortion) stamped stamp_s in frame
/// camera_frame(drone). Throws std::invalid_argument for an invalid camera
/// (CameraModel::validate) or a bad stamp (a sender's bug).
sensor_msgs::msg::CameraInfo encode_camera_info(const vision::CameraModel& camera, double stamp_s,
                                                std::string_view drone);

/// The pinhole model of a CameraInfo: width, height, fx = k[0], fy = k[4], cx = k[2],
/// cy = k[5]. Distortion, r, p, binning and roi are not read: the vision core assumes
/// rectified images (vision/camera.hpp). Refused (never throws) when the model is invalid
/// (CameraModel::validate) or larger than the camera topic's image bound (bounds.hpp).
Decoded<vision::CameraModel> decode_camera_info(const sensor_msgs::msg::CameraInfo& m);

}  // namespace orcamesh::wire
