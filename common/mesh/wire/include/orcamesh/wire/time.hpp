#pragma once
// Time stamps: builtin_interfaces::msg::Time <-> double seconds (the cores' clock), the one
// place of this conversion (orcamesh/mesh/time.hpp forwards here).
//
// A valid stamp has sec >= 0 and nanosec < 1e9 (the mesh's validator refuses others). A double
// holds about 0.24 us at today's wall-clock seconds (~1.7e9 s), so a Time that went through a
// double comes back within 0.12 us; to_seconds of it gives the same double again.
//
// Senders and receivers differ. A sender's own stamp that does not fit is its own bug:
// from_seconds throws. A receiver's input is untrusted: decode_stamp and try_from_seconds
// never throw and return std::nullopt instead.

#include <optional>

#include "builtin_interfaces/msg/Time.h"
#include "orcamesh/wire/decoded.hpp"

namespace orcamesh::wire {

/// sec + nanosec * 1e-9, for any field values (negative sec, nanosec >= 1e9 included): never
/// throws, never overflows; {INT32_MAX, 999999999} gives 2147483648.0 (the nearest double).
double to_seconds(const builtin_interfaces::msg::Time& t) noexcept;

/// For senders: the stamp nearest to t_s (to the nanosecond). Throws std::invalid_argument
/// for a non-finite t_s or one outside [0, 2^31) s.
builtin_interfaces::msg::Time from_seconds(double t_s);

/// For receive paths: as from_seconds, or std::nullopt for a non-finite t_s or one outside
/// [0, 2^31) s. Never throws.
std::optional<builtin_interfaces::msg::Time> try_from_seconds(double t_s) noexcept;

/// Why a stamp is malformed (sec < 0, nanosec >= 1e9), or std::nullopt. `what` names the
/// field in the reason, e.g. "header.stamp".
Rejection check_stamp(const builtin_interfaces::msg::Time& t, const char* what = "stamp");

/// The seconds of a well-formed stamp (check_stamp), else std::nullopt. Never throws.
std::optional<double> decode_stamp(const builtin_interfaces::msg::Time& t) noexcept;

/// Checks a received stamp against the receiver's own clock now_s (seconds, same epoch as the
/// stamps): refused when malformed, more than max_ahead_s ahead of now_s, or more than
/// max_age_s behind it. Never throws.
///
/// The bounds are the receiver's: the control path's are the nodes' timing contract
/// (orcamesh/node/timing.hpp: kMaxStampAhead_s = 0.5 s, kMaxStampAge_s = 1 s; LAN hosts
/// synchronised by NTP or PTP differ by well under 10 ms; an unsynchronised host can be
/// seconds off, and is refused). Only a receiver whose clock runs with the stamps may apply
/// it: the simulator stamps epoch + world time, which equals the wall clock only at
/// --rate-factor 1; at rate factor r its stamps drift from the wall clock by (r - 1) s per
/// second (the pilot clock test runs r = 0.5), so a wall-clock receiver there must take its
/// clock from the sample stream or not check.
Rejection check_stamp_against_clock(const builtin_interfaces::msg::Time& stamp, double now_s, double max_ahead_s,
                                    double max_age_s);

}  // namespace orcamesh::wire
