#pragma once
// The pilot's node, DDS-free: every decision about time of an operator on the mesh, on a clock
// the caller gives (wall time in orcamesh_pilot, anything in a test).
//
// The pilot's samples are stamped on the world's clock, the motion-capture stamps, as the
// services that read them expect: with the simulator that is simulated time (any rate factor),
// with real motion capture wall time. The pilot's own time (start_time_s, reaction_time_s of
// the scripted pilots) starts at the first view it acts on (the operator's watch).
//
// When: the pilot acts on the world's clock, not on its own. Its samples fall on a grid of
// world time, one every period_s from the first view: a view whose stamp reaches the next
// point of the grid is acted on as it arrives (on_view returns the sample), the others only
// replace the view. So the pilot sees the same frames whichever phase its process runs at, and
// the in-process runner, which feeds the same node its motion-capture frames, gives the same
// samples at the same world times.
//
// The views come from the network, so none is trusted to move the pilot's clock by itself: a
// view is taken when it is newer than the current one and not further ahead of it than the
// world can run in the wall time between them (kMaxRateFactor times the reception interval,
// plus 1 s). Others are refused (counted refused_views): one sample stamped in the far future
// or the past changes nothing. Refused views that agree among themselves (each taken after
// the previous by the same rule) for kReanchorAfter views in a row are the world's clock now
// (a restarted simulator, or a first view that came from a bad writer): the pilot starts
// again on them, its time from zero (counted clock_resets).
//
// Between views, tick(now) on the caller's clock:
//   - no view yet: no sample (no clock to stamp it with; counted no_clock). The avoidance's
//     preferred_velocity deadline then holds the drone in hover;
//   - the view is fresh (now_s - received_s <= view_timeout_s): nothing, the views drive;
//   - older (blind): zero (the operator lets go of the sticks), once per period_s of the
//     caller's clock, stamped with the view's stamp plus the time since it arrived (counted
//     blind).
// A non-finite velocity from a pilot is published as zero.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/world/pilot.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::world {

/// The fastest the world's clock runs against the caller's (the simulator's largest rate factor).
inline constexpr double kMaxRateFactor = 100.0;
/// Refused but mutually consistent views in a row that restart the pilot on their clock.
inline constexpr int kReanchorAfter = 10;

struct PilotNodeParams {
  /// A view older than this on the caller's clock is lost: publish zero, s, (0, 1e6].
  double view_timeout_s = 0.5;
  /// World time between samples (the grid), s, (0, 1]: 1 / the publication rate.
  double period_s = 0.05;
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
  std::uint64_t refused_views = 0;  ///< views not newer than the current one, or too far ahead
  std::uint64_t clock_resets = 0;   ///< times the pilot started again on the world's clock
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
  /// missing from the frame keeps a default body. Replaces the previous view when newer; returns
  /// the sample to publish when its stamp reaches the next point of the grid (the first view
  /// always), else nullopt.
  std::optional<PilotSample> on_view(double stamp_s, const std::vector<std::string>& names,
                                     const std::vector<MocapFrame::Body>& bodies, double received_s);

  /// What to publish at now_s (caller's clock) without a new view: a blind zero once the view
  /// is older than the timeout (once per period), else nullopt (counted no_clock before the
  /// first view).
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
  /// True when `later` may follow `earlier` on one world clock (see the header comment).
  static bool follows(const View& earlier, double stamp_s, double received_s);
  void take(View v);
  std::optional<View> view_;
  std::optional<View> candidate_;  // newest refused view, and how many consistent ones in a row
  int candidate_run_ = 0;
  std::optional<double> first_stamp_s_;  // the view the pilot's time starts at: the grid's origin
  double next_due_s_ = 0.0;               // world time of the grid's next point
  std::optional<double> last_blind_s_;    // caller's clock of the last blind sample
  PilotNodeCounters counters_;
};

}  // namespace orcamesh::world
