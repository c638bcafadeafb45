#pragma once
// ROS 2 bags in rosbag2's sqlite3 storage format, DDS-free (target orcamesh::bag): what a bag
// holds and its metadata.yaml. The writer (writer.hpp) and reader (reader.hpp) use it.
//
// The format, from rosbag2's own sources (rosbag2_storage_sqlite3 SqliteStorage, schema
// version 4; rosbag2_storage BagMetadata and its YAML, metadata version 9: ROS 2 Jazzy and
// later read it; this is what `ros2 bag record -s sqlite3` writes there):
//
//   <bag>/metadata.yaml   rosbag2_bagfile_information: version 9, storage_identifier sqlite3,
//                         duration {nanoseconds}, starting_time {nanoseconds_since_epoch},
//                         message_count, topics_with_message_count [{topic_metadata {name, type,
//                         serialization_format, offered_qos_profiles [QoS maps],
//                         type_description_hash}, message_count}], compression_format "",
//                         compression_mode "", relative_file_paths [<file>], files [{path,
//                         starting_time, duration, message_count}], custom_data {k: v},
//                         ros_distro
//   <bag>/<bag name>_0.db3
//       schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL)       one row: 4
//       metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL)
//                         the same metadata as YAML (without the rosbag2_bagfile_information key)
//       topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
//              serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL,
//              type_description_hash TEXT NOT NULL)        offered_qos_profiles: a YAML sequence
//       message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, encoding TEXT NOT
//              NULL, encoded_message_definition TEXT NOT NULL, type_description_hash TEXT NOT NULL)
//                         one row per topic type (rosbag2's create_topic): encoding ros2msg or
//                         ros2idl, the complete definition (the type's, then each dependency's
//                         after a line of 80 '=' and "MSG: <type>" / "IDL: <type>"; rosbag2's
//                         docs/message_definition_encoding.md), the type's hash; a type without
//                         a definition gets a row with encoding, definition and hash ""
//       messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,
//                data BLOB NOT NULL)     timestamp: reception, ns since the epoch; data: the
//                         sample's CDR with its 4-byte encapsulation header (00 01 00 00: plain
//                         CDR, little endian), as on the wire
//       INDEX timestamp_idx ON messages (timestamp ASC)
//
// QoS in version 9: history / reliability / durability / liveliness as rmw's names
// (keep_last, reliable, best_effort, volatile, transient_local, automatic, manual_by_topic);
// durations {sec, nsec}, infinite = {9223372036, 854775807} (RMW_DURATION_INFINITE).
// type_description_hash (topics, metadata.yaml, message_definitions): the REP 2011 hash
// "RIHS01_<64 hex>" of the topic's type, as its MessageDefinition gives it ("" without one).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace orcamesh::bag {

inline constexpr int kMetadataVersion = 9;
inline constexpr int kSchemaVersion = 4;
inline constexpr const char* kStorageIdentifier = "sqlite3";
inline constexpr const char* kSerializationFormat = "cdr";
/// The ROS 2 distribution whose rosbag2 format this is (schema table, metadata ros_distro).
inline constexpr const char* kRosDistro = "jazzy";

/// The QoS a topic's writers offer, as a ROS 2 player republishes it.
struct OfferedQos {
  bool reliable = true;
  bool transient_local = false;
  int depth = 1;                    ///< keep last N, >= 1
  double deadline_s = 0.0;          ///< 0 = infinite
  double lifespan_s = 0.0;          ///< 0 = infinite
  bool manual_by_topic = false;     ///< liveliness manual by topic, else automatic
  double liveliness_lease_s = 0.0;  ///< 0 = infinite
};

struct TopicInfo {
  std::string name;  ///< ROS 2 topic name, "/drone1/cmd_velocity"
  std::string type;  ///< ROS 2 type name, "geometry_msgs/msg/TwistStamped"
  OfferedQos qos;
};

/// One row of message_definitions: what a reader decodes a topic type's messages with.
struct MessageDefinition {
  std::string topic_type;                  ///< "geometry_msgs/msg/TwistStamped"
  std::string encoding;                    ///< "ros2msg" or "ros2idl" ("" when unknown)
  std::string encoded_message_definition;  ///< the complete definition, dependencies included
  std::string type_description_hash;       ///< REP 2011 "RIHS01_..." ("" when unknown)
};

/// What metadata.yaml says of one topic, and of the bag.
struct TopicCount {
  TopicInfo topic;
  std::string serialization_format = kSerializationFormat;
  std::string type_description_hash;
  std::uint64_t message_count = 0;
};
struct BagMetadata {
  int version = kMetadataVersion;
  std::string storage_identifier = kStorageIdentifier;
  std::int64_t starting_time_ns = 0;  ///< earliest message timestamp (0 without messages)
  std::int64_t duration_ns = 0;       ///< latest - earliest
  std::uint64_t message_count = 0;
  std::vector<TopicCount> topics;
  std::string compression_format, compression_mode;  ///< "" (no compression)
  std::vector<std::string> relative_file_paths;       ///< the .db3 file(s), relative to the bag
  std::map<std::string, std::string> custom_data;    ///< free key/value pairs (orcamesh's run)
  std::string ros_distro = kRosDistro;
};

/// metadata.yaml's text (with the rosbag2_bagfile_information key) and the metadata table's
/// (without it). `files` are written per relative_file_paths with the bag's times and count
/// (one file per bag here).
std::string metadata_yaml(const BagMetadata& m);
std::string metadata_table_yaml(const BagMetadata& m);
/// One topic's offered_qos_profiles as the topics table holds it (a YAML sequence, text).
std::string qos_profiles_yaml(const OfferedQos& q);
/// The first profile of such a sequence (the default OfferedQos for an empty one). Throws
/// std::runtime_error for text that is no such sequence.
OfferedQos parse_qos_profiles_yaml(const std::string& text);

/// Parses metadata.yaml text. Throws std::runtime_error naming the missing or bad key.
BagMetadata parse_metadata_yaml(const std::string& text);

/// "geometry_msgs::msg::dds_::TwistStamped_" -> "geometry_msgs/msg/TwistStamped"; a name that
/// is not of that form is returned unchanged.
std::string ros2_type_name(const std::string& dds_type_name);

}  // namespace orcamesh::bag
