#pragma once
// What the live view reads besides the monitor's meters: rt/world/mocap, and for every drone
// that discovery shows writing them rt/<drone>/relative_states, cmd_velocity and
// avoidance/status, each into the scene (observe::LiveScene) under the caller's mutex. Every
// reader is best effort, keep last 1 (QosKind::sensor: it never slows a writer and asks no
// deadline), and refuses at reception, counted in its stats (rejected_samples): what the
// mesh's built-in check refuses (non-finite numbers, bad sizes), stamps more than 0.5 s ahead of
// the wall clock (mesh::stamp_guard; a far-future frame would freeze the scene's clock), samples
// that do not decode (orcamesh::wire), and a drone's sample that names another drone.

#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/observe/live.hpp"

namespace orcamesh::liveview {

class LiveReaders {
 public:
  /// Reads through `participant` into `scene` (both must outlive this), locking `scene_mutex`
  /// around every update. Subscribes to motion capture at once.
  LiveReaders(mesh::Participant& participant, observe::LiveScene& scene, std::mutex& scene_mutex);
  /// Readers first: no callback runs after the destructor.
  ~LiveReaders();
  LiveReaders(const LiveReaders&) = delete;
  LiveReaders& operator=(const LiveReaders&) = delete;

  /// Subscribes to the per-drone topics of drones that appeared in discovery since the last call.
  void update();
  /// Samples refused by every reader so far.
  std::uint64_t rejected_samples() const;
  /// Readers created so far.
  std::size_t readers() const;

 private:
  struct Readers;
  void subscribe(const std::string& drone, const std::string& topic);

  mesh::Participant& participant_;
  observe::LiveScene& scene_;
  std::mutex& scene_mutex_;
  std::set<std::string> subscribed_;  // full topic names
  std::unique_ptr<Readers> readers_;
};

}  // namespace orcamesh::liveview
