#pragma once
// Time stamps: builtin_interfaces::msg::Time <-> double seconds (the cores' clock). The
// conversions live in orcamesh/wire/time.hpp (the one place; see there for what throws and
// what never does); this header keeps their mesh:: names and adds the wall clock.

#include "builtin_interfaces/msg/Time.h"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::mesh {

/// sec + nanosec * 1e-9; never throws (wire::to_seconds).
using wire::to_seconds;
/// For senders; throws std::invalid_argument outside [0, 2^31) s (wire::from_seconds).
using wire::from_seconds;
/// For receive paths: std::nullopt instead of throwing (wire::try_from_seconds).
using wire::try_from_seconds;

/// Wall clock (system_clock) now, seconds since the Unix epoch.
double wall_now_s();
builtin_interfaces::msg::Time wall_now();

}  // namespace orcamesh::mesh
