#pragma once
// What a reader refuses at reception for its stamp, and how many samples a participant's
// readers refused in all.
//
// A node (common/node) judges each stamp against its own clock when it takes a sample. A reader
// that hands samples over through a latest-only slot (mesh::Latest: the detector's image, the
// pilot's motion capture, the simulator's commands) loses the sample a newer one displaces, so a
// peer sending samples with hostile stamps faster than the genuine writer would starve the
// service of genuine ones if the stamp were judged only at the take. Such readers, and observers
// that keep every sample (the logger), refuse those stamps at reception with stamp_guard: the
// refusal is the reader's (EndpointStats::rejected, last_rejection; the service's counters line
// says rejected_samples=N), and a refused sample never reaches the slot.

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "orcamesh/mesh/events.hpp"
#include "orcamesh/mesh/time.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::mesh {

/// A ReaderHandlers::validate hook for a message with header().stamp(): refuses a sample whose
/// stamp is more than max_ahead_s ahead of `now_s()` at reception or more than max_age_s behind
/// it (wire::check_stamp_against_clock; max_age_s infinite: no age bound). `now_s` is the
/// receiver's clock in the stamps' time base (default: this host's wall clock); it runs on the
/// reader's DDS thread, so it must be cheap and thread-safe (an atomic load). Throws
/// std::invalid_argument when max_ahead_s is not finite and >= 0 or max_age_s is not >= 0.
template <class Msg>
std::function<std::optional<std::string>(const Msg&)> stamp_guard(
    double max_ahead_s, double max_age_s = std::numeric_limits<double>::infinity(),
    std::function<double()> now_s = &wall_now_s) {
  if (!std::isfinite(max_ahead_s) || max_ahead_s < 0.0) {
    throw std::invalid_argument("stamp_guard: max_ahead_s must be finite and >= 0");
  }
  if (!(max_age_s >= 0.0)) throw std::invalid_argument("stamp_guard: max_age_s must be >= 0");
  if (!now_s) throw std::invalid_argument("stamp_guard: no clock");
  return [max_ahead_s, max_age_s, now = std::move(now_s)](const Msg& m) {
    return wire::check_stamp_against_clock(m.header().stamp(), now(), max_ahead_s, max_age_s);
  };
}

/// The samples refused by the readers among `endpoints` (built-in checks and services' hooks,
/// stamp_guard included), summed: a participant's stats().
std::uint64_t rejected_samples(const std::vector<EndpointStats>& endpoints);

}  // namespace orcamesh::mesh
