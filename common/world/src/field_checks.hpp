#pragma once
// The scenario readers' checks, naming the field in the std::invalid_argument they throw
// (scenario.cpp, rig.cpp). Internal to orcamesh::world_scenario.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace orcamesh::world::detail {

inline void check(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw std::invalid_argument(field + ": " + reason);
}

inline void in_range(double v, double lo, double hi, const std::string& field, bool open_lo = false) {
  std::ostringstream os;
  os << "must be in " << (open_lo ? "(" : "[") << lo << ", " << hi << "], got " << v;
  check(std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi, field, os.str());
}

}  // namespace orcamesh::world::detail
