#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

#include "orcamesh/bag/rosbag2.hpp"

namespace orcamesh::bag {
namespace {

// RMW_DURATION_INFINITE as rosbag2 writes it.
constexpr std::int64_t kInfiniteSec = 9223372036;
constexpr std::int64_t kInfiniteNsec = 854775807;

YAML::Node duration_node(double s) {
  YAML::Node n;
  if (s <= 0.0 || !std::isfinite(s)) {
    n["sec"] = kInfiniteSec;
    n["nsec"] = kInfiniteNsec;
  } else {
    const auto ns = static_cast<std::int64_t>(std::llround(s * 1e9));
    n["sec"] = ns / 1000000000;
    n["nsec"] = ns % 1000000000;
  }
  return n;
}
double duration_of(const YAML::Node& n) {
  const auto sec = n["sec"].as<std::int64_t>();
  const auto nsec = n["nsec"].as<std::int64_t>();
  if (sec == kInfiniteSec && nsec == kInfiniteNsec) return 0.0;
  return static_cast<double>(sec) + static_cast<double>(nsec) * 1e-9;
}

YAML::Node qos_node(const OfferedQos& q) {
  YAML::Node n;
  n["history"] = "keep_last";
  n["depth"] = q.depth;
  n["reliability"] = q.reliable ? "reliable" : "best_effort";
  n["durability"] = q.transient_local ? "transient_local" : "volatile";
  n["deadline"] = duration_node(q.deadline_s);
  n["lifespan"] = duration_node(q.lifespan_s);
  n["liveliness"] = q.manual_by_topic ? "manual_by_topic" : "automatic";
  n["liveliness_lease_duration"] = duration_node(q.liveliness_lease_s);
  n["avoid_ros_namespace_conventions"] = false;
  return n;
}
YAML::Node qos_sequence(const OfferedQos& q) {
  YAML::Node seq(YAML::NodeType::Sequence);
  seq.push_back(qos_node(q));
  return seq;
}
OfferedQos qos_of(const YAML::Node& n) {
  OfferedQos q;
  q.depth = n["depth"].as<int>();
  q.reliable = n["reliability"].as<std::string>() == "reliable";
  q.transient_local = n["durability"].as<std::string>() == "transient_local";
  q.deadline_s = duration_of(n["deadline"]);
  q.lifespan_s = duration_of(n["lifespan"]);
  q.manual_by_topic = n["liveliness"].as<std::string>() == "manual_by_topic";
  q.liveliness_lease_s = duration_of(n["liveliness_lease_duration"]);
  return q;
}

YAML::Node ns_node(const char* key, std::int64_t v) {
  YAML::Node n;
  n[key] = v;
  return n;
}

YAML::Node metadata_node(const BagMetadata& m) {
  YAML::Node n;
  n["version"] = m.version;
  n["storage_identifier"] = m.storage_identifier;
  n["duration"] = ns_node("nanoseconds", m.duration_ns);
  n["starting_time"] = ns_node("nanoseconds_since_epoch", m.starting_time_ns);
  n["message_count"] = m.message_count;
  YAML::Node topics(YAML::NodeType::Sequence);
  for (const TopicCount& t : m.topics) {
    YAML::Node meta;
    meta["name"] = t.topic.name;
    meta["type"] = t.topic.type;
    meta["serialization_format"] = t.serialization_format;
    meta["offered_qos_profiles"] = qos_sequence(t.topic.qos);
    meta["type_description_hash"] = t.type_description_hash;
    YAML::Node entry;
    entry["topic_metadata"] = meta;
    entry["message_count"] = t.message_count;
    topics.push_back(entry);
  }
  n["topics_with_message_count"] = topics;
  n["compression_format"] = m.compression_format;
  n["compression_mode"] = m.compression_mode;
  YAML::Node paths(YAML::NodeType::Sequence);
  YAML::Node files(YAML::NodeType::Sequence);
  for (const std::string& p : m.relative_file_paths) {
    paths.push_back(p);
    YAML::Node f;
    f["path"] = p;
    f["starting_time"] = ns_node("nanoseconds_since_epoch", m.starting_time_ns);
    f["duration"] = ns_node("nanoseconds", m.duration_ns);
    f["message_count"] = m.message_count;
    files.push_back(f);
  }
  n["relative_file_paths"] = paths;
  n["files"] = files;
  YAML::Node custom(YAML::NodeType::Map);
  for (const auto& [k, v] : m.custom_data) custom[k] = v;
  n["custom_data"] = custom;
  n["ros_distro"] = m.ros_distro;
  return n;
}

template <class T>
T required(const YAML::Node& n, const std::string& key) {
  if (!n[key]) throw std::runtime_error("metadata.yaml: rosbag2_bagfile_information." + key + " is missing");
  try {
    return n[key].as<T>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("metadata.yaml: rosbag2_bagfile_information." + key + ": " + e.what());
  }
}

}  // namespace

std::string metadata_yaml(const BagMetadata& m) {
  YAML::Node root;
  root["rosbag2_bagfile_information"] = metadata_node(m);
  return YAML::Dump(root) + "\n";
}
std::string metadata_table_yaml(const BagMetadata& m) { return YAML::Dump(metadata_node(m)); }
std::string qos_profiles_yaml(const OfferedQos& q) { return YAML::Dump(qos_sequence(q)); }

OfferedQos parse_qos_profiles_yaml(const std::string& text) {
  try {
    const YAML::Node seq = YAML::Load(text);
    if (!seq.IsSequence()) throw std::runtime_error("bag: offered_qos_profiles is not a YAML sequence");
    return seq.size() > 0 ? qos_of(seq[0]) : OfferedQos{};
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("bag: offered_qos_profiles: ") + e.what());
  }
}

BagMetadata parse_metadata_yaml(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("metadata.yaml: not YAML: ") + e.what());
  }
  const YAML::Node n = root["rosbag2_bagfile_information"];
  if (!n || !n.IsMap()) throw std::runtime_error("metadata.yaml: rosbag2_bagfile_information is missing");
  BagMetadata m;
  m.version = required<int>(n, "version");
  m.storage_identifier = required<std::string>(n, "storage_identifier");
  m.duration_ns = required<YAML::Node>(n, "duration")["nanoseconds"].as<std::int64_t>();
  m.starting_time_ns = required<YAML::Node>(n, "starting_time")["nanoseconds_since_epoch"].as<std::int64_t>();
  m.message_count = required<std::uint64_t>(n, "message_count");
  for (const YAML::Node& t : required<YAML::Node>(n, "topics_with_message_count")) {
    TopicCount c;
    const YAML::Node meta = t["topic_metadata"];
    c.topic.name = meta["name"].as<std::string>();
    c.topic.type = meta["type"].as<std::string>();
    c.serialization_format = meta["serialization_format"].as<std::string>();
    const YAML::Node qos = meta["offered_qos_profiles"];
    if (!qos || !qos.IsSequence()) {
      throw std::runtime_error("metadata.yaml: topic " + c.topic.name + ": offered_qos_profiles is not a sequence");
    }
    if (qos.size() > 0) c.topic.qos = qos_of(qos[0]);
    c.type_description_hash = meta["type_description_hash"] ? meta["type_description_hash"].as<std::string>() : "";
    c.message_count = t["message_count"].as<std::uint64_t>();
    m.topics.push_back(std::move(c));
  }
  m.compression_format = required<std::string>(n, "compression_format");
  m.compression_mode = required<std::string>(n, "compression_mode");
  m.relative_file_paths = required<std::vector<std::string>>(n, "relative_file_paths");
  if (n["custom_data"] && n["custom_data"].IsMap()) m.custom_data = n["custom_data"].as<std::map<std::string, std::string>>();
  if (n["ros_distro"]) m.ros_distro = n["ros_distro"].as<std::string>();
  return m;
}

std::string ros2_type_name(const std::string& dds_type_name) {
  // <pkg>::msg::dds_::<Type>_
  const std::string mid = "::msg::dds_::";
  const auto at = dds_type_name.find(mid);
  if (at == std::string::npos || at == 0 || dds_type_name.size() < at + mid.size() + 2 ||
      dds_type_name.back() != '_') {
    return dds_type_name;
  }
  const std::string type = dds_type_name.substr(at + mid.size(), dds_type_name.size() - at - mid.size() - 1);
  return dds_type_name.substr(0, at) + "/msg/" + type;
}

}  // namespace orcamesh::bag
