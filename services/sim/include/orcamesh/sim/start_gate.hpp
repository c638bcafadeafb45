#pragma once
// The world's start gate: the simulator holds its clock at zero, publishing nothing, until the
// participants a flight needs have joined the mesh, so that every drone's services see the
// world from its first frame and every pilot's time starts with the world's (a scripted pilot
// counts its start_time_s from the first frame it sees: a pilot that joined 0.7 s late would
// set off 0.7 s after the other, and the encounter would not be the scenario's). The in-process
// runner starts everything at time zero; with the gate the mesh does too.
//
// What is needed (any subset, --start-gate drones,pilots,logger):
//   drones  every cooperative drone's detector reading rt/<d>/camera/image, estimator reading
//           rt/<d>/odometry, and avoidance writing rt/<d>/cmd_velocity
//   pilots  every drone's pilot reading rt/world/mocap
//   logger  the ground-truth logger reading rt/world/mocap
// Participants are recognised by their certified identity with DDS Security ("drone1.detector"),
// else by their name ("drone1/detector"). Only endpoints that match the simulator's own are
// asked for, so the simulator sees them in discovery under any permissions. An endpoint that
// is discovered is matched by the simulator at once (same QoS everywhere); the gate then
// waits kSettle_s more so that the other side has matched the simulator's writers too.
//
// This is a start-up aid for experiments, not a safety rule: after the timeout the world starts
// anyway, saying what is missing.

#include <string>
#include <string_view>
#include <vector>

#include "orcamesh/mesh/discovery.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::mesh {
class Participant;
class ShutdownSignal;
}  // namespace orcamesh::mesh

namespace orcamesh::sim {

/// After the last needed endpoint appears: time for the other side's matching, s.
inline constexpr double kSettle_s = 0.5;

struct StartGateNeeds {
  bool drones = false;
  bool pilots = false;
  bool logger = false;
  bool any() const { return drones || pilots || logger; }
};

/// "drones,pilots,logger" in any order and subset; "" or "none": nothing. Throws
/// std::invalid_argument naming the unknown item ("--start-gate: unknown item 'x' ...").
StartGateNeeds parse_start_gate_needs(std::string_view list);

/// What is still missing in `graph` for `scenario`, one text per endpoint, e.g.
/// "drone1/detector reading rt/drone1/camera/image"; empty when the world may start.
std::vector<std::string> missing_for_start(const world::Scenario& scenario, const StartGateNeeds& needs,
                                           const mesh::DiscoveryGraph& graph);

/// Waits (polling the participant's discovery) until nothing is missing, then kSettle_s, or until
/// `timeout_s` or `stop`. Logs what it waits for and how it ended. Returns the seconds waited.
double wait_for_start(mesh::Participant& participant, const world::Scenario& scenario, const StartGateNeeds& needs,
                      double timeout_s, const mesh::ShutdownSignal& stop);

}  // namespace orcamesh::sim
