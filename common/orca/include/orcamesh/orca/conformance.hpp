#pragma once
// Conformance cases in the RVO2-3D comparison CSV format (see issue 2 / README):
//   case_id,time_step,px,py,pz,vx,vy,vz,pref_vx,pref_vy,pref_vz,radius,max_speed,
//   time_horizon,neighbor_dist,max_neighbors,n_neighbors, then for K = 1..10
//   nK_px,nK_py,nK_pz,nK_vx,nK_vy,nK_vz,nK_radius (empty when K > n_neighbors).
// Columns are found by name; others are ignored. Agent 0 is the one whose new velocity is
// computed; the neighbours are spheres with absolute states. Metres, seconds.

#include <istream>
#include <map>
#include <string>
#include <vector>

#include "orcamesh/orca/orca.hpp"
#include "orcamesh/orca/simulation.hpp"

namespace orcamesh::orca {

struct ConformanceCase {
  std::string case_id;
  SolverParams params;  // time_step_s
  SimAgent agent;       // agent 0 (sphere)
  std::vector<SimAgent> others;
  /// Every column of the row by name (so callers can read extra columns, e.g. expected values).
  std::map<std::string, std::string> columns;
};

/// Reads all rows. Throws std::runtime_error naming the line and column on a missing column,
/// a malformed number, or n_neighbors outside [0, 10].
std::vector<ConformanceCase> read_conformance_csv(std::istream& in);

/// Agent 0's ORCA outcome for a case (neighbour selection as in a Simulation).
Outcome run_conformance_case(const ConformanceCase& c);

}  // namespace orcamesh::orca
