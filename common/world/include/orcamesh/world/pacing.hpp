#pragma once
// The simulator's pacing, DDS-free: when the world may take its next physics step against a
// clock it is given, what happens when it falls behind, and which outbox slot each sensor's
// sample takes. orcamesh_sim runs it on the steady clock; tests on a fake one.
//
// Real time (rate factor r): the world may not run ahead of (clock - start) * r. When it is
// behind by more than max_behind_s (a slip: the machine was too busy), it does not try to
// catch up (a burst of steps would hand the drones a burst of stale samples): the start moves
// forward so that the world is exactly on schedule again, and the time lost is added to the
// stamps' epoch, so every stamp stays the wall time of its measurement.
//
// The outbox (a sensor driver's queue): each sensor has `depth` slots used in turn, so its
// newest `depth` samples wait for the writer and an older one is dropped (counted where the
// slots are kept, mesh::LatestPerSlot).

#include <cstddef>
#include <cstdint>

namespace orcamesh::world {

struct PacingParams {
  double rate_factor = 1.0;   ///< simulated seconds per clock second, (0, 100]
  double max_behind_s = 0.25; ///< behind by more than this (world time) is a slip, > 0
  double step_s = 1.0 / 600;  ///< physics step, (0, 1]
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

class Pacer {
 public:
  /// Starts the schedule at clock time start_s (s) with the world at world_time_s.
  Pacer(PacingParams params, double start_s, double world_time_s);

  struct Next {
    bool step = false;      ///< true: step now; false: wait until wake_s
    double wake_s = 0.0;    ///< clock time when the next step is due (when !step)
    double slipped_s = 0.0; ///< > 0: this call found a slip of that much world time
  };
  /// What to do at clock time now_s with the world at world_time_s.
  Next next(double now_s, double world_time_s);

  std::uint64_t slips() const { return slips_; }
  /// World time lost to slips so far (added to the stamps' epoch), s.
  double lost_s() const { return lost_s_; }
  const PacingParams& params() const { return params_; }

 private:
  PacingParams params_;
  double start_s_;  // clock time at which the world time would be 0 on schedule
  std::uint64_t slips_ = 0;
  double lost_s_ = 0.0;
};

/// The slots of one sensor in an outbox: `depth` slots from `first`, used in turn.
class SlotRing {
 public:
  SlotRing() = default;
  /// Throws std::invalid_argument when depth is 0.
  SlotRing(std::size_t first, std::size_t depth);
  /// The slot for the next sample.
  std::size_t take();
  std::size_t first() const { return first_; }
  std::size_t end() const { return first_ + depth_; }

 private:
  std::size_t first_ = 0, depth_ = 1;
  std::uint64_t next_ = 0;
};

}  // namespace orcamesh::world
