#pragma once
// Parameter checks of the avoidance core's validate() functions (internal to the library).

#include <cmath>
#include <stdexcept>
#include <string>

namespace orcamesh::avoidance::detail {

/// Throws std::invalid_argument "<owner>.<field>: must be <rule>, got <value>" unless ok.
inline void require(bool ok, const char* owner, const char* field, const std::string& rule, double value) {
  if (!ok) {
    throw std::invalid_argument(std::string(owner) + "." + field + ": must be " + rule + ", got " +
                                std::to_string(value));
  }
}

/// x finite and in (lo_excl, hi_incl].
inline bool in_range(double x, double lo_excl, double hi_incl) {
  return std::isfinite(x) && x > lo_excl && x <= hi_incl;
}

/// x finite and in [lo, hi].
inline bool in_closed(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

}  // namespace orcamesh::avoidance::detail
