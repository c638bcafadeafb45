#pragma once
// The avoidance service's endpoints and loop (orcamesh_avoidance's, linked only by it): the
// readers hand their samples to one worker through an inbox, the worker decodes them (wire)
// and gives them to node::AvoidanceNode on the wall clock, and writes what it decides.
//
//   reads  rt/<drone>/odometry            nav_msgs/Odometry            sensor   own velocity v_i
//          rt/<drone>/preferred_velocity  geometry_msgs/TwistStamped   control  the pilot
//          rt/<drone>/relative_states     orcamesh_msgs/RelativeStates control  the estimator
//   writes rt/<drone>/cmd_velocity        geometry_msgs/TwistStamped   control  safe velocity
//          rt/<drone>/avoidance/status    orcamesh_msgs/AvoidanceStatus status per decision
// A deadline miss only wakes the worker; the node decides from its clock. Malformed samples are
// refused by the mesh's validator or the wire decode, hostile stamps by the node: all counted.

#include <cstdint>
#include <string>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/avoidance_node.hpp"
#include "orcamesh/node/counters.hpp"

namespace orcamesh::avoidance_service {

struct LoopCounters {
  std::uint64_t refused_decode = 0;    ///< samples the wire decode refused
  std::uint64_t commands_written = 0;
  std::uint64_t status_written = 0;
  std::uint64_t write_failures = 0;
  std::uint64_t inbox_dropped = 0;     ///< samples the full inbox dropped
  std::uint64_t rejected_samples = 0;  ///< samples the readers' validators refused
  void add_to(node::CountersLine& line) const;
};

/// Creates the endpoints on `participant` (the drone's namespace), runs `avoid` until `stop`,
/// closes them and returns the counters.
LoopCounters run_avoidance(node::AvoidanceNode& avoid, mesh::Participant& participant, const std::string& drone,
                           const mesh::ShutdownSignal& stop);

}  // namespace orcamesh::avoidance_service
