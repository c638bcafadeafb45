#pragma once
// Time stamps: builtin_interfaces::msg::Time <-> double seconds (the cores' clock).

#include "builtin_interfaces/msg/Time.h"

namespace orcamesh::mesh {

/// sec + nanosec * 1e-9.
double to_seconds(const builtin_interfaces::msg::Time& t);
/// Rounds to the nearest nanosecond. Throws std::invalid_argument for a non-finite value or
/// one outside [0, 2^31) s.
builtin_interfaces::msg::Time from_seconds(double t_s);
/// Wall clock (system_clock) now, seconds since the Unix epoch.
double wall_now_s();
builtin_interfaces::msg::Time wall_now();

}  // namespace orcamesh::mesh
