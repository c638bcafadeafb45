#include "orcamesh/gamepad/gamepad.hpp"

#include <stdexcept>

#include <SDL.h>

namespace orcamesh::gamepad {

struct GamepadPilot::Impl {
  SDL_Joystick* joystick = nullptr;
};

GamepadPilot::GamepadPilot(const world::PilotSpec& spec, AxisMap map)
    : impl_(std::make_unique<Impl>()), spec_(spec), map_(map) {
  if (SDL_InitSubSystem(SDL_INIT_JOYSTICK) != 0) {
    throw std::runtime_error(std::string("gamepad: SDL joystick subsystem: ") + SDL_GetError());
  }
  const int count = SDL_NumJoysticks();
  if (spec.device_index >= count) {
    SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
    throw std::runtime_error("gamepad: device_index " + std::to_string(spec.device_index) + " but " +
                             std::to_string(count) + " joystick(s) found");
  }
  impl_->joystick = SDL_JoystickOpen(spec.device_index);
  if (!impl_->joystick) {
    const std::string err = SDL_GetError();
    SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
    throw std::runtime_error("gamepad: cannot open device " + std::to_string(spec.device_index) + ": " + err);
  }
  const char* n = SDL_JoystickName(impl_->joystick);
  name_ = n ? n : "unnamed joystick";
}

GamepadPilot::~GamepadPilot() {
  if (impl_ && impl_->joystick) SDL_JoystickClose(impl_->joystick);
  SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
}

world::Vec3 GamepadPilot::preferred_velocity(const world::PilotView&) {
  SDL_JoystickUpdate();
  if (!SDL_JoystickGetAttached(impl_->joystick)) return world::Vec3::Zero();
  const int axes = SDL_JoystickNumAxes(impl_->joystick);
  auto read = [&](int axis, bool invert) {
    if (axis < 0 || axis >= axes) return 0.0;
    const double v = SDL_JoystickGetAxis(impl_->joystick, axis) / 32767.0;
    return invert ? -v : v;
  };
  world::StickAxes sticks;
  sticks.forward = read(map_.forward_axis, map_.invert_forward);
  sticks.left = read(map_.left_axis, map_.invert_left);
  sticks.up = read(map_.up_axis, map_.invert_up);
  return world::velocity_from_sticks(sticks, spec_);
}

}  // namespace orcamesh::gamepad
