#pragma once
// The live view's picture of a flight, without DDS (target orcamesh::observe_live, for
// orcamesh_liveview): the latest truth of every drone (motion capture), each drone's estimates of
// the others with their position covariance, its command and its avoidance's decision (ORCA
// correction u per neighbour), and the alarms an operator must see: failsafe hovers (an
// avoidance decision in a hover mode) and collisions (the contact ellipsoids of two drones'
// true positions overlap, geometry::overlaps). Samples come in as the cores' values (the
// shell decodes them with orcamesh::wire); snapshot() gives the page's JSON.
//
// Snapshot JSON ("kind": "scene"; positions m, velocities m/s, world frame, z up):
//   {kind, t_s (flight time: newest mocap stamp - first mocap stamp), stamp_s (newest mocap
//    stamp), drones: [{name, p, v, yaw_rad, age_s, stale,
//      estimates: [{other, p_rel, cov_p (3x3 rows, m^2), tracked, age_s}],
//      command: {v, age_s} | null,
//      decision: {mode, hover, v_pref, v_cmd, feasible, age_s, corrections: [{other, u, active}]} | null}],
//    alarms: {active: [{kind, who, reason, start_s}], log: [{kind, who, reason, start_s, end_s}]},
//    counts: {mocap_frames, estimate_sets, commands, decisions, hovers, collisions}}
// Times in alarms are flight times (s); end_s is null while the alarm lasts. Drones appear in
// name order; a drone known only from its own topics (no mocap yet) has p and v null. Ages are
// now_s - the sample's stamp, s (stamps and now on the same clock, the wall clock in the mesh).

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/geometry/geometry.hpp"

namespace orcamesh::observe {

/// One drone's truth in a motion-capture frame.
struct LiveBody {
  std::string name;
  geometry::Vec3 p_world_m = geometry::Vec3::Zero();
  geometry::Vec3 v_world_mps = geometry::Vec3::Zero();
  double yaw_rad = 0.0;  ///< heading about world z
};

struct LiveParams {
  /// Contact ellipsoid of every drone (world::BodyParams::contact's default), for the collision
  /// alarm; semi-axes finite and > 0.
  geometry::Ellipsoid contact{0.3, 0.15};
  /// A drone whose newest truth is older than this is shown stale, s; > 0.
  double stale_after_s = 1.0;
  /// Ended alarms kept in the log (the newest), >= 1.
  std::size_t alarm_log_size = 20;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

class LiveScene {
 public:
  /// Throws std::invalid_argument for invalid params.
  explicit LiveScene(LiveParams params);

  /// A motion-capture frame stamped stamp_s (s); opens and closes collision alarms. A frame
  /// not newer than the newest one is ignored (counted in ignored()).
  void on_mocap(double stamp_s, const std::vector<LiveBody>& bodies);
  /// The estimates of drone `observer` (its estimator's relative states).
  void on_estimates(const std::string& observer, const estimation::Snapshot& s);
  /// The command of `drone` (its cmd_velocity), stamped stamp_s.
  void on_command(const std::string& drone, double stamp_s, const geometry::Vec3& v_world_mps);
  /// The decision of `drone`'s avoidance; opens and closes its failsafe-hover alarm.
  void on_decision(const std::string& drone, const avoidance::Decision& d);

  /// The page's scene at wall time now_s (the layout above).
  nlohmann::json snapshot(double now_s) const;
  /// Drones seen so far, by any input, in name order.
  std::vector<std::string> drones() const;
  std::uint64_t ignored() const { return ignored_; }

 private:
  struct Command {
    double stamp_s = 0.0;
    geometry::Vec3 v_world_mps = geometry::Vec3::Zero();
  };
  struct Drone {
    std::optional<LiveBody> truth;
    double truth_stamp_s = 0.0;
    std::optional<estimation::Snapshot> estimates;
    std::optional<Command> command;
    std::optional<avoidance::Decision> decision;
  };
  struct Alarm {
    std::string kind, who, reason;
    double start_s = 0.0;
    std::optional<double> end_s;
  };

  double flight_time(double stamp_s) const;
  void open_alarm(const std::string& kind, const std::string& who, const std::string& reason, double t_s);
  void close_alarm(const std::string& kind, const std::string& who, double t_s);
  bool alarm_open(const std::string& kind, const std::string& who) const;

  LiveParams params_;
  std::map<std::string, Drone> drones_;
  std::optional<double> first_stamp_s_;
  double newest_stamp_s_ = 0.0;
  std::vector<Alarm> active_;
  std::deque<Alarm> log_;
  std::uint64_t mocap_frames_ = 0, estimate_sets_ = 0, commands_ = 0, decisions_ = 0, hovers_ = 0, collisions_ = 0;
  std::uint64_t ignored_ = 0;
};

/// The mesh part of the page ("kind": "mesh"), from the monitor's report (report.hpp): {kind,
/// measured_s, participants (count), isolation {ok, control_participants, violations (texts)},
/// topics: [{topic, type (short), writers, readers, rate_hz (the window rate, null when not
/// measured), max_gap_ms, deadline_misses (reader + writer, null when no stats), liveliness_losses,
/// rejected, writers_lost}]}.
nlohmann::json mesh_summary(const nlohmann::json& report);

/// An address to listen on: a dotted IPv4 address and a port.
struct ListenAddress {
  std::string host = "127.0.0.1";
  int port = 8090;
  /// "HOST:PORT".
  std::string text() const;
};

/// "HOST:PORT" (HOST dotted IPv4, PORT 1..65535). Throws std::invalid_argument saying what is
/// wrong (the caller names its option).
ListenAddress parse_listen_address(const std::string& text);

}  // namespace orcamesh::observe
