#pragma once
// The mesh as discovery sees it, as plain values, and the checks the monitor makes on it:
// who reads whom, and the isolation property of ../shared/DESIGN.md ("no process of drone A
// reads a topic of drone B"). No DDS here: the monitor copies the mesh layer's discovery
// snapshot into these types.

#include <set>
#include <string>
#include <vector>

namespace orcamesh::observe {

struct ParticipantInfo {
  std::string guid_prefix;
  std::string name;   ///< "drone1/detector"; mesh participants are "<namespace>/<service>"
  std::string host;   ///< host name the participant announced ("" for foreign participants)
  std::string drone;  ///< namespace the participant announced ("drone1", "world"; "" = foreign)
  /// Certified identity "<namespace>.<participant>" (DDS Security: its certificate's common
  /// name, bound to it by the authentication handshake); "" without security. When set, the
  /// isolation check judges the participant by it, not by its announced name and namespace.
  std::string identity;
  std::vector<std::string> locators;
  bool local = false;  ///< the observing participant itself
};

struct EndpointInfo {
  std::string guid;
  std::string participant_guid_prefix;
  bool is_writer = false;
  std::string topic;  ///< full DDS name, "rt/drone1/odometry"
  std::string type;   ///< DDS type name
  bool reliable = false;
};

struct Graph {
  std::vector<ParticipantInfo> participants;
  std::vector<EndpointInfo> endpoints;
  /// The participant owning `e`, or nullptr when it is not (or no longer) known.
  const ParticipantInfo* owner(const EndpointInfo& e) const;
};

/// One topic: who writes it and who reads it (participant names, sorted, unique).
struct TopicLinks {
  std::string topic;
  std::string type;
  std::vector<std::string> writers;
  std::vector<std::string> readers;
};

/// Who reads whom, per (topic, type), sorted by topic. Endpoints of local participants (the
/// monitor itself) are left out unless include_local. A reader and a writer are taken to match
/// when topic name and type name are equal (QoS compatibility is not judged here; the
/// EndpointStats' matched counts tell the real matches).
std::vector<TopicLinks> topic_links(const Graph& graph, bool include_local = false);

/// Splits "rt/<ns>/<rest>"; returns false when the name does not have that form.
bool split_topic(const std::string& dds_topic, std::string& ns, std::string& rest);

struct IsolationParams {
  /// Service names (the part after '/' in the participant name) that form a drone's control
  /// path. Their readers are the ones checked.
  std::set<std::string> control_services = {"detector", "estimator", "avoidance"};
  /// Namespaces of hardware stand-ins that may write into a drone's namespace (the simulator
  /// plays camera, odometry and flight controller; it runs as "world").
  std::set<std::string> stand_in_namespaces = {"world"};
};

/// One offending pair: a control-path reader of drone `reader_drone` and a writer it matches.
struct Violation {
  std::string reader_participant;  ///< "drone1/estimator"
  std::string reader_drone;
  std::string reader_host;
  std::string topic;
  std::string writer_participant;  ///< "drone2/detector"
  std::string writer_drone;
  std::string writer_host;
  std::string reason;
  /// One line naming both ends, e.g. "drone1/estimator (host h2) reads rt/drone2/detections
  /// from drone2/detector (host h3): topic of another drone".
  std::string describe() const;
};

struct IsolationResult {
  int control_participants = 0;  ///< control-path participants seen
  int control_readers = 0;       ///< their readers
  int matches_checked = 0;       ///< (reader, writer) pairs examined
  std::vector<Violation> violations;
  /// Control-path readers of a foreign namespace with no writer (yet): not a match, but
  /// worth a look.
  std::vector<std::string> warnings;
  bool ok() const { return violations.empty(); }
};

/// The isolation check. For every reader R of a control-path participant P of drone X (P's
/// announced namespace; a participant name "X/<service>" with <service> in control_services),
/// and every writer W on the same topic and type (any participant, local ones included):
///   - R's topic must be in namespace X (a drone's control path reads only rt/X/...; this
///     also excludes rt/world/mocap, the ground truth);
///   - W's participant must be of drone X or of a stand-in namespace (world).
/// Each failing pair is a Violation. Participants whose announced namespace and name prefix
/// disagree are checked under the announced namespace (and the mismatch is a warning).
IsolationResult check_isolation(const Graph& graph, const IsolationParams& params = {});

}  // namespace orcamesh::observe
