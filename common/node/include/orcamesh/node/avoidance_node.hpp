#pragma once
// The avoidance service's decisions about time, DDS-free: when to decide, which samples to
// refuse for their stamps, when an input counts as lost. The service shell (orcamesh_avoidance)
// and the in-process trial runner both run this node; the shell only converts messages,
// gives the node its clock (wall time) and writes what the node returns.
//
// When it decides:
//   - on every relative-states sample the node accepts (the estimator's update rate);
//   - on its own (poll) once no decision was made for decide_alone_after_s (0.15 s): a dead or
//     hung estimator turns into hover commands, not silence. It then decides every
//     decide_alone_after_s until states return.
// Every decision is avoidance::AvoidanceCore::update(now_s): the core's failsafes hover on a
// preferred velocity, odometry or relative states older than its deadlines (see
// avoidance.hpp), so "lost input -> hover" is decided by the same core in both runners.
//
// Samples refused before the core (counted, never commanded):
//   - a stamp ahead of now_s by more than max_stamp_ahead_s, or behind it by more than
//     max_stamp_age_s (timing.hpp); the node's clock is now_s alone, so no input moves it;
//   - a stamp older than the newest accepted sample of its kind (out of order; the core also
//     refuses these and counts them there).
// Lost inputs: an input whose newest accepted sample arrived more than control_deadline_s
// before now_s is "lost"; the change (lost / back) is reported once per episode, for the
// shell's log.
//
// Active perception (avoidance/gaze.hpp, off by default): every decision also carries a
// yaw-rate command from avoidance::Gaze, on the newest heading the odometry gave (on_odometry's
// yaw_rad), the pilot's preferred velocity and the newest accepted relative states; 0 while
// gaze is off, before any heading, or while odometry is lost.
//
// Thread-compatible; the shell calls it from its one worker thread. now_s must not go
// backwards between calls (a clock that does is clamped to the newest now_s seen).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/avoidance/gaze.hpp"
#include "orcamesh/node/timing.hpp"

namespace orcamesh::node {

struct AvoidanceNodeParams {
  avoidance::Params core;
  avoidance::GazeParams gaze;  ///< active perception; disabled by default
  timing::NodeTiming timing;
  /// Throws std::invalid_argument naming the field (the core's, the contract's, and
  /// decide_alone_after_s < core.relative_deadline_s).
  void validate() const;
};

enum class DecisionCause {
  kRelativeStates,  ///< a relative-states sample was accepted
  kAlone,           ///< nothing for decide_alone_after_s (poll)
};

/// One of the node's inputs, for the lost / back reports.
enum class AvoidanceInput { kOdometry, kPreferred, kRelativeStates };

struct InputChange {
  AvoidanceInput input;
  bool lost = false;  ///< true: lost now; false: back
};

struct AvoidanceOutput {
  DecisionCause cause = DecisionCause::kRelativeStates;
  /// The measurement time of the data decided on, what cmd_velocity and status are stamped
  /// with (every sample carries the time its data was measured): the relative states' stamp
  /// (never later than the node's clock), or the node's clock for a decision alone. The
  /// vehicle ages the command from it (image capture -> actuation).
  double stamp_s = 0.0;
  avoidance::Decision decision;  ///< what to command (cmd_velocity) and report (status); decided at now_s
  /// Yaw-rate command (rad/s about world z; cmd_velocity's angular.z) and why (gaze.hpp).
  double yaw_rate_radps = 0.0;
  avoidance::GazeMode gaze = avoidance::GazeMode::kOff;
};

/// Every count of the node, with the core's. Printed by the service as its final line.
struct AvoidanceNodeCounters {
  std::uint64_t odometry_in = 0, preferred_in = 0, states_in = 0;  ///< every call, taken or not
  std::uint64_t decisions_on_states = 0;  ///< one per accepted relative-states sample
  std::uint64_t decisions_alone = 0;      ///< poll() decisions
  /// Of those, the ones followed by relative states again: made in a gap of the states
  /// within a flight, not before the first or after the last (start-up, shutdown).
  std::uint64_t decisions_alone_between_states = 0;
  std::uint64_t dropped_stamp_ahead = 0;  ///< any input, stamp too far ahead of the clock
  std::uint64_t dropped_stamp_old = 0;    ///< any input, stamp too far behind (or not finite)
  std::uint64_t dropped_by_core = 0;      ///< refused by AvoidanceCore (bad values, out of order)
  std::uint64_t lost_episodes = 0;        ///< inputs that became lost (all three)
  avoidance::Counters core;
};

class AvoidanceNode {
 public:
  /// Throws std::invalid_argument for bad params.
  explicit AvoidanceNode(AvoidanceNodeParams params);

  /// Own velocity (world-aligned) and, when known, the heading estimate (rad, world z) of the
  /// same sample, received at now_s. True when the core took it.
  bool on_odometry(const avoidance::VelocitySample& own, double now_s, std::optional<double> yaw_rad = std::nullopt);
  /// The pilot's preferred velocity, received at now_s. True when the core took it.
  bool on_preferred(const avoidance::VelocitySample& preferred, double now_s);
  /// The estimator's states, received at now_s: a decision when accepted.
  std::optional<AvoidanceOutput> on_relative_states(const avoidance::RelativeStates& states, double now_s);
  /// Call at least every decide_alone_after_s / 2 (and on every deadline miss): a decision
  /// when the node must decide on its own, also updates the lost / back reports.
  std::optional<AvoidanceOutput> poll(double now_s);
  /// When poll() would next decide (for the shell's wait), s; nullopt before any input.
  std::optional<double> next_decision_due_s() const;

  /// Lost / back changes since the last call (each once), in the order they happened.
  std::vector<InputChange> take_input_changes();

  const AvoidanceNodeParams& params() const { return params_; }
  /// The gaze as of the last decision (for logs and tests: which cameras it takes as blind).
  const avoidance::Gaze& gaze() const { return gaze_; }
  AvoidanceNodeCounters counters() const;

 private:
  bool stamp_ok(double stamp_s, double now_s);
  double clock(double now_s);
  AvoidanceOutput decide(DecisionCause cause, double now_s, double data_stamp_s);
  void track_lost(double now_s);

  AvoidanceNodeParams params_;
  avoidance::AvoidanceCore core_;
  avoidance::Gaze gaze_;
  std::optional<double> yaw_rad_;        // heading of the newest accepted odometry
  avoidance::RelativeStates states_;     // newest accepted states (for the gaze)
  AvoidanceNodeCounters counters_;
  timing::NodeClock clock_;
  std::optional<double> last_decision_s_;  // clock of the newest decision
  std::optional<double> arrived_s_[3];     // clock of the newest accepted sample per input
  bool lost_[3] = {false, false, false};
  std::uint64_t alone_since_states_ = 0;   // alone decisions since the newest accepted states
  std::vector<InputChange> changes_;
};

const char* to_string(AvoidanceInput input);
const char* to_string(DecisionCause cause);

}  // namespace orcamesh::node
