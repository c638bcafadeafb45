#pragma once
// Writes one ROS 2 bag (rosbag2.hpp's format): a folder with <name>_0.db3 and, at close(),
// metadata.yaml. Thread-safe and never blocking on the disk: write() queues the message
// (a copy of its bytes) and a writer thread commits the queue in one transaction at least every
// 0.2 s; a message that would take the queue beyond WriterParams::max_queued_bytes is dropped
// and counted. A crash loses at most the last transaction and metadata.yaml (`ros2 bag reindex`
// rebuilds it from the .db3).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "orcamesh/bag/rosbag2.hpp"

namespace orcamesh::bag {

struct BagWriterParams {
  std::size_t max_queued_bytes = 256u << 20;  ///< bytes waiting for the disk, >= 1
  double max_batch_delay_s = 0.2;             ///< the writer commits at least this often, > 0
};

struct BagCounters {
  std::vector<std::uint64_t> written;  ///< per topic (the constructor's order)
  std::vector<std::uint64_t> dropped;  ///< per topic: queue full, closed, or a failed transaction
  std::uint64_t transactions_failed = 0;
  bool metadata_written = false;       ///< close() wrote metadata.yaml and the metadata row
  std::string last_error;
};

class BagWriter {
 public:
  /// Creates folder `dir` (its parent must exist; `dir` must not: one bag per run), the .db3
  /// with rosbag2's schema, every topic's row and one message_definitions row per topic type:
  /// its entry of `definitions` (the topic's type_description_hash is that entry's), or an
  /// empty row as rosbag2 writes for a type it has no definition of. Throws
  /// std::runtime_error naming the path, std::invalid_argument for two definitions of a type.
  BagWriter(const std::string& dir, std::vector<TopicInfo> topics, std::map<std::string, std::string> custom_data,
            const std::vector<MessageDefinition>& definitions, BagWriterParams params = {});
  /// close()s.
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  const std::string& dir() const;
  /// The .db3 file.
  const std::string& db3_path() const;
  const std::vector<TopicInfo>& topics() const;
  /// Queues one message of topic `topic_index` (the constructor's order) received at
  /// `timestamp_ns` (ns since the epoch). False when dropped. Throws std::out_of_range for a
  /// bad index.
  bool write(std::size_t topic_index, std::int64_t timestamp_ns, std::vector<std::uint8_t> cdr);
  /// Writes what is queued, then metadata.yaml and the metadata row. Never throws; idempotent.
  BagCounters close();
  BagCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace orcamesh::bag
