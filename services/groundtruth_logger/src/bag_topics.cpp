#include "orcamesh/groundtruth_logger/bag_topics.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

#include "orcamesh/bag/rosbag2.hpp"
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/mesh/time.hpp"
#include "orcamesh/mesh/topics.hpp"
#include "orcamesh/msg_definitions/msg_definitions.hpp"
#include "orcamesh/world/rig.hpp"

namespace orcamesh::groundtruth_logger {

namespace topics = mesh::topics;

namespace {

// What the topic's writers offer (deploy/qos/README.md): sensor streams best effort, control
// path and pilots reliable, both with a 100 ms deadline and a 500 ms manual-by-topic lease;
// latched status reliable and transient local.
bag::OfferedQos offered(mesh::QosKind kind) {
  bag::OfferedQos q;
  if (kind == mesh::QosKind::status) {
    q.transient_local = true;
    return q;
  }
  q.reliable = kind != mesh::QosKind::sensor;
  q.deadline_s = 0.1;
  q.manual_by_topic = true;
  q.liveliness_lease_s = 0.5;
  return q;
}

struct Known {
  std::string_view relative;
  bool world;
  mesh::QosKind kind;
  std::string dds_type;
};
template <class PubSubType>
std::string type_of() {
  return PubSubType().getName();
}
const std::vector<Known>& known() {
  static const std::vector<Known> k = {
      {topics::mocap, true, mesh::QosKind::control, type_of<orcamesh_msgs::msg::MocapFramePubSubType>()},
      {topics::detections, false, mesh::QosKind::control, type_of<orcamesh_msgs::msg::DetectionsPubSubType>()},
      {topics::relative_states, false, mesh::QosKind::control, type_of<orcamesh_msgs::msg::RelativeStatesPubSubType>()},
      {topics::preferred_velocity, false, mesh::QosKind::input, type_of<geometry_msgs::msg::TwistStampedPubSubType>()},
      {topics::cmd_velocity, false, mesh::QosKind::control, type_of<geometry_msgs::msg::TwistStampedPubSubType>()},
      {topics::avoidance_status, false, mesh::QosKind::status, type_of<orcamesh_msgs::msg::AvoidanceStatusPubSubType>()},
      {topics::odometry, false, mesh::QosKind::sensor, type_of<nav_msgs::msg::OdometryPubSubType>()},
      {topics::camera_info, false, mesh::QosKind::status, type_of<sensor_msgs::msg::CameraInfoPubSubType>()},
      {topics::camera_image, false, mesh::QosKind::sensor, type_of<sensor_msgs::msg::ImagePubSubType>()},
  };
  return k;
}

// `relative` is k.relative, or the same topic of another camera of the rig.
BagTopic make(const Known& k, const std::string& ns, const std::string& relative) {
  BagTopic t;
  t.relative = relative;
  t.ns = ns;
  t.dds_topic = topics::name(ns, relative);
  t.info.name = "/" + ns + "/" + t.relative;
  t.info.type = bag::ros2_type_name(k.dds_type);
  t.info.qos = offered(k.kind);
  return t;
}

std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::vector<std::string> default_bag_topics() {
  std::vector<std::string> out;
  std::string_view rest = kDefaultBagTopics;
  for (auto comma = rest.find(','); !rest.empty(); comma = rest.find(',')) {
    out.emplace_back(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
  }
  return out;
}

std::vector<BagTopic> select_bag_topics(const std::vector<std::string>& names, const std::vector<std::string>& drones,
                                        const std::vector<std::string>& rig_cameras) {
  std::set<std::string> wanted;
  for (const std::string& n : names) {
    if (n == "all") {
      for (const Known& k : known()) wanted.insert(std::string(k.relative));
      continue;
    }
    bool found = false;
    for (const Known& k : known()) found = found || k.relative == n;
    if (!found) {
      std::string list;
      for (const Known& k : known()) list.append(" ").append(k.relative);  // not " " + ...: GCC 12's -Wrestrict
      throw std::invalid_argument("--bag-topics: '" + n + "' is not one of all" + list);
    }
    wanted.insert(n);
  }
  std::vector<BagTopic> out;
  for (const Known& k : known()) {
    if (!wanted.count(std::string(k.relative))) continue;
    if (k.world) {
      out.push_back(make(k, std::string(topics::world), std::string(k.relative)));
    }
  }
  for (const std::string& d : drones) {
    for (const Known& k : known()) {
      if (k.world || !wanted.count(std::string(k.relative))) continue;
      out.push_back(make(k, d, std::string(k.relative)));
      // Camera 0 is the topic itself; every other camera of the rig has its own.
      for (std::size_t c = 1; c < rig_cameras.size(); ++c) {
        if (k.relative == topics::camera_info) out.push_back(make(k, d, topics::rig_camera_info(c, rig_cameras[c])));
        if (k.relative == topics::camera_image) out.push_back(make(k, d, topics::rig_camera_image(c, rig_cameras[c])));
      }
    }
  }
  return out;
}

std::map<std::string, std::string> bag_custom_data(const Recording& r) {
  std::map<std::string, std::string> c;
  c["orcamesh.scenario"] = r.meta.scenario;
  c["orcamesh.seed"] = std::to_string(r.meta.seed);
  c["orcamesh.notes"] = r.meta.notes;
  std::string drones, tags;
  for (const auto& [name, shape] : r.meta.drones) {
    drones += (drones.empty() ? "" : " ") + name + " " + exact(shape.radius_xy_m) + " " + exact(shape.half_height_m);
  }
  for (const auto& [id, drone] : r.tag_to_drone) {
    tags.append(tags.empty() ? "" : " ").append(std::to_string(id)).append(" ").append(drone);
  }
  c["orcamesh.drones"] = drones;
  c["orcamesh.tags"] = tags;
  if (!r.rig_cameras.empty()) {
    std::string rig;
    for (const std::string& name : r.rig_cameras) rig += (rig.empty() ? "" : " ") + name;
    c["orcamesh.rig"] = rig;
  }
  return c;
}

Recording recording_of(const std::map<std::string, std::string>& c) {
  auto get = [&](const std::string& key) {
    const auto it = c.find(key);
    if (it == c.end()) throw std::invalid_argument("bag custom_data: " + key + " is missing (not an orcamesh bag?)");
    return it->second;
  };
  Recording r;
  r.meta.scenario = get("orcamesh.scenario");
  r.meta.notes = get("orcamesh.notes");
  r.meta.versions = "orcamesh groundtruth_logger (from its ROS 2 bag)";
  try {
    r.meta.seed = std::stoull(get("orcamesh.seed"));
    std::istringstream drones(get("orcamesh.drones"));
    std::string name;
    geometry::Ellipsoid e;
    while (drones >> name >> e.radius_xy_m >> e.half_height_m) {
      r.meta.drones.emplace_back(name, e);
      r.drones.push_back(name);
    }
    if (!drones.eof()) throw std::invalid_argument("orcamesh.drones '" + get("orcamesh.drones") + "'");
    std::istringstream tags(get("orcamesh.tags"));
    int id = 0;
    while (tags >> id >> name) r.tag_to_drone[id] = name;
    if (!tags.eof()) throw std::invalid_argument("orcamesh.tags '" + get("orcamesh.tags") + "'");
    if (c.count("orcamesh.rig")) {
      const std::string text = get("orcamesh.rig");
      std::istringstream rig(text);
      std::vector<world::RigCamera> cameras;
      while (rig >> name) {
        r.rig_cameras.push_back(name);
        cameras.emplace_back().name = name;
      }
      try {
        if (cameras.empty()) throw std::invalid_argument("names no camera");
        world::validate_rig(cameras);  // names a topic can carry, each once, at most kMaxRigCameras
      } catch (const std::invalid_argument& bad) {
        throw std::invalid_argument("orcamesh.rig '" + text + "': " + bad.what());
      }
    }
  } catch (const std::logic_error& e) {
    throw std::invalid_argument(std::string("bag custom_data: malformed orcamesh.seed, .drones, .tags or .rig: ") +
                                e.what());
  }
  if (r.drones.empty()) throw std::invalid_argument("bag custom_data: orcamesh.drones names no drone");
  return r;
}

std::vector<bag::MessageDefinition> bag_definitions(const std::vector<BagTopic>& topics) {
  std::vector<bag::MessageDefinition> out;
  std::set<std::string> done;
  for (const BagTopic& t : topics) {
    if (!done.insert(t.info.type).second) continue;
    const msg_definitions::Definition* d = msg_definitions::find(t.info.type);
    if (d == nullptr) throw std::logic_error("bag topic " + t.info.name + ": idl/ defines no type " + t.info.type);
    out.push_back({d->type, d->encoding, d->text, d->type_hash});
  }
  return out;
}

BagSink::BagSink(bag::BagWriter& writer, const std::vector<BagTopic>& topics) : writer_(writer) {
  for (std::size_t i = 0; i < topics.size(); ++i) index_[topics[i].dds_topic] = i;
}

std::int64_t BagSink::reception_ns(const mesh::SampleMeta& meta) {
  const double t = meta.reception_time_s > 0.0 ? meta.reception_time_s : mesh::wall_now_s();
  return static_cast<std::int64_t>(std::llround(t * 1e9));
}

}  // namespace orcamesh::groundtruth_logger
