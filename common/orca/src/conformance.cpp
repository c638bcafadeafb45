#include "orcamesh/orca/conformance.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace orcamesh::orca {

namespace {

std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    if (!cell.empty() && cell.back() == '\r') {
      cell.pop_back();
    }
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') {
    cells.emplace_back();
  }
  return cells;
}

class Row {
 public:
  Row(const std::map<std::string, std::string>& cols, std::size_t line) : cols_(cols), line_(line) {}
  double number(const std::string& name) const {
    const std::string& text = cell(name);
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      fail(name, "not a number: '" + text + "'");
    }
    return x;
  }
  const std::string& cell(const std::string& name) const {
    const auto it = cols_.find(name);
    if (it == cols_.end()) {
      fail(name, "missing column");
    }
    return it->second;
  }
  [[noreturn]] void fail(const std::string& name, const std::string& why) const {
    throw std::runtime_error("conformance CSV line " + std::to_string(line_) + ", column " + name + ": " + why);
  }

 private:
  const std::map<std::string, std::string>& cols_;
  std::size_t line_;
};

}  // namespace

std::vector<ConformanceCase> read_conformance_csv(std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) {
    throw std::runtime_error("conformance CSV: empty input (a header is required)");
  }
  const std::vector<std::string> header = split_row(line);
  std::vector<ConformanceCase> cases;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") {
      continue;
    }
    const std::vector<std::string> cells = split_row(line);
    ConformanceCase c;
    for (std::size_t i = 0; i < header.size(); ++i) {
      c.columns[header[i]] = i < cells.size() ? cells[i] : std::string();
    }
    const Row r(c.columns, line_no);
    c.case_id = r.cell("case_id");
    c.params.time_step_s = r.number("time_step");
    SimAgent& a = c.agent;
    a.position_m = Vec3(r.number("px"), r.number("py"), r.number("pz"));
    a.velocity_mps = Vec3(r.number("vx"), r.number("vy"), r.number("vz"));
    a.preferred_velocity_mps = Vec3(r.number("pref_vx"), r.number("pref_vy"), r.number("pref_vz"));
    const double radius = r.number("radius");
    a.shape = {radius, radius};
    a.max_speed_mps = r.number("max_speed");
    a.time_horizon_s = r.number("time_horizon");
    a.neighbor_dist_m = r.number("neighbor_dist");
    const double k = r.number("max_neighbors");
    if (!(k >= 0.0 && k <= 1e6)) {
      r.fail("max_neighbors", "must be in [0, 1e6]");
    }
    a.max_neighbors = static_cast<std::size_t>(k);
    const double n = r.number("n_neighbors");
    if (!(n >= 0.0 && n <= 10.0) || n != static_cast<double>(static_cast<int>(n))) {
      r.fail("n_neighbors", "must be an integer in [0, 10]");
    }
    for (int j = 1; j <= static_cast<int>(n); ++j) {
      std::string p = "n";
      p += std::to_string(j);
      p += '_';
      SimAgent o;
      o.position_m = Vec3(r.number(p + "px"), r.number(p + "py"), r.number(p + "pz"));
      o.velocity_mps = Vec3(r.number(p + "vx"), r.number(p + "vy"), r.number(p + "vz"));
      const double rj = r.number(p + "radius");
      o.shape = {rj, rj};
      c.others.push_back(o);
    }
    cases.push_back(std::move(c));
  }
  return cases;
}

Outcome run_conformance_case(const ConformanceCase& c) {
  Simulation sim(c.params);
  sim.add_agent(c.agent);
  for (const SimAgent& o : c.others) {
    sim.add_agent(o);
  }
  sim.build_index();
  Outcome out;
  sim.compute(0, out);
  return out;
}

}  // namespace orcamesh::orca
