#pragma once
// One command channel of a vehicle (velocity, yaw rate) behind the fixed actuation delay of
// world.hpp: a command stamped t takes effect at the physics step nearest t + delay, or at the
// next step when it arrives later (late); commands stamped before one already taken are refused.
// Private to World; value type, deterministic.

#include <cmath>
#include <deque>

#include "orcamesh/world/world.hpp"

namespace orcamesh::world::detail {

template <class T>
class DelayedCommands {
 public:
  /// What take() decided: the outcome, and whether an accepted command arrived after its
  /// actuation time (by more than half a physics step).
  struct Taken {
    CommandOutcome outcome;
    bool late;
  };

  /// Judges a command stamped stamp_s that arrives at world time now_s (finite: whether its
  /// value is finite) against the dynamics' command_timeout_s and actuation_delay_s, and queues
  /// it if it is accepted; h is the physics step (s).
  Taken take(double stamp_s, const T& value, bool finite, double now_s, const DynamicsParams& d, double h) {
    if (!std::isfinite(stamp_s) || !finite) return {CommandOutcome::rejected_non_finite, false};
    // A command from the future beyond the watchdog's tolerance comes from another clock: it
    // would otherwise never go stale.
    if (stamp_s - now_s > d.command_timeout_s) return {CommandOutcome::rejected_future_stamp, false};
    if (any_ && stamp_s < newest_s_) return {CommandOutcome::rejected_out_of_order, false};
    queued_.push_back({stamp_s, value});
    any_ = true;
    newest_s_ = stamp_s;
    return {CommandOutcome::accepted, stamp_s + d.actuation_delay_s < now_s - 0.5 * h};
  }

  /// Hands apply(stamp_s, value) every queued command due at the step that starts at now_s
  /// (stamp + delay_s within half a step h of it, or earlier), oldest first.
  template <class Apply>
  void release_due(double now_s, double delay_s, double h, Apply&& apply) {
    // Nearest step: stamps carry a wall-clock conversion's rounding in the mesh (about 1e-7 s),
    // which must not move a command by a whole step.
    const double t = now_s + 0.5 * h;
    while (!queued_.empty() && queued_.front().stamp_s + delay_s <= t) {
      apply(queued_.front().stamp_s, queued_.front().value);
      queued_.pop_front();
    }
  }

 private:
  struct Command {
    double stamp_s;
    T value;
  };
  std::deque<Command> queued_;  // taken, not yet in effect; in stamp order
  bool any_ = false;            // a command was ever taken
  double newest_s_ = 0.0;       // stamp of the newest one taken
};

}  // namespace orcamesh::world::detail
