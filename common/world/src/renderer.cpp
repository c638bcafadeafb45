#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/imgproc.hpp>

#include "orcamesh/world/camera.hpp"

namespace orcamesh::world {

namespace {

constexpr int kCells = 10;           // tag36h11 total width in cells (white margin included)
constexpr int kTexelsPerCell = 32;   // base texture resolution
constexpr double kNearM = 0.02;      // near plane for projection of corners

const Vec3 kLightWorld = Vec3(0.3, 0.2, 1.0).normalized();

double shade(const Vec3& n_world) { return 0.55 + 0.45 * std::max(0.0, n_world.dot(kLightWorld)); }

struct TexLevel {
  int size = 0;
  std::vector<std::uint8_t> texels;  // albedo * 255, row-major
};

struct PlanarFace {
  Vec3 origin_body;  // corner at (u, v) = (0, 0)
  Vec3 u_body;       // full edge along u (texture columns)
  Vec3 v_body;       // full edge along v (texture rows)
  Vec3 normal_body;
  double albedo = 0.0;
  const std::vector<TexLevel>* texture = nullptr;
};

// Box faces with untextured material; u, v along the other two axes.
void add_box(std::vector<PlanarFace>& faces, const Vec3& centre, const Vec3& half, double albedo) {
  for (int axis = 0; axis < 3; ++axis) {
    const int b = (axis + 1) % 3;
    const int c = (axis + 2) % 3;
    for (int sign = -1; sign <= 1; sign += 2) {
      PlanarFace f;
      Vec3 n = Vec3::Zero();
      n[axis] = sign;
      Vec3 eb = Vec3::Zero();
      eb[b] = 1.0;
      Vec3 ec = Vec3::Zero();
      ec[c] = 1.0;
      const Vec3 fc = centre + n * half[axis];
      f.origin_body = fc - eb * half[b] - ec * half[c];
      f.u_body = eb * (2.0 * half[b]);
      f.v_body = ec * (2.0 * half[c]);
      f.normal_body = n;
      f.albedo = albedo;
      faces.push_back(f);
    }
  }
}

}  // namespace

std::vector<std::uint8_t> tag36h11_cells(int id) {
  apriltag_family_t* fam = tag36h11_create();
  if (id < 0 || static_cast<std::uint32_t>(id) >= fam->ncodes) {
    const std::uint32_t n = fam->ncodes;
    tag36h11_destroy(fam);
    throw std::invalid_argument("tag36h11_cells: id must be in [0, " + std::to_string(n - 1) + "], got " +
                                std::to_string(id));
  }
  std::vector<std::uint8_t> cells(kCells * kCells, 0);
  const int total = fam->total_width;
  const int border_start = (fam->total_width - fam->width_at_border) / 2;
  if (total != kCells || fam->reversed_border) {
    tag36h11_destroy(fam);
    throw std::logic_error("tag36h11_cells: unexpected tag36h11 layout in libapriltag");
  }
  // Outer ring white (the quiet margin); the black border ring and the data area start black.
  for (int r = 0; r < kCells; ++r) {
    for (int c = 0; c < kCells; ++c) {
      if (r == 0 || c == 0 || r == kCells - 1 || c == kCells - 1) cells[r * kCells + c] = 1;
    }
  }
  const std::uint64_t code = fam->codes[id];
  for (std::uint32_t i = 0; i < fam->nbits; ++i) {
    if (code & (std::uint64_t{1} << (fam->nbits - i - 1))) {
      const int r = static_cast<int>(fam->bit_y[i]) + border_start;
      const int c = static_cast<int>(fam->bit_x[i]) + border_start;
      cells[r * kCells + c] = 1;
    }
  }
  tag36h11_destroy(fam);
  return cells;
}

CameraPose camera_pose(const Vec3& p_world_body, const Quat& q_world_body, const Vec3& v_world,
                       const CameraParams& camera) {
  return camera_pose(p_world_body, q_world_body, v_world, forward_camera(camera));
}

CameraPose camera_pose(const Vec3& p_world_body, const Quat& q_world_body, const Vec3& v_world,
                       const RigCamera& camera) {
  CameraPose pose;
  const Mat3 r_wb = q_world_body.toRotationMatrix();
  pose.R_world_cam = r_wb * camera.rotation_body_camera();
  pose.p_world_cam_m = p_world_body + r_wb * camera.position_body_m;
  pose.v_world_cam_mps = v_world;
  return pose;
}

struct Renderer::Impl {
  CameraParams camera;
  BodyParams body;
  std::map<int, std::vector<TexLevel>> textures;
  std::vector<std::uint8_t> noise_pos;
  std::vector<std::uint8_t> noise_neg;
  std::size_t noise_slack = 0;

  void build_texture(int id) {
    const std::vector<std::uint8_t> cells = tag36h11_cells(id);
    std::vector<TexLevel> levels;
    TexLevel base;
    base.size = kCells * kTexelsPerCell;
    base.texels.resize(static_cast<std::size_t>(base.size) * base.size);
    const auto white = static_cast<std::uint8_t>(std::lround(255.0 * body.tag_white_albedo));
    const auto black = static_cast<std::uint8_t>(std::lround(255.0 * body.tag_black_albedo));
    for (int r = 0; r < base.size; ++r) {
      for (int c = 0; c < base.size; ++c) {
        base.texels[r * base.size + c] = cells[(r / kTexelsPerCell) * kCells + c / kTexelsPerCell] ? white : black;
      }
    }
    levels.push_back(std::move(base));
    // Box-filtered halvings down to one texel per cell.
    while (levels.back().size > kCells) {
      const TexLevel& prev = levels.back();
      TexLevel next;
      next.size = prev.size / 2;
      next.texels.resize(static_cast<std::size_t>(next.size) * next.size);
      for (int r = 0; r < next.size; ++r) {
        for (int c = 0; c < next.size; ++c) {
          const int s = prev.size;
          const int sum = prev.texels[(2 * r) * s + 2 * c] + prev.texels[(2 * r) * s + 2 * c + 1] +
                          prev.texels[(2 * r + 1) * s + 2 * c] + prev.texels[(2 * r + 1) * s + 2 * c + 1];
          next.texels[r * next.size + c] = static_cast<std::uint8_t>((sum + 2) / 4);
        }
      }
      levels.push_back(std::move(next));
    }
    textures[id] = std::move(levels);
  }

  // Faces of a drone with the given tags, in the body frame. Cube first, then frame.
  void drone_faces(const RenderTarget& t, std::vector<PlanarFace>& cube, std::vector<PlanarFace>& frame) const {
    const double h = 0.5 * TagCubeGeometry::cube_edge_m(t.tag_size_m);
    cube.clear();
    frame.clear();
    for (int fi = 0; fi < 4; ++fi) {
      const Face face = static_cast<Face>(fi);
      const Vec3 n = TagCubeGeometry::face_normal_body(face);
      const Vec3 r = TagCubeGeometry::face_right_body(face);
      PlanarFace f;
      f.normal_body = n;
      f.origin_body = n * h - r * h + Vec3::UnitZ() * h;  // top-left seen from outside
      f.u_body = r * (2.0 * h);
      f.v_body = -Vec3::UnitZ() * (2.0 * h);
      f.albedo = body.body_albedo;
      if (t.tags) {
        for (const TagSpec& tag : *t.tags) {
          if (tag.face == face) {
            auto it = textures.find(tag.id);
            if (it != textures.end()) f.texture = &it->second;
          }
        }
      }
      cube.push_back(f);
    }
    // Top and bottom of the cube.
    for (int sign = -1; sign <= 1; sign += 2) {
      PlanarFace f;
      f.normal_body = Vec3(0, 0, sign);
      f.origin_body = Vec3(-h, -h, sign * h);
      f.u_body = Vec3(2 * h, 0, 0);
      f.v_body = Vec3(0, 2 * h, 0);
      f.albedo = body.body_albedo;
      cube.push_back(f);
    }
    const double half_span = 0.5 * body.frame_span_m;
    const double ht = 0.5 * body.frame_thickness_m;
    add_box(frame, Vec3(0, 0, -h - ht), Vec3(half_span, half_span, ht), body.frame_albedo);
  }
};

Renderer::Renderer(const CameraParams& camera, const BodyParams& body, const std::vector<int>& tag_ids,
                   std::uint64_t noise_seed)
    : impl_(std::make_unique<Impl>()) {
  camera.validate();
  body.validate();
  impl_->camera = camera;
  impl_->body = body;
  intrinsics_ = CameraIntrinsics::from_hfov(camera.width_px, camera.height_px, camera.hfov_deg * M_PI / 180.0);
  for (int id : tag_ids) {
    if (!impl_->textures.count(id)) impl_->build_texture(id);
  }
  const std::size_t n = static_cast<std::size_t>(camera.width_px) * camera.height_px;
  impl_->noise_slack = 65536;
  if (camera.noise_sigma > 0.0) {
    std::mt19937_64 rng(noise_seed);
    std::normal_distribution<double> gauss(0.0, camera.noise_sigma);
    impl_->noise_pos.resize(n + impl_->noise_slack);
    impl_->noise_neg.resize(n + impl_->noise_slack);
    for (std::size_t i = 0; i < n + impl_->noise_slack; ++i) {
      const long v = std::lround(gauss(rng));
      const long c = std::clamp(v, -255L, 255L);
      impl_->noise_pos[i] = static_cast<std::uint8_t>(c > 0 ? c : 0);
      impl_->noise_neg[i] = static_cast<std::uint8_t>(c < 0 ? -c : 0);
    }
  }
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

ProjectedTag Renderer::project_tag(const CameraPose& pose, const Vec3& p_world_m, const Quat& q_world_body,
                                   Face face, double tag_size_m) const {
  ProjectedTag out;
  const Mat3 r_wb = q_world_body.toRotationMatrix();
  const Mat3 r_cw = pose.R_world_cam.transpose();
  const Vec3 c = TagCubeGeometry::tag_centre_body(face, tag_size_m);
  const Vec3 r = TagCubeGeometry::face_right_body(face);
  const Vec3 up = Vec3::UnitZ();
  const double s = 0.5 * tag_size_m;
  const Vec3 corners[4] = {c - r * s + up * s, c + r * s + up * s, c + r * s - up * s, c - r * s - up * s};
  const CameraIntrinsics& k = intrinsics_;
  auto project = [&](const Vec3& pb, double* uv) {
    const Vec3 pc = r_cw * (p_world_m + r_wb * pb - pose.p_world_cam_m);
    uv[0] = k.fx_px * pc.x() / pc.z() + k.cx_px;
    uv[1] = k.fy_px * pc.y() / pc.z() + k.cy_px;
    return pc.z() > kNearM;
  };
  out.in_front = true;
  for (int i = 0; i < 4; ++i) out.in_front = project(corners[i], out.corners_px[i]) && out.in_front;
  out.in_front = project(c, out.centre_px) && out.in_front;
  return out;
}

namespace {

struct DrawContext {
  const CameraIntrinsics* k;
  cv::Mat* img;
  double gain;
};

// Draws one planar face of a drone whose body maps into the camera as x_cam = R x_body + t.
// Returns the drawn pixel rectangle (empty when nothing was drawn).
cv::Rect draw_face(const DrawContext& ctx, const PlanarFace& f, const Mat3& r_cam_body, const Vec3& t_cam,
                   const Mat3& r_world_body) {
  const CameraIntrinsics& k = *ctx.k;
  const Vec3 o = r_cam_body * f.origin_body + t_cam;
  const Vec3 u = r_cam_body * f.u_body;
  const Vec3 v = r_cam_body * f.v_body;
  const Vec3 centre = o + 0.5 * (u + v);
  const Vec3 n = r_cam_body * f.normal_body;
  if (n.dot(centre) >= 0.0) return {};  // back face
  const Vec3 corners[4] = {o, o + u, o + v, o + u + v};
  int x0 = 0;
  int y0 = 0;
  int x1 = k.width_px - 1;
  int y1 = k.height_px - 1;
  bool all_front = true;
  double min_x = 1e18, max_x = -1e18, min_y = 1e18, max_y = -1e18;
  for (const Vec3& c : corners) {
    if (c.z() <= kNearM) {
      all_front = false;
      break;
    }
    const double px = k.fx_px * c.x() / c.z() + k.cx_px;
    const double py = k.fy_px * c.y() / c.z() + k.cy_px;
    min_x = std::min(min_x, px);
    max_x = std::max(max_x, px);
    min_y = std::min(min_y, py);
    max_y = std::max(max_y, py);
  }
  if (all_front) {
    if (max_x < -1.0 || max_y < -1.0 || min_x > k.width_px || min_y > k.height_px) return {};
    x0 = std::max(x0, static_cast<int>(std::floor(min_x)) - 1);
    y0 = std::max(y0, static_cast<int>(std::floor(min_y)) - 1);
    x1 = std::min(x1, static_cast<int>(std::ceil(max_x)) + 1);
    y1 = std::min(y1, static_cast<int>(std::ceil(max_y)) + 1);
  }
  if (x1 < x0 || y1 < y0) return {};

  Mat3 kmat;
  kmat << k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0;
  Mat3 m;
  m.col(0) = u;
  m.col(1) = v;
  m.col(2) = o;
  const Mat3 h = kmat * m;
  if (std::abs(h.determinant()) < 1e-12) return {};  // seen edge-on
  const Mat3 hi = h.inverse();

  const double light = shade(r_world_body * f.normal_body);
  const double flat_value = std::min(255.0, 255.0 * ctx.gain * f.albedo * light);
  const double tex_scale = ctx.gain * light;

  // Pyramid level: about one texel per pixel at the face centre.
  const TexLevel* tex = nullptr;
  if (f.texture) {
    const double w = 1.0 / centre.z();
    const double cx = k.fx_px * centre.x() * w + k.cx_px;
    const double cy = k.fy_px * centre.y() * w + k.cy_px;
    const Eigen::Vector3d q = hi * Eigen::Vector3d(cx, cy, 1.0);
    const double iw = 1.0 / q.z();
    const double uu = q.x() * iw;
    const double vv = q.y() * iw;
    const double gu = std::hypot(hi(0, 0) - uu * hi(2, 0), hi(0, 1) - uu * hi(2, 1)) * std::abs(iw);
    const double gv = std::hypot(hi(1, 0) - vv * hi(2, 0), hi(1, 1) - vv * hi(2, 1)) * std::abs(iw);
    const double rho = f.texture->front().size * std::max(gu, gv);  // base texels per pixel
    std::size_t level = 0;
    double r = rho;
    while (r >= 2.0 && level + 1 < f.texture->size()) {
      r *= 0.5;
      ++level;
    }
    tex = &(*f.texture)[level];
  }

  cv::Mat& img = *ctx.img;
  const double h00 = hi(0, 0), h01 = hi(0, 1), h02 = hi(0, 2);
  const double h10 = hi(1, 0), h11 = hi(1, 1), h12 = hi(1, 2);
  const double h20 = hi(2, 0), h21 = hi(2, 1), h22 = hi(2, 2);
  // Largest |grad u|, |grad v| over the corners bounds them along the edges (1/depth is
  // linear there); margin 0.5 px plus a safety factor for pixels near but not on an edge.
  double edge_u = 1.0, edge_v = 1.0;  // without all corners in front: always the exact test
  if (all_front) {
    double gu_max = 0.0, gv_max = 0.0;
    for (const Vec3& cc : corners) {
      const double px = k.fx_px * cc.x() / cc.z() + k.cx_px;
      const double py = k.fy_px * cc.y() / cc.z() + k.cy_px;
      const Eigen::Vector3d q = hi * Eigen::Vector3d(px, py, 1.0);
      const double iw = 1.0 / q.z();
      const double uu = q.x() * iw;
      const double vv = q.y() * iw;
      gu_max = std::max(gu_max, std::hypot(hi(0, 0) - uu * hi(2, 0), hi(0, 1) - uu * hi(2, 1)) * iw);
      gv_max = std::max(gv_max, std::hypot(hi(1, 0) - vv * hi(2, 0), hi(1, 1) - vv * hi(2, 1)) * iw);
    }
    edge_u = 0.75 * gu_max;
    edge_v = 0.75 * gv_max;
  }
  int dx0 = x1 + 1, dy0 = y1 + 1, dx1 = -1, dy1 = -1;
  // The part of a row where u and v are in [-0.3, 1.3]: where the row lies wholly in front of
  // the plane's horizon (c > 0 at both ends, c is linear in x), u(x) = (a0 + h00 x)/(c0 + h20 x)
  // is monotone, so each bound is crossed at most once, at the root of a linear equation.
  auto span = [](double e0, double e1, double a0, double ha, double c0, double hc, int xa, int xb, double& lo_x,
                 double& hi_x) {
    const double band_lo = -0.3, band_hi = 1.3;
    const double ua = e0, ub = e1;  // values at xa, xb
    auto cross = [&](double t) {
      const double den = ha - t * hc;
      return std::abs(den) < 1e-300 ? static_cast<double>(xa) : (t * c0 - a0) / den;
    };
    const bool rising = ub >= ua;
    const double first = rising ? ua : ub;  // value at the low-x end in the rising frame
    const double last = rising ? ub : ua;
    if (last < band_lo || first > band_hi) return false;
    double from = first >= band_lo ? -1e18 : cross(band_lo);
    double to = last <= band_hi ? 1e18 : cross(band_hi);
    if (!rising) {
      from = last <= band_hi ? -1e18 : cross(band_hi);
      to = first >= band_lo ? 1e18 : cross(band_lo);
    }
    lo_x = std::max(lo_x, std::max(static_cast<double>(xa), from));
    hi_x = std::min(hi_x, std::min(static_cast<double>(xb), to));
    return true;
  };
  for (int y = y0; y <= y1; ++y) {
    std::uint8_t* row = img.ptr<std::uint8_t>(y);
    int rx0 = x0;
    int rx1 = x1;
    {
      const double ca = h20 * x0 + h21 * y + h22;
      const double cb = h20 * x1 + h21 * y + h22;
      if (ca > 0.0 && cb > 0.0) {
        const double a0 = h01 * y + h02, b0 = h11 * y + h12, c0 = h21 * y + h22;
        double lo_x = -1e18, hi_x = 1e18;
        const bool ok_u = span((a0 + h00 * x0) / ca, (a0 + h00 * x1) / cb, a0, h00, c0, h20, x0, x1, lo_x, hi_x);
        const bool ok_v = ok_u && span((b0 + h10 * x0) / ca, (b0 + h10 * x1) / cb, b0, h10, c0, h20, x0, x1, lo_x, hi_x);
        if (!ok_v || hi_x < lo_x) continue;
        rx0 = std::max(x0, static_cast<int>(std::floor(lo_x)) - 1);
        rx1 = std::min(x1, static_cast<int>(std::ceil(hi_x)) + 1);
      }
    }
    double a = h00 * rx0 + h01 * y + h02;
    double b = h10 * rx0 + h11 * y + h12;
    double c = h20 * rx0 + h21 * y + h22;
    for (int x = rx0; x <= rx1; ++x, a += h00, b += h10, c += h20) {
      if (c <= 0.0) continue;  // the ray hits the plane behind the camera
      const double iw = 1.0 / c;
      const double uu = a * iw;
      const double vv = b * iw;
      if (uu < -0.3 || uu > 1.3 || vv < -0.3 || vv > 1.3) continue;
      // Signed distance (px) to the outline from |grad u|, |grad v| (homography Jacobian);
      // pixels farther than half a pixel (bounded by the corners' gradients) from every edge
      // are fully covered and skip it.
      const double du = std::min(uu, 1.0 - uu);
      const double dv = std::min(vv, 1.0 - vv);
      double cov = 1.0;
      if (du < edge_u || dv < edge_v) {
        const double gu = std::sqrt((h00 - uu * h20) * (h00 - uu * h20) + (h01 - uu * h21) * (h01 - uu * h21)) * iw;
        const double gv = std::sqrt((h10 - vv * h20) * (h10 - vv * h20) + (h11 - vv * h21) * (h11 - vv * h21)) * iw;
        const double cov_u = std::clamp(0.5 + du / gu, 0.0, 1.0);
        if (cov_u <= 0.0) continue;
        const double cov_v = std::clamp(0.5 + dv / gv, 0.0, 1.0);
        cov = cov_u * cov_v;
        if (cov <= 0.0) continue;
      }
      double value = flat_value;
      if (tex) {
        const int size = tex->size;
        const double sx = std::clamp(uu, 0.0, 1.0) * size - 0.5;
        const double sy = std::clamp(vv, 0.0, 1.0) * size - 0.5;
        const int ix = std::clamp(static_cast<int>(std::floor(sx)), 0, size - 1);
        const int iy = std::clamp(static_cast<int>(std::floor(sy)), 0, size - 1);
        const int ix1 = std::min(ix + 1, size - 1);
        const int iy1 = std::min(iy + 1, size - 1);
        const double fx = std::clamp(sx - ix, 0.0, 1.0);
        const double fy = std::clamp(sy - iy, 0.0, 1.0);
        const std::uint8_t* t0 = &tex->texels[static_cast<std::size_t>(iy) * size];
        const std::uint8_t* t1 = &tex->texels[static_cast<std::size_t>(iy1) * size];
        const double top = t0[ix] + (t0[ix1] - t0[ix]) * fx;
        const double bot = t1[ix] + (t1[ix1] - t1[ix]) * fx;
        value = std::min(255.0, (top + (bot - top) * fy) * tex_scale);
      }
      const double old = row[x];
      row[x] = static_cast<std::uint8_t>(old + (value - old) * cov + 0.5);
      dx0 = std::min(dx0, x);
      dx1 = std::max(dx1, x);
      dy0 = std::min(dy0, y);
      dy1 = std::max(dy1, y);
    }
  }
  if (dx1 < dx0) return {};
  return {dx0, dy0, dx1 - dx0 + 1, dy1 - dy0 + 1};
}

void merge_rects(std::vector<cv::Rect>& rects) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < rects.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < rects.size(); ++j) {
        if ((rects[i] & rects[j]).area() > 0) {
          rects[i] |= rects[j];
          rects.erase(rects.begin() + static_cast<long>(j));
          merged = true;
          break;
        }
      }
    }
  }
}

}  // namespace

int Renderer::render(const CameraPose& pose, const std::vector<RenderTarget>& targets, std::mt19937_64& rng,
                     cv::Mat& out) const {
  const CameraIntrinsics& k = intrinsics_;
  const CameraParams& cam = impl_->camera;
  out.create(k.height_px, k.width_px, CV_8UC1);

  // 1. Background, one grey level per row from the elevation of the row's central ray.
  for (int y = 0; y < k.height_px; ++y) {
    const Vec3 d_world = pose.R_world_cam * Vec3(0.0, (y - k.cy_px) / k.fy_px, 1.0);
    const double elev = std::atan2(d_world.z(), std::hypot(d_world.x(), d_world.y()));
    // Linear in elevation, gentle enough (about 0.1 grey level per row) that the detector's
    // adaptive threshold sees no texture in the background.
    const double ramp = std::clamp(elev / 1.0, -1.0, 1.0);
    const double value = ramp >= 0.0 ? cam.background_horizon + (cam.background_top - cam.background_horizon) * ramp
                                     : cam.background_horizon + (cam.background_horizon - cam.background_floor) * ramp;
    std::memset(out.ptr<std::uint8_t>(y), static_cast<int>(std::clamp(value, 0.0, 255.0) + 0.5), k.width_px);
  }

  // 2. Drones in view, far to near.
  const Mat3 r_cam_world = pose.R_world_cam.transpose();
  struct Item {
    double dist;
    std::size_t index;
  };
  std::vector<Item> order;
  order.reserve(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Vec3 t_cam = r_cam_world * (targets[i].p_world_m - pose.p_world_cam_m);
    const double edge = TagCubeGeometry::cube_edge_m(targets[i].tag_size_m);
    const double radius = std::sqrt(0.5 * impl_->body.frame_span_m * impl_->body.frame_span_m + edge * edge);
    if (t_cam.z() + radius <= kNearM) continue;  // wholly behind the camera
    // Cheap frustum test on the bounding sphere.
    const double half_w = 0.5 * k.width_px / k.fx_px;
    const double half_h = 0.5 * k.height_px / k.fy_px;
    const double cw = std::sqrt(1.0 + half_w * half_w);
    const double ch = std::sqrt(1.0 + half_h * half_h);
    if (std::abs(t_cam.x()) - half_w * t_cam.z() > radius * cw) continue;
    if (std::abs(t_cam.y()) - half_h * t_cam.z() > radius * ch) continue;
    order.push_back({t_cam.norm(), i});
  }
  std::sort(order.begin(), order.end(), [](const Item& a, const Item& b) {
    return a.dist > b.dist || (a.dist == b.dist && a.index < b.index);
  });

  DrawContext ctx{&k, &out, cam.exposure_gain};
  std::vector<PlanarFace> cube;
  std::vector<PlanarFace> frame;
  std::vector<cv::Rect> drawn;
  std::vector<std::pair<cv::Rect, Eigen::Vector2d>> smear;  // rect, image motion (px) during exposure
  int n_drawn = 0;
  for (const Item& item : order) {
    const RenderTarget& t = targets[item.index];
    impl_->drone_faces(t, cube, frame);
    const Mat3 r_wb = t.q_world_body.toRotationMatrix();
    const Mat3 r_cb = r_cam_world * r_wb;
    const Vec3 t_cam = r_cam_world * (t.p_world_m - pose.p_world_cam_m);
    // Camera above the frame's top: frame first (cube sits on it); below: cube first.
    const Vec3 cam_in_body = r_wb.transpose() * (pose.p_world_cam_m - t.p_world_m);
    const double frame_top = -0.5 * TagCubeGeometry::cube_edge_m(t.tag_size_m);
    const bool frame_first = cam_in_body.z() > frame_top;
    cv::Rect box;
    auto draw_all = [&](const std::vector<PlanarFace>& faces) {
      for (const PlanarFace& f : faces) box |= draw_face(ctx, f, r_cb, t_cam, r_wb);
    };
    if (frame_first) {
      draw_all(frame);
      draw_all(cube);
    } else {
      draw_all(cube);
      draw_all(frame);
    }
    if (box.area() <= 0) continue;
    ++n_drawn;
    drawn.push_back(box);
    if (cam.exposure_time_s > 0.0 && t_cam.z() > kNearM) {
      const Vec3 v_cam = r_cam_world * (t.v_world_mps - pose.v_world_cam_mps);
      const Vec3 t_end = t_cam + v_cam * cam.exposure_time_s;
      if (t_end.z() > kNearM) {
        const Eigen::Vector2d a(k.fx_px * t_cam.x() / t_cam.z(), k.fy_px * t_cam.y() / t_cam.z());
        const Eigen::Vector2d b(k.fx_px * t_end.x() / t_end.z(), k.fy_px * t_end.y() / t_end.z());
        smear.emplace_back(box, b - a);
      }
    }
  }

  // 3. Motion blur, then optical blur, inside the drawn boxes only.
  const cv::Rect image_rect(0, 0, k.width_px, k.height_px);
  for (const auto& [box, motion] : smear) {
    const double len = motion.norm();
    if (len < 0.75) continue;
    const int size = std::min(31, 2 * static_cast<int>(std::ceil(0.5 * len)) + 1);
    cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
    const Eigen::Vector2d d = motion / len;
    const int steps = 4 * size;
    for (int s = 0; s <= steps; ++s) {
      const double l = (static_cast<double>(s) / steps - 0.5) * std::min(len, static_cast<double>(size - 1));
      const int kx = static_cast<int>(std::lround(0.5 * (size - 1) + l * d.x()));
      const int ky = static_cast<int>(std::lround(0.5 * (size - 1) + l * d.y()));
      kernel.at<float>(ky, kx) += 1.0f;
    }
    kernel /= cv::sum(kernel)[0];
    const cv::Rect roi = (box + cv::Size(size, size) - cv::Point(size / 2, size / 2)) & image_rect;
    cv::Mat view = out(roi);
    cv::filter2D(view, view, -1, kernel);
  }
  if (cam.blur_sigma_px > 0.0 && !drawn.empty()) {
    const int pad = static_cast<int>(std::ceil(3.0 * cam.blur_sigma_px)) + 2;
    for (cv::Rect& r : drawn) r = (r + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) & image_rect;
    merge_rects(drawn);
    for (const cv::Rect& r : drawn) {
      cv::Mat view = out(r);
      cv::GaussianBlur(view, view, cv::Size(0, 0), cam.blur_sigma_px);
    }
  }

  // 4. Sensor noise from the pre-drawn table at a random offset.
  if (!impl_->noise_pos.empty()) {
    const std::size_t offset = std::uniform_int_distribution<std::size_t>(0, impl_->noise_slack - 1)(rng);
    const cv::Mat pos(k.height_px, k.width_px, CV_8UC1, const_cast<std::uint8_t*>(impl_->noise_pos.data() + offset));
    const cv::Mat neg(k.height_px, k.width_px, CV_8UC1, const_cast<std::uint8_t*>(impl_->noise_neg.data() + offset));
    cv::add(out, pos, out);
    cv::subtract(out, neg, out);
  }
  return n_drawn;
}

}  // namespace orcamesh::world
