#pragma once
// The estimator service's endpoints and loop (orcamesh_estimator's, linked only by it): the
// readers hand their samples to one worker through an inbox, the worker decodes them (wire),
// gives them to node::EstimatorNode on the wall clock, and writes the states it publishes.
//
//   reads  rt/<drone>/detections      orcamesh_msgs/Detections     control  (each detection names its drone)
//          rt/<drone>/odometry        nav_msgs/Odometry            sensor
//          rt/<drone>/cmd_velocity    geometry_msgs/TwistStamped   control  (v_i*, the model's input)
//   writes rt/<drone>/relative_states orcamesh_msgs/RelativeStates control
// A deadline miss only wakes the worker; the node decides from its clock.

#include <cstdint>
#include <string>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/counters.hpp"
#include "orcamesh/node/estimator_node.hpp"

namespace orcamesh::estimator_service {

struct LoopCounters {
  std::uint64_t refused_decode = 0;    ///< samples the wire decode refused
  std::uint64_t written = 0;           ///< relative_states written
  std::uint64_t write_failures = 0;
  std::uint64_t inbox_dropped = 0;     ///< samples the full inbox dropped
  std::uint64_t rejected_samples = 0;  ///< samples the readers' validators refused
  /// The fields in the counters line's order; tracks_now: the estimator's tracks at the stop.
  void add_to(node::CountersLine& line, std::size_t tracks_now) const;
};

/// Creates the endpoints on `participant` (the drone's namespace), runs `est` until `stop`,
/// closes them and returns the counters.
LoopCounters run_estimator(node::EstimatorNode& est, mesh::Participant& participant, const std::string& drone,
                           const mesh::ShutdownSignal& stop);

/// The tracks at the stop on stdout, one line each (for a person; tests read them too):
///   track <drone> p_rel=x,y,z v_rel=x,y,z tracked=0|1 age_s=a
void print_tracks(const node::EstimatorNode& est);

}  // namespace orcamesh::estimator_service
