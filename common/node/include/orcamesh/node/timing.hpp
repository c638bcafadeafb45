#pragma once
// The control path's timing contract: every number about time that one on-board service
// assumes of another, in one place, with its ordering checked at compile time.
//
// A drone's control path, and what each service does when its input stops:
//
//   estimator (--states-on frames) publishes on odometry once no frame was applied for
//       kFramesMissingAfter_s (3 camera periods at 30 Hz), so the avoidance keeps receiving
//       states while the detector is gone;
//   avoidance decides on its own once no relative state arrived for kDecideAloneAfter_s, so a
//       dead estimator turns into (hover) commands, not silence;
//   every control-path reader's DDS deadline is kControlDeadline_s: the miss wakes the
//       service, whose node then decides from its own clock;
//   avoidance hovers once its newest relative states are older than kRelativeStaleHover_s
//       (avoidance::Params::relative_deadline_s), or its odometry older than
//       kOdometryStaleHover_s;
//   the vehicle (flight controller, the simulator) hovers once its newest command is older
//       than kVehicleCommandTimeout_s (world dynamics.command_timeout_s).
//
// The ordering that makes this safe, strictly increasing:
//   frames fallback < decide alone < reader deadline <= relative hover < vehicle timeout.
//   - fallback < decide alone: a detector drop-out never makes the avoidance decide alone
//     (a second decision per frame, the 33 Hz of a 30 Hz path);
//   - decide alone < reader deadline: the avoidance commands before its own deadline fires;
//   - relative hover < vehicle timeout: the avoidance's hover command reaches the vehicle
//     before the vehicle's own timeout would stop it anyway.
// Runtime parameters of the nodes (NodeTiming below) are validated against the same order.
//
// Stamps from other processes are untrusted. A node drops (and counts) a sample whose stamp
// is more than kMaxStampAhead_s ahead of its own clock or more than kMaxStampAge_s behind
// it. The node's clock is the caller's (wall time in a service, simulated time in the trial
// runner), never an input's stamp: no sample can drag it forward.
//   kMaxStampAhead_s: well above the clock offset of hosts synchronised over a LAN (NTP or
//   PTP: below 10 ms) and the sim's stamping (measurement time, never ahead of the wall);
//   far below the 60 s or 2^31 s of a broken or hostile writer.
//   kMaxStampAge_s: a control-path sample this old is useless (every consumer's stale bound
//   is shorter); a replay of old samples is refused before it reaches a core.

#include <cstdint>
#include <optional>

namespace orcamesh::node::timing {

/// The camera period the defaults are written for (the paper's AR.Drone: 30 Hz), s.
inline constexpr double kNominalCameraPeriod_s = 1.0 / 30.0;
/// estimator --states-on frames: odometry publishes states once no frame came for this, s.
inline constexpr double kFramesMissingAfter_s = 3.0 * kNominalCameraPeriod_s;
/// avoidance: decides on its own after this long without relative states, s.
inline constexpr double kDecideAloneAfter_s = 0.15;
/// DDS deadline of every control-path reader (detections, odometry, relative_states,
/// preferred_velocity, cmd_velocity at the estimator), s. Writers offer kWriterDeadline_s.
inline constexpr double kControlDeadline_s = 0.2;
/// What every control-path writer offers (DDS refuses a reader that asks for less), s.
inline constexpr double kWriterDeadline_s = 0.1;
/// estimator: relative_states are withheld once the newest odometry is older than this, s.
inline constexpr double kOdometryLostAfter_s = kControlDeadline_s;
/// avoidance: hover once odometry is older than this (avoidance::Params default), s.
inline constexpr double kOdometryStaleHover_s = 0.2;
/// avoidance: hover once relative states are older than this (avoidance::Params default), s.
inline constexpr double kRelativeStaleHover_s = 0.3;
/// avoidance: hover once the pilot's preferred velocity is older than this, s.
inline constexpr double kPreferredStaleHover_s = 0.3;
/// The vehicle hovers once its newest command is older than this (world default), s.
inline constexpr double kVehicleCommandTimeout_s = 0.5;
/// Stamps further ahead of the receiver's clock are dropped, s.
inline constexpr double kMaxStampAhead_s = 0.5;
/// Stamps further behind the receiver's clock are dropped, s.
inline constexpr double kMaxStampAge_s = 1.0;
/// detector: an image older than this when taken is not worth detecting (the estimator
/// refuses detections older than its max_sample_lag_s, 0.1 s, behind its filter time), s.
inline constexpr double kMaxImageAge_s = 0.1;

static_assert(kFramesMissingAfter_s < kDecideAloneAfter_s, "fallback must come before deciding alone");
static_assert(kDecideAloneAfter_s < kControlDeadline_s, "decide alone before the reader deadline fires");
static_assert(kWriterDeadline_s < kControlDeadline_s, "readers must request no less than writers offer");
static_assert(kControlDeadline_s <= kRelativeStaleHover_s, "hover on stale states no earlier than the deadline");
static_assert(kOdometryLostAfter_s <= kRelativeStaleHover_s, "withheld states reach the avoidance's hover");
static_assert(kRelativeStaleHover_s < kVehicleCommandTimeout_s, "the hover command beats the vehicle's timeout");
static_assert(kPreferredStaleHover_s < kVehicleCommandTimeout_s, "the hover command beats the vehicle's timeout");
static_assert(kMaxImageAge_s < kMaxStampAge_s && kMaxStampAhead_s < kMaxStampAge_s, "stamp bounds ordered");

/// The same contract with run-time values (a scenario may change rates and deadlines).
struct NodeTiming {
  double frames_missing_after_s = kFramesMissingAfter_s;
  double decide_alone_after_s = kDecideAloneAfter_s;
  double control_deadline_s = kControlDeadline_s;
  double relative_stale_hover_s = kRelativeStaleHover_s;
  double vehicle_command_timeout_s = kVehicleCommandTimeout_s;
  double max_stamp_ahead_s = kMaxStampAhead_s;
  double max_stamp_age_s = kMaxStampAge_s;

  /// Throws std::invalid_argument naming the field when a value is not finite and positive
  /// or the ordering above does not hold.
  void validate() const;
};

/// Where a stamp lies against the receiver's clock.
enum class StampCheck { kOk, kAhead, kTooOld, kNotFinite };

/// kNotFinite for a NaN or infinite stamp, kAhead when stamp_s > now_s + max_ahead_s, kTooOld
/// when stamp_s < now_s - max_age_s, else kOk.
StampCheck check_stamp(double stamp_s, double now_s, double max_ahead_s, double max_age_s);

/// check_stamp against t's bounds, counting a refusal in `ahead` (kAhead) or `old` (kTooOld,
/// kNotFinite). True when the stamp is admitted.
bool admit_stamp(double stamp_s, double now_s, const NodeTiming& t, std::uint64_t& ahead, std::uint64_t& old);

/// A node's own clock: the newest now_s it was given (one that steps back is held, so nothing
/// in a node goes backwards), and when it saw its first input.
class NodeClock {
 public:
  /// The node's time after being told now_s.
  double advance(double now_s);
  std::optional<double> first_s() const { return first_s_; }

 private:
  std::optional<double> now_s_, first_s_;
};

}  // namespace orcamesh::node::timing
