#pragma once
// sensor_msgs/Image <-> a grey picture (cv::Mat CV_8UC1), the detector's input.
//
// Layout rules (check_image_layout; the mesh validator applies the same function, so every
// image the validator accepts decodes):
//   width, height in [1, bounds.max_width_px / max_height_px];
//   encoding one of mono8, mono16, rgb8, bgr8, rgba8, bgra8;
//   is_bigendian 0 or 1 (only meaningful for mono16: the byte order of each 16-bit pixel);
//   step >= width * bytes per pixel and a multiple of the channel size (2 bytes for mono16:
//   OpenCV cannot wrap a 16-bit row that starts at an odd byte);
//   data.size() == step * height <= bounds.max_bytes.

#include <cstdint>
#include <string_view>

#include <opencv2/core.hpp>

#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/decoded.hpp"
#include "sensor_msgs/msg/Image.h"

namespace orcamesh::wire {

/// Bytes per pixel of a supported encoding; 0 for any other.
int bytes_per_pixel(std::string_view encoding);

/// Why an Image's size, encoding or layout is refused (rules above), or std::nullopt. Never
/// throws. Does not look at the header (the validator checks stamp and frame_id).
Rejection check_image_layout(const sensor_msgs::msg::Image& m, const ImageBounds& bounds = kCameraImageBounds);

/// A mono8 Image of `grey` (CV_8UC1, non-empty; any row stride: rows are packed, step = cols),
/// stamped stamp_s (from_seconds) in frame camera_frame(drone). Throws std::invalid_argument
/// for another type, an empty image or a bad stamp (a sender's bug).
sensor_msgs::msg::Image encode_image(const cv::Mat& grey, double stamp_s, std::string_view drone);
/// The same into `out`, reusing its data buffer (the simulator's per-camera message).
void encode_image(const cv::Mat& grey, double stamp_s, std::string_view drone, sensor_msgs::msg::Image& out);

/// The grey picture of an Image (header not read). Never throws: an image refused by
/// check_image_layout, or one OpenCV fails to convert, gives the reason.
///   mono8: a view of m.data() without a copy (row stride = step): valid while `m` lives and is
///          not modified; never written through.
///   mono16: the high byte of each pixel, rounded (v / 256, as cv_bridge's mono16 -> mono8),
///          with the byte order of is_bigendian; into `storage`.
///   rgb8, bgr8, rgba8, bgra8: cv::cvtColor's grey (ITU-R BT.601 weights); into `storage`.
/// `storage` is reused across calls (no allocation once it has the size).
Decoded<cv::Mat> decode_grey(const sensor_msgs::msg::Image& m, cv::Mat& storage,
                             const ImageBounds& bounds = kCameraImageBounds);

}  // namespace orcamesh::wire
