#include "orcamesh/world/pilot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orcamesh::world {

HumanPilot::HumanPilot(const PilotSpec& spec, std::size_t self_index, std::uint64_t seed)
    : spec_(spec), self_(self_index), rng_(seed) {
  held_altitude_m_ = spec.altitude_m;
}

double HumanPilot::altitude_hold(double z_m) const {
  if (held_altitude_m_ < 0.0) return 0.0;
  return std::clamp(spec_.altitude_gain_per_s * (held_altitude_m_ - z_m), -0.3, 0.3);
}

Vec3 HumanPilot::preferred_velocity(const PilotView& view) {
  if (!view.bodies || self_ >= view.bodies->size() || !std::isfinite(view.t_s)) return Vec3::Zero();
  const MocapFrame::Body& me = (*view.bodies)[self_];
  if (!me.p_world_m.allFinite()) return Vec3::Zero();
  if (held_altitude_m_ < 0.0) held_altitude_m_ = me.p_world_m.z();  // hold the altitude first seen

  // Jitter: OU per axis (vertical at a third), advanced on its grid up to the view's time (a
  // view more than 10 min on is a new clock: the grid jumps there, drawing nothing).
  const double steps_now = std::floor(std::max(0.0, view.t_s) / kJitterStep_s + 1e-6);
  const auto target = static_cast<std::int64_t>(std::min(steps_now, 1e12));
  if (target - jitter_steps_ > 60000) jitter_steps_ = target;
  if (spec_.jitter_sigma_mps > 0.0 && target > jitter_steps_) {
    const double a = std::exp(-kJitterStep_s / spec_.jitter_time_s);
    const double b = spec_.jitter_sigma_mps * std::sqrt(1.0 - a * a);
    for (; jitter_steps_ < target; ++jitter_steps_) {
      // One distribution per step: its cached second value must not carry across steps.
      std::normal_distribution<double> n(0.0, 1.0);
      jitter_.x() = a * jitter_.x() + b * n(rng_);
      jitter_.y() = a * jitter_.y() + b * n(rng_);
      jitter_.z() = a * jitter_.z() + (b / 3.0) * n(rng_);
    }
  }
  jitter_steps_ = std::max(jitter_steps_, target);

  if (view.t_s < spec_.start_time_s) {
    history_.clear();
    return Vec3::Zero();
  }
  Vec3 now = intent(view);
  if (!now.allFinite()) now = Vec3::Zero();
  history_.emplace_back(view.t_s, now);
  // Reaction: act on the newest intent formed at least reaction_time_s ago.
  const double seen_before = view.t_s - spec_.reaction_time_s;
  while (history_.size() > 1 && history_[1].first <= seen_before + 1e-12) history_.pop_front();
  Vec3 out = Vec3::Zero();
  if (history_.front().first <= seen_before + 1e-12) out = history_.front().second + jitter_;
  if (!out.allFinite()) return Vec3::Zero();
  return out;
}

Vec3 StraightPilot::intent(const PilotView& view) {
  const MocapFrame::Body& me = (*view.bodies)[self()];
  Vec3 v = spec().direction.normalized() * spec().speed_mps;
  v.z() += altitude_hold(me.p_world_m.z());
  return v;
}

MaliciousPilot::MaliciousPilot(const PilotSpec& spec, std::size_t self_index, std::size_t target_index,
                               std::uint64_t seed)
    : HumanPilot(spec, self_index, seed), target_(target_index) {}

Vec3 MaliciousPilot::intent(const PilotView& view) {
  const auto& bodies = *view.bodies;
  if (target_ >= bodies.size()) return Vec3::Zero();
  const MocapFrame::Body& me = bodies[self()];
  const MocapFrame::Body& them = bodies[target_];
  const Vec3 aim = them.p_world_m + spec().lead_time_s * them.v_world_mps;
  Vec3 d = aim - me.p_world_m;
  d.z() = 0.0;
  const double dist = d.norm();
  Vec3 v = dist > 1e-6 ? Vec3(d / dist * spec().speed_mps) : Vec3::Zero();
  // Match the target's height, like an operator lining up on it.
  v.z() = std::clamp(spec().altitude_gain_per_s * (aim.z() - me.p_world_m.z()), -0.3, 0.3);
  return v;
}

Vec3 velocity_from_sticks(const StickAxes& axes, const PilotSpec& spec) {
  auto shape = [&](double x) {
    if (!std::isfinite(x)) return 0.0;
    x = std::clamp(x, -1.0, 1.0);
    const double mag = std::abs(x);
    if (mag <= spec.deadzone) return 0.0;
    const double r = (mag - spec.deadzone) / (1.0 - spec.deadzone);
    const double e = (1.0 - spec.expo) * r + spec.expo * r * r * r;
    return std::copysign(e, x);
  };
  Vec3 v(shape(axes.forward) * spec.max_speed_mps, shape(axes.left) * spec.max_speed_mps,
         shape(axes.up) * spec.max_vz_mps);
  const double h = std::hypot(v.x(), v.y());
  if (h > spec.max_speed_mps) {
    v.x() *= spec.max_speed_mps / h;
    v.y() *= spec.max_speed_mps / h;
  }
  return v;
}

std::unique_ptr<Pilot> make_scripted_pilot(const Scenario& scenario, std::size_t self_index) {
  const DroneSpec& d = scenario.drones.at(self_index);
  const std::uint64_t seed = derive_seed(scenario.seed, 7000 + self_index);
  switch (d.pilot.type) {
    case PilotSpec::Type::straight: return std::make_unique<StraightPilot>(d.pilot, self_index, seed);
    case PilotSpec::Type::malicious:
      return std::make_unique<MaliciousPilot>(d.pilot, self_index, scenario.index_of(d.pilot.target), seed);
    case PilotSpec::Type::stationary: return std::make_unique<StationaryPilot>();
    case PilotSpec::Type::gamepad: break;
  }
  throw std::invalid_argument("drones[" + std::to_string(self_index) +
                              "].pilot.type: gamepad pilots need orcamesh::gamepad");
}

}  // namespace orcamesh::world
