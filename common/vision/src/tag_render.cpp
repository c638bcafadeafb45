#include "orcamesh/vision/tag_render.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
#include <opencv2/imgproc.hpp>

namespace orcamesh::vision {
namespace {

struct Family {
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> make_family(const std::string& name) {
  Family f{};
  if (name == "tag36h11") f = {tag36h11_create, tag36h11_destroy};
  else if (name == "tag25h9") f = {tag25h9_create, tag25h9_destroy};
  else if (name == "tag16h5") f = {tag16h5_create, tag16h5_destroy};
  else if (name == "tagStandard41h12") f = {tagStandard41h12_create, tagStandard41h12_destroy};
  else throw std::invalid_argument("render_tag: unknown family '" + name + "'");
  return {f.create(), f.destroy};
}

// The tag as a total_width x total_width grey image, one pixel per cell (apriltag_to_image's
// layout: black background, a one-cell white ring, white data bits).
cv::Mat tag_cells(const apriltag_family_t& fam, int id) {
  const int total = fam.total_width;
  cv::Mat cells(total, total, CV_8UC1, cv::Scalar(0));
  const int white_width = fam.width_at_border + (fam.reversed_border ? 0 : 2);
  const int white_start = (total - white_width) / 2;
  for (int i = 0; i < white_width; ++i) {
    cells.at<uint8_t>(white_start, white_start + i) = 255;
    cells.at<uint8_t>(white_start + i, white_start) = 255;
    cells.at<uint8_t>(white_start + white_width - 1, white_start + i) = 255;
    cells.at<uint8_t>(white_start + i, white_start + white_width - 1) = 255;
  }
  const int border_start = (total - fam.width_at_border) / 2;
  const uint64_t code = fam.codes[id];
  for (uint32_t i = 0; i < fam.nbits; ++i) {
    if ((code >> (fam.nbits - i - 1)) & 1ULL) {
      cells.at<uint8_t>(static_cast<int>(fam.bit_y[i]) + border_start, static_cast<int>(fam.bit_x[i]) + border_start) =
          255;
    }
  }
  return cells;
}

}  // namespace

TagLayout tag_layout(const std::string& family) {
  auto fam = make_family(family);
  return {fam->total_width, fam->width_at_border, static_cast<int>(fam->ncodes)};
}

void render_tag(cv::Mat& image, const std::string& family, int id, const std::array<Eigen::Vector2d, 4>& corners_px) {
  if (image.type() != CV_8UC1 || image.empty()) throw std::invalid_argument("render_tag: image must be CV_8UC1");
  auto fam = make_family(family);
  if (id < 0 || id >= static_cast<int>(fam->ncodes)) throw std::invalid_argument("render_tag: id out of range");
  constexpr int kSuper = 4;    // supersampling factor of the destination
  constexpr int kCellPx = 16;  // source pixels per tag cell
  cv::Mat cells = tag_cells(*fam, id);
  cv::Mat source;
  cv::resize(cells, source, cv::Size(), kCellPx, kCellPx, cv::INTER_NEAREST);

  // Continuous coordinates with pixel centres at integers: the border square of the source
  // spans cells [b0, b1], i.e. [b0*kCellPx - 0.5, b1*kCellPx - 0.5] in source pixels.
  const int b0 = (fam->total_width - fam->width_at_border) / 2;
  const int b1 = b0 + fam->width_at_border;
  const float lo = static_cast<float>(b0 * kCellPx) - 0.5f;
  const float hi = static_cast<float>(b1 * kCellPx) - 0.5f;
  const std::vector<cv::Point2f> src{{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
  std::vector<cv::Point2f> dst;
  for (const auto& c : corners_px) {
    // Destination pixel u covers [u-0.5, u+0.5]; supersampled pixel centres sit at
    // (u + 0.5) * kSuper - 0.5.
    dst.emplace_back(static_cast<float>((c.x() + 0.5) * kSuper - 0.5), static_cast<float>((c.y() + 0.5) * kSuper - 0.5));
  }
  const cv::Mat h = cv::getPerspectiveTransform(src, dst);

  // Only the tag's bounding box (with the white ring, plus a margin) is supersampled.
  const double ring = static_cast<double>(b0) / fam->width_at_border;  // ring width / border width
  double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
  const Eigen::Vector2d mid = 0.25 * (corners_px[0] + corners_px[1] + corners_px[2] + corners_px[3]);
  for (const auto& c : corners_px) {
    const Eigen::Vector2d outer = mid + (c - mid) * (1.0 + 2.5 * ring);
    umin = std::min(umin, outer.x()); umax = std::max(umax, outer.x());
    vmin = std::min(vmin, outer.y()); vmax = std::max(vmax, outer.y());
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(umin)) - 2);
  const int y0 = std::max(0, static_cast<int>(std::floor(vmin)) - 2);
  const int x1 = std::min(image.cols, static_cast<int>(std::ceil(umax)) + 3);
  const int y1 = std::min(image.rows, static_cast<int>(std::ceil(vmax)) + 3);
  if (x1 <= x0 || y1 <= y0) return;
  const cv::Rect roi(x0, y0, x1 - x0, y1 - y0);

  cv::Mat super;
  cv::resize(image(roi), super, cv::Size(), kSuper, kSuper, cv::INTER_NEAREST);
  // Shift the homography into the ROI's supersampled frame.
  cv::Mat shift = (cv::Mat_<double>(3, 3) << 1, 0, -x0 * kSuper, 0, 1, -y0 * kSuper, 0, 0, 1);
  cv::warpPerspective(source, super, shift * h, super.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  cv::Mat down;
  cv::resize(super, down, roi.size(), 0, 0, cv::INTER_AREA);
  down.copyTo(image(roi));
}

}  // namespace orcamesh::vision
