#pragma once
// Reads a ROS 2 bag in rosbag2's sqlite3 format (rosbag2.hpp): its metadata.yaml and every
// message of its .db3 files, in the order they were written (ascending id; for one writer's
// topic that is the order of reception).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "orcamesh/bag/rosbag2.hpp"

namespace orcamesh::bag {

struct BagMessage {
  const TopicInfo* topic = nullptr;
  std::int64_t timestamp_ns = 0;
  std::vector<std::uint8_t> data;  ///< CDR with its encapsulation header
};

class BagReader {
 public:
  /// Reads `dir`/metadata.yaml and checks every file it lists exists. Throws std::runtime_error
  /// naming the file and what is wrong.
  explicit BagReader(const std::string& dir);

  const BagMetadata& metadata() const { return metadata_; }
  /// The topics of the .db3 files' topics tables (name, type, offered QoS).
  std::vector<TopicInfo> topics() const;
  /// The rows of the .db3 files' message_definitions tables, in id order.
  std::vector<MessageDefinition> message_definitions() const;
  /// Calls `fn` for every message of every file, in id order. Throws std::runtime_error when a
  /// file cannot be read or a message names an unknown topic id.
  void for_each_message(const std::function<void(const BagMessage&)>& fn) const;

 private:
  std::string dir_;
  BagMetadata metadata_;
};

}  // namespace orcamesh::bag
