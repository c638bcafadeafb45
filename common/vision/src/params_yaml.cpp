#include "orcamesh/vision/params_yaml.hpp"

#include <stdexcept>
#include <string>
#include <string_view>

namespace orcamesh::vision {
namespace {
// An integer-valued number in [lo, hi]; 1.5 for a count is an error, not a truncation.
int integer_in(const config::Node& n, std::string_view key, int fallback, int lo, int hi) {
  const double v = n.number_in(key, fallback, lo, hi);
  if (v != static_cast<double>(static_cast<int>(v))) n.fail(key, "must be an integer");
  return static_cast<int>(v);
}
int required_integer_in(const config::Node& n, std::string_view key, int lo, int hi) {
  if (!n.has(key)) n.fail(key, "is required but missing");
  return integer_in(n, key, lo, lo, hi);
}
}  // namespace

CameraModel camera_from_yaml(const config::Node& n) {
  CameraModel c;
  const int w = required_integer_in(n, "width_px", 1, 16384);
  const int h = required_integer_in(n, "height_px", 1, 16384);
  if (n.has("hfov_deg")) {
    if (n.has("fx_px") || n.has("fy_px")) n.fail("hfov_deg", "give either hfov_deg or fx_px/fy_px/cx_px/cy_px");
    c = CameraModel::from_horizontal_fov(w, h, n.number_in("hfov_deg", 1.0, 179.0) * M_PI / 180.0);
  } else {
    c.width_px = w;
    c.height_px = h;
    c.fx_px = n.number_in("fx_px", 1e-3, 1e6);
    c.fy_px = n.number_in("fy_px", 1e-3, 1e6);
    c.cx_px = n.number_in("cx_px", 0.0, w);
    c.cy_px = n.number_in("cy_px", 0.0, h);
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    n.fail("", e.what());
  }
  return c;
}

TagDetectorParams tag_detector_params_from_yaml(const config::Node& root, TagDetectorParams p) {
  if (const auto cam = root.optional_child("camera")) p.camera = camera_from_yaml(*cam);
  if (const auto d = root.optional_child("detector")) {
    p.family = d->get_or<std::string>("family", p.family);
    p.decimate = d->number_in("decimate", p.decimate, 1.0, 8.0);
    p.quad_sigma = d->number_in("quad_sigma", p.quad_sigma, 0.0, 5.0);
    p.threads = integer_in(*d, "threads", p.threads, 1, 16);
    p.refine_edges = d->get_or<bool>("refine_edges", p.refine_edges);
    p.decode_sharpening = d->number_in("decode_sharpening", p.decode_sharpening, 0.0, 1.0);
    p.max_hamming = integer_in(*d, "max_hamming", p.max_hamming, 0, 2);
    p.min_decision_margin = d->number_in("min_decision_margin", p.min_decision_margin, 0.0, 255.0);
    p.default_tag_size_m = d->number_in("default_tag_size_m", p.default_tag_size_m, 1e-6, 10.0);
    p.drop_unmapped_tags = d->get_or<bool>("drop_unmapped_tags", p.drop_unmapped_tags);
  }
  if (const auto tags = root.optional_child("tags")) {
    if (!tags->is_sequence()) root.fail("tags", "must be a list of {id, drone, size_m}");
    for (std::size_t i = 0; i < tags->size(); ++i) {
      const config::Node t = tags->at(i);
      const int id = required_integer_in(t, "id", 0, 1000000);
      if (p.tag_to_drone.count(id) != 0) t.fail("id", "tag id " + std::to_string(id) + " listed twice");
      p.tag_to_drone[id] = t.get<std::string>("drone");
      if (p.tag_to_drone[id].empty()) t.fail("drone", "must not be empty");
      if (t.has("size_m")) p.tag_sizes_m[id] = t.number_in("size_m", 1e-6, 10.0);
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    root.fail("detector", e.what());
  }
  return p;
}

}  // namespace orcamesh::vision
