#pragma once
// The logger's database from its ROS 2 bag: every message of the bag decoded from its CDR (the
// generated types, mesh/cdr.hpp) and turned into rows by the same code as the live logger
// (rows.hpp), in the order the bag holds them, so scoring the replayed database
// (orcamesh_score_log) gives what scoring the logger's own database gives.

#include <cstdint>
#include <map>
#include <string>

#include "orcamesh/bag/reader.hpp"
#include "orcamesh/groundtruth_logger/recording.hpp"
#include "orcamesh/scoring/logdb.hpp"

namespace orcamesh::groundtruth_logger {

struct ReplayCounts {
  std::uint64_t messages = 0;     ///< in the bag
  std::uint64_t decoded = 0;      ///< decoded as their topic's type
  std::uint64_t undecodable = 0;  ///< bytes that are not a sample of the topic's type
  std::uint64_t unknown_topic = 0;   ///< topics the logger never writes (not decoded)
  std::uint64_t reencoded_differently = 0;  ///< decoded samples whose CDR differs from the bag's bytes
  /// Decoded samples the logger refuses to turn into rows (a command command_refusal refuses,
  /// rows.hpp); counted in decoded and per_topic too. The live logger never bags one.
  std::uint64_t refused = 0;
  std::map<std::string, std::uint64_t> per_topic;  ///< decoded per ROS 2 topic name
};

/// Replays `bag` into `log` (rows for the topics the database has: mocap, detections, relative
/// states, velocities, avoidance status; odometry and camera topics, every camera of
/// recording.rig_cameras' included, are decoded and checked only) for the drones of
/// `recording`. A topic of another drone or camera, or of no kind the logger bags, is counted
/// in unknown_topic and not decoded.
ReplayCounts replay_bag(const bag::BagReader& bag, const Recording& recording, scoring::logdb::LogWriter& log);

}  // namespace orcamesh::groundtruth_logger
