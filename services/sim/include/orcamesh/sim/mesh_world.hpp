#pragma once
// The simulated world on the mesh (target orcamesh::sim_mesh, for orcamesh_sim only): a
// world::World run in real time (or at a rate factor) with its sensors written to DDS and its
// vehicles' commands read from it. DDS-free parts: world::Pacer (pacing.hpp) decides when to
// step, world::OutboxLayout and world::SimReport (sim_run.hpp) hold the outbox and the result.
//
// Per drone <d>: writes rt/<d>/camera/image (sensor), rt/<d>/camera/camera_info (status,
// latched: with the first frame and then once a second) for camera 0 of the rig (the forward
// camera by default) and rt/<d>/camera/<name>/image and .../camera_info for each further rig
// camera (world/rig.hpp; mesh::topics::rig_camera_image), rt/<d>/odometry (sensor); reads
// rt/<d>/cmd_velocity (control, deadline => hover; twist.angular.z is the yaw-rate command,
// World::set_yaw_rate_command), or rt/<d>/preferred_velocity for a drone with
// `cooperative: false`. Writes rt/world/mocap (control).
//
// Time: every published stamp is epoch + world time, where epoch is the wall clock when the
// world starts to run (after every endpoint exists, so set-up time is not in the stamps); with
// rate factor 1 the stamps are wall time. When the machine is too busy and the world falls
// more than 0.25 s behind (a slip: it does not try to catch up), the epoch moves forward by the
// time lost, so stamps stay the wall time of the measurement and a reader's age (reception -
// stamp) stays the true latency. Commands are mapped back with the current epoch, so services
// that stamp their output with their input's stamp work at any rate factor.
//
// Threads: run()'s caller is the physics thread: it steps the world, samples odometry and mocap
// and renders each camera's frame at its tick (optionally SCHED_FIFO). A sensor thread does
// every DDS write of them, so that DDS never holds the world's clock: a write can wait for a
// lock a time-shared Fast DDS thread holds, and 8 images of 230 KB take milliseconds, tens of
// them on a busy machine. Like a sensor's driver it sends each sensor's newest samples (the
// outbox's slots, world::OutboxLayout; older unwritten ones are dropped and counted); stamps
// are the measurement times, so a late write shows as latency.

#include <memory>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/world/sim_run.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::sim {

struct MeshWorldOptions {
  double rate_factor = 1.0;     ///< simulated seconds per wall second, (0, 100]
  double duration_s = 0.0;      ///< stop after this simulated time, s; <= 0: until stopped
  double cmd_deadline_s = 0.5;  ///< DDS deadline of the command readers, s, >= 0.1 (writers offer 0.1)
  /// SCHED_FIFO priority of the physics thread (the sensor thread one below, at least 1);
  /// 0: both time-shared. Refused (no CAP_SYS_NICE): said on stderr, they stay time-shared.
  int rt_priority = 0;
};

class MeshWorld {
 public:
  /// Creates every endpoint of the world on `participant`. `w` and `participant` must outlive
  /// this object. Throws std::invalid_argument for a cmd_deadline_s below 0.1 s, and what the
  /// mesh throws when an endpoint cannot be created.
  MeshWorld(world::World& w, mesh::Participant& participant, MeshWorldOptions options);
  /// Closes the command readers (no handler runs after), then the slots they write.
  ~MeshWorld();
  MeshWorld(const MeshWorld&) = delete;
  MeshWorld& operator=(const MeshWorld&) = delete;

  /// Runs the world until `stop` or the duration, logs slips and collisions as they happen,
  /// then writes what the sensor thread still holds and returns the result. From the end of
  /// the loop on, a watchdog ends the process with code 3 if it is still alive 10 s later
  /// (teardown of DDS stalled: SIGTERM is no longer looked at). Call once.
  world::SimReport run(const mesh::ShutdownSignal& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace orcamesh::sim
