#include "orcamesh/mesh/topics.hpp"

#include <stdexcept>

namespace orcamesh::mesh::topics {
namespace {
bool lower_or_digit_or_underscore(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}
}  // namespace

bool is_valid_namespace(std::string_view ns) {
  if (ns.empty() || !(ns[0] >= 'a' && ns[0] <= 'z')) return false;
  for (char c : ns) {
    if (!lower_or_digit_or_underscore(c)) return false;
  }
  return true;
}

bool is_valid_topic(std::string_view topic) {
  if (topic.empty() || topic.front() == '/' || topic.back() == '/') return false;
  char prev = '/';
  for (char c : topic) {
    if (c == '/') {
      if (prev == '/') return false;
    } else if (!lower_or_digit_or_underscore(c)) {
      return false;
    }
    prev = c;
  }
  return true;
}

std::string name(std::string_view ns, std::string_view topic) {
  if (!is_valid_namespace(ns)) {
    throw std::invalid_argument("topic namespace '" + std::string(ns) +
                                "' is not valid (expected [a-z][a-z0-9_]*)");
  }
  if (!is_valid_topic(topic)) {
    throw std::invalid_argument("topic name '" + std::string(topic) +
                                "' is not valid (expected segments [a-z0-9_]+ joined by '/')");
  }
  std::string out = "rt/";
  out.append(ns).append("/").append(topic);
  return out;
}

std::string rig_camera_image(std::size_t c, std::string_view name) {
  return c == 0 ? std::string(camera_image) : "camera/" + std::string(name) + "/image";
}

std::string rig_camera_info(std::size_t c, std::string_view name) {
  return c == 0 ? std::string(camera_info) : "camera/" + std::string(name) + "/camera_info";
}

bool split(std::string_view dds_topic, std::string& ns, std::string& topic) {
  if (dds_topic.substr(0, 3) != "rt/") return false;
  std::string_view rest = dds_topic.substr(3);
  const auto slash = rest.find('/');
  if (slash == std::string_view::npos) return false;
  const std::string_view n = rest.substr(0, slash);
  const std::string_view t = rest.substr(slash + 1);
  if (!is_valid_namespace(n) || !is_valid_topic(t)) return false;
  ns = std::string(n);
  topic = std::string(t);
  return true;
}

}  // namespace orcamesh::mesh::topics
