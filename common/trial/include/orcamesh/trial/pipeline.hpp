#pragma once
// One drone's control path in process: the three nodes the mesh's services run
// (node::DetectorNode, node::EstimatorNode, node::AvoidanceNode, built by
// drone::make_node_params exactly as the services build them), with the mesh's delivery
// between them modelled (delivery.hpp):
//
//   image --[image hop]--> detector --(detect_s)--[detections hop]--> estimator   (a detector
//         node per camera of the drone's rig, each frame naming its camera)
//         odometry --[odometry hop]--> estimator, avoidance
//         estimator --[states hop]--> avoidance --[command hop]--> vehicle, estimator
//         pilot --[preferred hop]--> avoidance;   avoidance polled on every step (decide alone)
//
// Every sample is handed to its node at its arrival time, which is also the node's clock: the
// nodes decide about time as they do in the services (same code), on simulated time.
// Thread-compatible: one DroneControlPath per drone per trial; they share nothing.

#include <cstdint>
#include <functional>
#include <optional>
#include <queue>
#include <string>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>

#include "orcamesh/drone/node_params.hpp"
#include "orcamesh/drone/pipeline_config.hpp"
#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/node/avoidance_node.hpp"
#include "orcamesh/node/detector_node.hpp"
#include "orcamesh/node/estimator_node.hpp"
#include "orcamesh/orca/orca.hpp"
#include "orcamesh/trial/delivery.hpp"

namespace orcamesh::trial {

using drone::make_pipeline_params;
using drone::PipelineConfig;
using drone::PipelineParams;

/// What the avoidance decided for one neighbour (what the status topic carries).
struct NeighbourDecision {
  std::string drone;
  orca::Constraint constraint;  ///< u, plane, branch, active, in_velocity_obstacle
  geometry::Vec3 push_mps = geometry::Vec3::Zero();  ///< scoring::correction_push of the plane
};

/// One avoidance decision (the avoidance service's cmd_velocity + status).
struct AvoidanceDecision {
  double stamp_s = 0.0;
  avoidance::Mode mode = avoidance::Mode::kHoverNoPreferred;
  node::DecisionCause cause = node::DecisionCause::kRelativeStates;
  geometry::Vec3 v_preferred_mps = geometry::Vec3::Zero();
  geometry::Vec3 v_command_mps = geometry::Vec3::Zero();
  bool feasible = false;
  std::vector<NeighbourDecision> neighbours;
};

/// What one drone's control path produced during a delivery (what the logger would record).
struct ControlPathEvents {
  struct Estimate {
    estimation::Snapshot states;
    std::vector<bool> measured;  ///< per track: updated by a detection since the last publication
  };
  std::vector<vision::DetectionFrame> frames;
  std::vector<Estimate> estimates;
  std::vector<AvoidanceDecision> decisions;
  /// Commands that reached the vehicle: (command stamp, velocity).
  std::vector<std::pair<double, geometry::Vec3>> commands_at_vehicle;
  /// With active yaw (the avoidance node's gaze) only: the same commands' yaw rates, (stamp, rad/s).
  std::vector<std::pair<double, double>> yaw_rates_at_vehicle;
};

class DroneControlPath {
 public:
  /// Throws std::invalid_argument for bad params.
  DroneControlPath(const PipelineParams& params, const drone::NodeParams& nodes, DeliveryParams delivery,
                   std::uint64_t seed);

  /// The sensors and the pilot, stamped with their measurement time (the sim's and the
  /// pilot's stamps), queued for delivery after their hop.
  void image(const cv::Mat& grey, double stamp_s, int camera = 0);
  void odometry(const estimation::OdometrySample& s);
  void preferred(const geometry::Vec3& v_world_mps, double stamp_s);

  /// Delivers every queued sample that arrives at or before t_s, in arrival order (each node
  /// at the arrival time), polls the avoidance at t_s, and returns what happened.
  ControlPathEvents run_until(double t_s);

  const drone::NodeParams& node_params() const { return nodes_; }
  const node::EstimatorNode& estimator() const { return estimator_; }
  const node::AvoidanceNode& avoidance() const { return avoidance_; }
  const node::DetectorNode& detector(std::size_t camera = 0) const {
    return camera == 0 ? detector_ : more_detectors_.at(camera - 1);
  }

 private:
  struct ImageIn { cv::Mat grey; double stamp_s; int camera; };
  struct FrameIn { vision::DetectionFrame frame; };
  struct StatesIn { estimation::Snapshot states; };
  struct CommandAtVehicle { double stamp_s; geometry::Vec3 v; double yaw_rate_radps; };
  struct CommandAtEstimator { double stamp_s; geometry::Vec3 v; };
  struct OdometryAtEstimator { estimation::OdometrySample s; };
  struct OdometryAtAvoidance { avoidance::VelocitySample s; double yaw_rad; };
  struct PreferredIn { avoidance::VelocitySample s; };
  using Payload = std::variant<ImageIn, FrameIn, StatesIn, CommandAtVehicle, CommandAtEstimator, OdometryAtEstimator,
                               OdometryAtAvoidance, PreferredIn>;
  struct Pending {
    double arrival_s;
    std::uint64_t seq;  // FIFO among equal arrival times
    Payload payload;
    bool operator>(const Pending& o) const { return arrival_s != o.arrival_s ? arrival_s > o.arrival_s : seq > o.seq; }
  };

  void send(double arrival_s, Payload p);
  void decided(const node::AvoidanceOutput& out, double now_s, ControlPathEvents& events);
  void deliver(Pending p, ControlPathEvents& events);

  drone::NodeParams nodes_;
  Delivery delivery_;
  node::DetectorNode detector_;
  std::vector<node::DetectorNode> more_detectors_;  // cameras 1, 2, ... of the rig
  node::EstimatorNode estimator_;
  node::AvoidanceNode avoidance_;
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> queue_;
  std::uint64_t seq_ = 0;
  std::vector<std::pair<std::string, std::uint64_t>> updates_;  // per drone: update count at the last publication
  // Per hop, the newest arrival: a hop never reorders (reliable, in-order topics).
  double last_arrival_[8] = {};
};

}  // namespace orcamesh::trial
