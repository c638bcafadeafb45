#include "orcamesh/world/rig.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "orcamesh/config/config.hpp"
#include "orcamesh/world/scenario.hpp"
#include "field_checks.hpp"

namespace orcamesh::world {

namespace {

using detail::check;
using detail::in_range;

bool good_name(const std::string& s) {
  if (s.empty() || s.size() > 32) return false;
  for (char c : s) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

int read_int(const config::Node& n, const char* key, int fallback, int lo, int hi) {
  const double v = n.number_in(key, fallback, lo, hi);
  if (v != std::floor(v)) n.fail(key, "must be an integer");
  return static_cast<int>(v);
}

}  // namespace

void RigCamera::validate(const std::string& field) const {
  check(good_name(name), field + ".name", "must be 1-32 characters of [a-z0-9_], got '" + name + "'");
  in_range(yaw_deg, -180.0, 180.0, field + ".yaw_deg");
  in_range(pitch_deg, -60.0, 60.0, field + ".pitch_deg");
  in_range(width_px, 16, 4096, field + ".width_px");
  in_range(height_px, 16, 4096, field + ".height_px");
  in_range(hfov_deg, 10.0, 170.0, field + ".hfov_deg");
  in_range(rate_hz, 0.0, 1000.0, field + ".rate_hz", true);
  check(position_body_m.allFinite(), field + ".position_body_m", "must be finite");
}

geometry::Mat3 RigCamera::rotation_body_camera() const {
  // The forward camera keeps the exact matrix every core used before rigs existed.
  if (yaw_deg == 0.0 && pitch_deg == 0.0) return geometry::rotation_body_camera();
  const Eigen::AngleAxisd yaw(yaw_deg * M_PI / 180.0, Vec3::UnitZ());
  const Eigen::AngleAxisd pitch(-pitch_deg * M_PI / 180.0, Vec3::UnitY());
  return (yaw * pitch).toRotationMatrix() * geometry::rotation_body_camera();
}

CameraParams RigCamera::params(const CameraParams& photometric) const {
  CameraParams p = photometric;
  p.width_px = width_px;
  p.height_px = height_px;
  p.hfov_deg = hfov_deg;
  p.rate_hz = rate_hz;
  p.position_body_m = position_body_m;
  return p;
}

RigCamera forward_camera(const CameraParams& camera) {
  RigCamera c;
  c.width_px = camera.width_px;
  c.height_px = camera.height_px;
  c.hfov_deg = camera.hfov_deg;
  c.rate_hz = camera.rate_hz;
  c.position_body_m = camera.position_body_m;
  return c;
}

std::vector<RigCamera> rig_of(const Scenario& s) {
  if (s.rig.empty()) return {forward_camera(s.camera)};
  return s.rig;
}

double first_camera_rate_hz(const Scenario& s) { return rig_of(s).front().rate_hz; }

void validate_rig(const std::vector<RigCamera>& rig) {
  check(rig.size() <= kMaxRigCameras, "rig", "at most " + std::to_string(kMaxRigCameras) + " cameras");
  std::set<std::string> names;
  for (std::size_t k = 0; k < rig.size(); ++k) {
    const std::string field = "rig[" + std::to_string(k) + "]";
    rig[k].validate(field);
    check(names.insert(rig[k].name).second, field + ".name", "duplicate camera name '" + rig[k].name + "'");
  }
}

std::vector<RigCamera> rig_from_yaml(const config::Node& node, const CameraParams& defaults) {
  if (!node.is_sequence() || node.size() == 0) node.fail("", "must be a non-empty list of cameras");
  std::vector<RigCamera> rig;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const config::Node n = node.at(k);
    RigCamera c = forward_camera(defaults);
    c.name = n.get<std::string>("name");
    c.yaw_deg = n.number_in("yaw_deg", 0.0, -180.0, 180.0);
    c.pitch_deg = n.number_in("pitch_deg", 0.0, -60.0, 60.0);
    c.width_px = read_int(n, "width_px", c.width_px, 16, 4096);
    c.height_px = read_int(n, "height_px", c.height_px, 16, 4096);
    c.hfov_deg = n.number_in("hfov_deg", c.hfov_deg, 10.0, 170.0);
    c.rate_hz = n.number_in("rate_hz", c.rate_hz, 1e-3, 1000.0);
    if (n.has("position_body_m")) {
      const config::Node p = n.child("position_body_m");
      if (!p.is_sequence() || p.size() != 3) n.fail("position_body_m", "must be [x, y, z]");
      c.position_body_m = Vec3(p.at(0).as<double>(), p.at(1).as<double>(), p.at(2).as<double>());
    }
    try {
      c.validate("rig[" + std::to_string(k) + "]");
    } catch (const std::invalid_argument& e) {
      n.fail("name", e.what());
    }
    rig.push_back(c);
  }
  try {
    validate_rig(rig);
  } catch (const std::invalid_argument& e) {
    node.fail("", e.what());
  }
  return rig;
}

void emit_rig(YAML::Emitter& out, const std::vector<RigCamera>& rig) {
  const auto x = [](double v) { return config::exact_number(v); };
  out << YAML::BeginSeq;
  for (const RigCamera& c : rig) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << c.name;
    out << YAML::Key << "yaw_deg" << YAML::Value << x(c.yaw_deg);
    out << YAML::Key << "pitch_deg" << YAML::Value << x(c.pitch_deg);
    out << YAML::Key << "width_px" << YAML::Value << std::to_string(c.width_px);
    out << YAML::Key << "height_px" << YAML::Value << std::to_string(c.height_px);
    out << YAML::Key << "hfov_deg" << YAML::Value << x(c.hfov_deg);
    out << YAML::Key << "rate_hz" << YAML::Value << x(c.rate_hz);
    out << YAML::Key << "position_body_m" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << x(c.position_body_m.x()) << x(c.position_body_m.y()) << x(c.position_body_m.z()) << YAML::EndSeq;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

}  // namespace orcamesh::world
