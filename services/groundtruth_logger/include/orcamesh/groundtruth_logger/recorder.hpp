#pragma once
// The ground-truth logger's readers (target orcamesh::logger_recording; for
// orcamesh_groundtruth_logger): every topic it records, each sample turned into rows of the
// log (logdb.hpp) in the reader's callback.
//
//   reads  rt/world/mocap                 orcamesh_msgs/MocapFrame       control
//   and for every drone D of the recording:
//          rt/D/detections                orcamesh_msgs/Detections       control
//          rt/D/relative_states           orcamesh_msgs/RelativeStates   control
//          rt/D/preferred_velocity        geometry_msgs/TwistStamped     control
//          rt/D/cmd_velocity              geometry_msgs/TwistStamped     control
//          rt/D/avoidance/status          orcamesh_msgs/AvoidanceStatus  status
//   and, only when its ROS 2 bag holds them (bag_topics.hpp):
//          rt/D/odometry                  nav_msgs/Odometry              sensor
//          rt/D/camera/camera_info        sensor_msgs/CameraInfo         status
//          rt/D/camera/image              sensor_msgs/Image              sensor
//          and with a rig (Recording::rig_cameras), for every camera C but the first:
//          rt/D/camera/C/camera_info      sensor_msgs/CameraInfo         status
//          rt/D/camera/C/image            sensor_msgs/Image              sensor
//   writes nothing (an observer: no drone reads anything of it).
// Each sample of a topic in the bag goes into it as it is turned into rows, so the bag holds
// exactly the samples the database was written from (bag_replay.hpp reads them back).
//
// Callbacks only convert a sample to rows and push them into the writer's bounded queue (never
// waiting for the disk). Deadline misses (control readers: 0.5 s, at least every writer's
// offer, so a miss means a service stalled), liveliness changes and matches of every reader
// become `event` rows stamped with the wall clock, so a crashed service shows in the log.
// A sample stamped more than 0.5 s ahead of the wall clock (node::timing::kMaxStampAhead_s) is
// refused and counted, not recorded (rejected_samples()); so is a command whose yaw rate
// (twist.angular.z) the simulator would refuse (rows.hpp's command_refusal: not finite, beyond
// avoidance::kMaxYawRateCommand_radps, or angular.x/y set). A command's row keeps its yaw rate.

#include <cstdint>
#include <memory>

#include "orcamesh/groundtruth_logger/bag_topics.hpp"
#include "orcamesh/groundtruth_logger/recording.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/scoring/logdb.hpp"

namespace orcamesh::groundtruth_logger {

class Recorder {
 public:
  /// Subscribes on `participant` and pushes rows into `log`, and samples of the bag's topics into
  /// `bag` (none when null); all of them, and `recording`, must outlive this object. Throws what
  /// the mesh throws when a reader cannot be created.
  Recorder(mesh::Participant& participant, scoring::logdb::LogWriter& log, const Recording& recording,
           BagSink* bag = nullptr);
  /// Closes every reader: no callback runs after it (close the log after this).
  ~Recorder();
  /// Samples the readers refused: malformed (mesh::check), or stamped more than
  /// node::timing::kMaxStampAhead_s ahead of the wall clock (no row is written for either).
  std::uint64_t rejected_samples() const;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

 private:
  struct Readers;
  std::unique_ptr<Readers> readers_;
};

}  // namespace orcamesh::groundtruth_logger
