#pragma once
// What one sample of each recorded topic becomes in the ground-truth log (logdb.hpp's rows),
// written once: the logger's readers (recorder.hpp) call these on live samples, and the bag
// replay (bag_replay.hpp) on the samples of a ROS 2 bag, so both give the same database.

#include <map>
#include <string>

#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/scoring/logdb.hpp"
#include "orcamesh/wire/decoded.hpp"

namespace orcamesh::groundtruth_logger {

/// One mocap row per body of the frame.
void push_rows(scoring::logdb::LogWriter& log, const orcamesh_msgs::msg::MocapFrame& frame);
/// One detection row per tag of drone `drone`'s detections; the target is the detector's
/// other_drone, else the tag's owner in `tag_to_drone` (detection_target).
void push_rows(scoring::logdb::LogWriter& log, const std::string& drone, const orcamesh_msgs::msg::Detections& m,
               const std::map<int, std::string>& tag_to_drone);
/// One relative-state row per tracked drone.
void push_rows(scoring::logdb::LogWriter& log, const std::string& drone, const orcamesh_msgs::msg::RelativeStates& m);
/// Why the logger refuses a command (cmd_velocity): what wire::decode_yaw_rate refuses (a
/// malformed stamp, angular.x or angular.y not 0, a yaw rate angular.z not finite or beyond
/// avoidance::kMaxYawRateCommand_radps), as the simulator's reader refuses it; std::nullopt
/// for a command that is recorded. The live logger's reader refuses (counts) with it.
wire::Rejection command_refusal(const geometry_msgs::msg::TwistStamped& m);
/// One velocity row (preferred or commanded). A command's row carries its yaw rate
/// (twist.angular.z, rad/s), a preferred velocity's 0 (the avoidance reads no yaw from its
/// pilot). Returns false, writing nothing, for a command that command_refusal refuses.
bool push_rows(scoring::logdb::LogWriter& log, const std::string& drone, scoring::logdb::VelocityRow::Kind kind,
               const geometry_msgs::msg::TwistStamped& m);
/// One avoidance row and one correction row per neighbour.
void push_rows(scoring::logdb::LogWriter& log, const std::string& drone, const orcamesh_msgs::msg::AvoidanceStatus& s);

}  // namespace orcamesh::groundtruth_logger
