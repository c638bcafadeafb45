#include "orcamesh/observe/stalls.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace orcamesh::observe {

std::vector<Stall> read_stalls(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("stall file " + path + ": cannot be read");
  std::vector<Stall> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (in.eof()) break;  // a last line without its newline: the probe is still writing it
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    Stall s;
    std::string rest;
    if (!(fields >> s.start_s >> s.end_s) || (fields >> rest) || !std::isfinite(s.start_s) ||
        !std::isfinite(s.end_s) || s.end_s < s.start_s) {
      throw std::runtime_error("stall file " + path + " line " + std::to_string(number) +
                               ": expected 'start_s end_s' with start <= end, got '" + line + "'");
    }
    out.push_back(s);
  }
  return out;
}

double stalled_within(const std::vector<Stall>& stalls, double from_s, double to_s) {
  if (!(to_s > from_s)) return 0.0;
  std::vector<Stall> clipped;
  for (const Stall& s : stalls) {
    const double a = std::max(s.start_s, from_s), b = std::min(s.end_s, to_s);
    if (b > a) clipped.push_back({a, b});
  }
  std::sort(clipped.begin(), clipped.end(), [](const Stall& x, const Stall& y) { return x.start_s < y.start_s; });
  double covered = 0.0, reach = from_s;
  for (const Stall& s : clipped) {
    const double a = std::max(s.start_s, reach);
    if (s.end_s > a) covered += s.end_s - a;
    reach = std::max(reach, s.end_s);
  }
  return covered;
}

bool touched_by_stall(const std::vector<Stall>& stalls, double from_s, double to_s) {
  return std::any_of(stalls.begin(), stalls.end(), [&](const Stall& s) { return s.start_s < to_s && s.end_s > from_s; });
}

}  // namespace orcamesh::observe
