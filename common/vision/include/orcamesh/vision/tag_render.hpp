#pragma once
// Drawing AprilTags into grey images (tests, benchmarks, simple renderers).
//
// The tag's bit pattern comes from the AprilTag library's own family tables (codes, bit_x,
// bit_y), laid out as apriltag_to_image() does; the tag is drawn with a perspective warp and
// 4x4 supersampling (box filter), so edges are anti-aliased and corners land at sub-pixel
// positions.

#include <array>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace orcamesh::vision {

/// Cells across the whole tag image of `family` (white outer ring included), and across its
/// black border square (the AprilTag "tag size"). Throws std::invalid_argument for an
/// unknown family.
struct TagLayout {
  int total_width_cells = 0;
  int border_width_cells = 0;
  int code_count = 0;
};
TagLayout tag_layout(const std::string& family);

/// Draws tag `id` of `family` into `image` (CV_8UC1, modified in place). `corners_px` are the
/// corners of the tag's black border square in OpenCV pixels, in the order top-left,
/// top-right, bottom-right, bottom-left of the tag as printed (reading its bits upright).
/// The outer white ring (one cell) is drawn around it. Throws std::invalid_argument for an
/// unknown family, an id out of range or a non-CV_8UC1 image.
void render_tag(cv::Mat& image, const std::string& family, int id, const std::array<Eigen::Vector2d, 4>& corners_px);

}  // namespace orcamesh::vision
