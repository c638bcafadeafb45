#include "orcamesh/wire/bounds.hpp"

namespace orcamesh::wire {

bool is_valid_drone_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxDroneName || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

bool is_valid_family_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxFamilyName) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

std::string camera_frame(std::string_view drone) { return std::string(drone) + "/camera_optical"; }
std::string odom_frame(std::string_view drone) { return std::string(drone) + "/odom"; }
std::string base_frame(std::string_view drone) { return std::string(drone) + "/base_link"; }

}  // namespace orcamesh::wire
