#pragma once
// Pilots: the paper's human operators, who set each drone's preferred velocity.
//
// Pilots are world-side, not drone processes: a human operator watches the real world (here:
// the true state, e.g. the motion-capture frame) and moves the sticks. A pilot never sees a
// drone's estimates. What the drone does with the preferred velocity (avoid or not) is the
// drone's business.
//
// Human model shared by the scripted pilots: the operator acts on what they saw
// reaction_time_s ago (the intent is delayed), adds stick jitter (an Ornstein-Uhlenbeck
// velocity per axis, jitter_sigma_mps, jitter_time_s), and holds the vehicle at hover (zero)
// before start_time_s. All randomness comes from the pilot's seed. The jitter is a process of
// the pilot's time on a fixed grid (kJitterStep_s): its value at time t is the same whenever,
// and however often, the pilot is asked (a view lost or late changes nothing after it).

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <vector>

#include "orcamesh/world/scenario.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::world {

/// What an operator sees: the true world at time t_s (index = drone index).
struct PilotView {
  double t_s = 0.0;
  const std::vector<MocapFrame::Body>* bodies = nullptr;
};

class Pilot {
 public:
  virtual ~Pilot() = default;
  /// Preferred velocity (world frame, m/s) at view.t_s. Calls must have non-decreasing t_s.
  /// Never returns a non-finite vector (a bad view yields zero).
  virtual Vec3 preferred_velocity(const PilotView& view) = 0;
};

/// The jitter's time step (s): its Ornstein-Uhlenbeck process advances on this grid.
inline constexpr double kJitterStep_s = 0.01;

/// Base of the scripted human pilots: reaction delay, jitter, start time.
class HumanPilot : public Pilot {
 public:
  HumanPilot(const PilotSpec& spec, std::size_t self_index, std::uint64_t seed);
  Vec3 preferred_velocity(const PilotView& view) final;

 protected:
  /// What the operator wants to do given the world they see now (no delay or jitter).
  virtual Vec3 intent(const PilotView& view) = 0;
  /// Vertical correction towards the held altitude (clamped to 0.3 m/s).
  double altitude_hold(double z_m) const;
  const PilotSpec& spec() const { return spec_; }
  std::size_t self() const { return self_; }
  double held_altitude_m_ = -1.0;

 private:
  PilotSpec spec_;
  std::size_t self_;
  std::mt19937_64 rng_;
  Vec3 jitter_{0.0, 0.0, 0.0};
  std::int64_t jitter_steps_ = 0;  // grid steps the jitter has advanced
  std::deque<std::pair<double, Vec3>> history_;  // (time seen, intent)
};

/// Flies a constant direction at speed_mps (head-on: +-x; crossing: at an angle), holding
/// altitude. Never steers back onto its line: the paper's operators pushed the stick forward
/// and let ORCA deviate.
class StraightPilot : public HumanPilot {
 public:
  using HumanPilot::HumanPilot;

 protected:
  Vec3 intent(const PilotView& view) override;
};

/// Steers at the target drone (its position plus lead_time_s times its velocity), at
/// speed_mps, holding altitude towards the target's.
class MaliciousPilot : public HumanPilot {
 public:
  MaliciousPilot(const PilotSpec& spec, std::size_t self_index, std::size_t target_index, std::uint64_t seed);

 protected:
  Vec3 intent(const PilotView& view) override;

 private:
  std::size_t target_;
};

/// Leaves the sticks alone: zero preferred velocity (the AR.Drone hovers in place).
class StationaryPilot : public Pilot {
 public:
  Vec3 preferred_velocity(const PilotView&) override { return Vec3::Zero(); }
};

/// Stick-to-velocity mapping of a gamepad (the SDL part lives in orcamesh::gamepad).
/// Axes are normalised to [-1, 1]: `forward` (stick up = +1), `left`, `up`. World frame:
/// forward = +x, left = +y, up = +z (the operator stands facing +x, as in the paper's lab).
struct StickAxes {
  double forward = 0.0;
  double left = 0.0;
  double up = 0.0;
};
/// Dead zone (rescaled so the output is continuous), expo blend x -> (1-e) x + e x^3, then
/// scaling to max_speed_mps (horizontal, norm clamped) and max_vz_mps. Non-finite axes -> 0.
Vec3 velocity_from_sticks(const StickAxes& axes, const PilotSpec& spec);

/// The scripted pilot of drone `self_index` of a scenario (straight, malicious, stationary).
/// Throws std::invalid_argument for a gamepad spec (use orcamesh::gamepad).
std::unique_ptr<Pilot> make_scripted_pilot(const Scenario& scenario, std::size_t self_index);

}  // namespace orcamesh::world
