#pragma once
// What one participant has discovered of the mesh: participants (name, host, locators) and
// their writers and readers (topic, type). For the monitor and for tests of the property
// "no process of drone A reads a topic of drone B".

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace orcamesh::mesh {

struct DiscoveredParticipant {
  std::string guid_prefix;  ///< hex, e.g. "01.0f.3c.a2.5e.12.00.00.01.00.00.00"
  std::string name;         ///< participant name ("drone1/detector" for mesh participants)
  std::string host;         ///< property "orcamesh.host" (hostname) or "" for foreign ones
  std::string drone;        ///< property "orcamesh.drone" or ""
  /// With DDS Security: the common name of the participant's certificate
  /// ("drone1.detector"), from its identity token. Fast DDS's PKI-DH handshake refuses a
  /// participant whose token names another subject than the certificate it proves, and whose
  /// GUID does not derive from that subject, so for an authenticated participant this is who
  /// it is, not what it says. "" without security.
  std::string identity;
  std::vector<std::string> metatraffic_locators;  ///< "UDPv4:[127.0.0.1]:7412", ...
  std::vector<std::string> default_locators;      ///< user-data locators
  bool local = false;       ///< the observing participant itself (its locators are empty
                            ///< here: see Participant::local_locators())
};

struct DiscoveredEndpoint {
  std::string guid;              ///< "<prefix>|<entity id>"
  std::string participant_guid_prefix;
  bool is_writer = false;
  std::string topic;             ///< full DDS name, e.g. "rt/drone1/odometry"
  std::string type;              ///< e.g. "nav_msgs::msg::dds_::Odometry_"
  bool reliable = false;
  bool transient_local = false;
};

/// A value snapshot of the discovery state.
struct DiscoveryGraph {
  std::vector<DiscoveredParticipant> participants;  ///< alive ones, including the local one
  std::vector<DiscoveredEndpoint> endpoints;        ///< of alive participants, local ones too
};

struct DiscoveryEvent {
  enum class Kind {
    participant_added,
    participant_removed,  ///< left, or dropped after its lease expired
    endpoint_added,
    endpoint_removed,
  };
  Kind kind = Kind::participant_added;
  DiscoveredParticipant participant;  ///< set for participant_* kinds
  DiscoveredEndpoint endpoint;        ///< set for endpoint_* kinds
};

/// Kept up to date by the participant's DomainParticipantListener. Thread-safe.
class DiscoveryObserver {
 public:
  /// Copy of the current state.
  DiscoveryGraph snapshot() const;
  /// Called on a Fast DDS thread for every change after this call (only hand over!).
  /// Replaces the previous callback; pass {} to remove it.
  void set_callback(std::function<void(const DiscoveryEvent&)> callback);

  // Used by the mesh library's listener.
  void apply(const DiscoveryEvent& event);

 private:
  mutable std::mutex mutex_;
  DiscoveryGraph graph_;
  std::function<void(const DiscoveryEvent&)> callback_;
};

}  // namespace orcamesh::mesh
