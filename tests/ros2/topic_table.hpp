#pragma once
// Every rt/ topic of the mesh as a ROS 2 user sees it: its DDS type name, the QoS the mesh's
// writers offer (checked from discovery), the rclcpp QoS profile a ROS 2 node reads it with, and
// the payload check of its type. The client fails on a discovered rt/ topic missing here, so a
// topic added to the mesh is added to this table (and to the README's QoS table) or CI fails.

#include <dds/dds.h>

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace orcamesh::ros2_client {

inline constexpr double kInfinite = std::numeric_limits<double>::infinity();

/// The QoS policies that decide a match, in seconds (kInfinite: the DDS default, infinite).
struct QosView {
  bool reliable = true;
  bool transient_local = false;
  double deadline_s = kInfinite;
  bool manual_by_topic = false;  ///< liveliness kind MANUAL_BY_TOPIC (false: AUTOMATIC)
  double lease_s = kInfinite;
};
/// True when every policy is the same (durations within 1 ns, or both infinite).
bool same(const QosView& a, const QosView& b);
/// "reliable/volatile/deadline 0.1 s/manual_by_topic lease 0.5 s" (inf for infinite).
std::string to_string(const QosView& q);
/// The policies of a discovered endpoint's QoS (Cyclone fills what was not sent with defaults).
QosView qos_view(const dds_qos_t* qos);

/// The rclcpp QoS profiles a ROS 2 node uses, as Cyclone QoS.
enum class Ros2Profile {
  sensor_data,   ///< rclcpp::SensorDataQoS: best effort, keep last 5, volatile
  default_qos,   ///< rclcpp::QoS(10): reliable, keep last 10, volatile
  latched,       ///< rclcpp::QoS(1).transient_local(): reliable, keep last 1, transient local
};
std::string_view to_string(Ros2Profile p);
/// A new dds_qos_t of the profile (the caller deletes it with dds_delete_qos).
dds_qos_t* make_qos(Ros2Profile p);

/// What the payload checks compare against (from the scenario the flight runs).
struct Expect {
  std::vector<std::string> drones;   ///< every drone of the flight, e.g. drone1, drone2
  std::uint32_t image_width_px = 0;
  std::uint32_t image_height_px = 0;
  double hfov_deg = 0;
  double max_speed_mps = 0;          ///< the vehicle's limit: odometry and commands stay within it
};

/// Where a topic lives: under every drone's namespace, under rt/world, or both.
enum class Scope { drone, world, any };

struct TopicSpec {
  std::string_view relative;          ///< e.g. "camera/image" (DDS topic rt/<ns>/<relative>)
  Scope scope;
  std::string_view type_name;         ///< ROS 2 DDS type name, e.g. "sensor_msgs::msg::dds_::Image_"
  const dds_topic_descriptor_t* descriptor;
  QosView offered;                    ///< what the mesh's writers offer (deploy/qos/README.md)
  Ros2Profile profile;                ///< how a ROS 2 node reads it
  /// "" when the sample (of this spec's C type) is right for namespace ns, else why not.
  std::string (*check)(const void* sample, const std::string& ns, const Expect& e);
  /// The sample's header.stamp, s.
  double (*stamp_s)(const void* sample);
  /// How far a writer's stamp may go back, s: 0 for every stream but the avoidance's outputs,
  /// whose stamp is the data time of the decision (a decision on relative states carries their
  /// stamp, one taken alone carries the avoidance's clock; so a late state's decision may be
  /// stamped before the decision alone just before it, by less than the 1 s after which the
  /// node drops an input as stale: common/node/include/orcamesh/node/timing.hpp).
  double max_stamp_regression_s = 0;
};

const std::vector<TopicSpec>& topic_table();

/// The spec of DDS topic "rt/<ns>/<relative>" and its ns, or nullptr (ns untouched) when the
/// name has another form or no spec has that relative name in that scope.
const TopicSpec* find_spec(std::string_view dds_topic, std::string& ns);

/// Every DDS topic name the flight of these drones must have (each drone's, then the world's).
std::vector<std::string> expected_topics(const std::vector<std::string>& drones);

}  // namespace orcamesh::ros2_client
