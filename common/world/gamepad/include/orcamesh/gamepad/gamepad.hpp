#pragma once
// A real gamepad or joystick as a pilot, through SDL2 (the only SDL user of the project).
// The stick mapping itself is world::velocity_from_sticks (tested in the world core).
//
// Axes (SDL joystick axis numbers, as most USB gamepads report them): axis 1 (left stick
// vertical, pushed up = negative in SDL) -> forward (+x world), axis 0 (left stick
// horizontal, right = positive) -> left (+y) negated, axis 4 (right stick vertical) -> up.
// Missing axes read as zero. A gamepad that disconnects gives zero (hover).

#include <memory>
#include <string>

#include "orcamesh/world/pilot.hpp"

namespace orcamesh::gamepad {

struct AxisMap {
  int forward_axis = 1;
  int left_axis = 0;
  int up_axis = 4;
  bool invert_forward = true;  // SDL: stick up is negative
  bool invert_left = true;     // SDL: stick right is positive
  bool invert_up = true;
};

class GamepadPilot : public world::Pilot {
 public:
  /// Opens SDL joystick spec.device_index; throws std::runtime_error naming the reason when
  /// SDL or the device is unavailable.
  explicit GamepadPilot(const world::PilotSpec& spec, AxisMap map = {});
  ~GamepadPilot() override;
  GamepadPilot(const GamepadPilot&) = delete;
  GamepadPilot& operator=(const GamepadPilot&) = delete;

  /// Polls the device; the view is not used (a person looks at the real scene).
  world::Vec3 preferred_velocity(const world::PilotView& view) override;
  /// Name SDL reports for the device.
  const std::string& device_name() const { return name_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  world::PilotSpec spec_;
  AxisMap map_;
  std::string name_;
};

}  // namespace orcamesh::gamepad
