#pragma once
// The pilot's node, DDS-free: every decision about time of an operator on the mesh, on a clock
// the caller gives (wall time in orcamesh_pilot, anything in a test).
//
// The pilot's samples are stamped on the world's clock, the motion-capture stamps, as the
// services that read them expect: with the simulator that is simulated time (any rate factor),
// with real motion capture wall time. The pilot's own time (start_time_s, reaction_time_s of
// the scripted pilots) starts at the first view it acts on (the operator's watch).
//
// At each tick, with the newest view received at received_s (caller's clock):
//   - no view yet: no sample (no clock to stamp it with; counted no_clock). The avoidance's
//     preferred_velocity deadline then holds the drone in hover;
//   - now_s - received_s <= view_timeout_s (fresh): the pilot's velocity for the view's time,
//     stamped with the view's stamp;
//   - older (blind): zero (the operator lets go of the sticks), stamped with the view's stamp
//     plus the time since it arrived (counted blind).
// A non-finite velocity from a pilot is published as zero.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/world/pilot.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::world {

struct PilotNodeParams {
  /// A view older than this on the caller's clock is lost: publish zero, s, (0, 1e6].
  double view_timeout_s = 0.5;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// One preferred velocity to publish.
struct PilotSample {
  double stamp_s = 0.0;                  ///< on the world's (mocap) clock, s
  Vec3 v_world_mps{0.0, 0.0, 0.0};       ///< world frame, finite
  bool blind = false;                    ///< true: no fresh view, sticks released (zero)
};

struct PilotNodeCounters {
  std::uint64_t samples = 0;   ///< ticks that gave a sample
  std::uint64_t blind = 0;     ///< of them, without a fresh view (zero velocity)
  std::uint64_t no_clock = 0;  ///< ticks before the first view: nothing to publish
};

/// True for the pilots that watch the scene (straight, malicious): they are shown the bodies.
bool watches_scene(PilotSpec::Type type);

class PilotNode {
 public:
  /// `drones`: the scenario's drone names, in its order (a view's bodies are put in that order).
  /// `watches`: the pilot looks at the bodies (straight, malicious); others get no bodies.
  /// Throws std::invalid_argument for a null pilot or invalid params.
  PilotNode(std::unique_ptr<Pilot> pilot, bool watches, std::vector<std::string> drones, PilotNodeParams params);

  /// A motion-capture frame stamped stamp_s (world clock), body i named names[i], received at
  /// received_s (caller's clock). Bodies of drones not in the scenario are ignored; a drone
  /// missing from the frame keeps a default body. Replaces the previous view.
  void on_view(double stamp_s, const std::vector<std::string>& names, const std::vector<MocapFrame::Body>& bodies,
               double received_s);

  /// What to publish at now_s (caller's clock); nullopt before the first view.
  std::optional<PilotSample> tick(double now_s);

  const PilotNodeCounters& counters() const { return counters_; }

 private:
  struct View {
    double stamp_s = 0.0;
    double received_s = 0.0;
    std::vector<MocapFrame::Body> bodies;  // in scenario drone order
  };
  std::unique_ptr<Pilot> pilot_;
  bool watches_;
  std::vector<std::string> drones_;
  PilotNodeParams params_;
  std::optional<View> view_;
  std::optional<double> first_stamp_s_;  // the view the pilot's time starts at
  PilotNodeCounters counters_;
};

}  // namespace orcamesh::world
