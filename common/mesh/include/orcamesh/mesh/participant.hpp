#pragma once
// The DDS participant of one process, and the typed writers and readers made from it.
// See mesh.hpp for a usage example.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "orcamesh/mesh/config.hpp"
#include "orcamesh/mesh/discovery.hpp"
#include "orcamesh/mesh/events.hpp"
#include "orcamesh/mesh/type_support.hpp"
#include "orcamesh/mesh/validate.hpp"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace orcamesh::mesh {

/// Thrown when DDS refuses to create an entity; what() names the entity and the reason.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The QoS profile family of a topic (profiles in deploy/qos/orcamesh_qos.xml, see its README).
enum class QosKind {
  /// Latest-value sensor stream: best effort, keep last 1, volatile; a writer never blocks.
  /// Writers offer a 100 ms deadline and 500 ms lease; readers request none unless overridden.
  /// (camera images, odometry)
  sensor,
  /// Control-path topic: reliable, keep last 1, volatile, deadline and automatic liveliness;
  /// writers offer 100 ms / 500 ms lease, readers request 200 ms / 500 ms. The reader reacts
  /// to a deadline miss. (detections, relative states, commanded velocity, mocap)
  control,
  /// What a user feeds the mesh (a pilot, a ROS 2 teleop node): reliable, keep last 1,
  /// volatile. Readers request no deadline and no liveliness lease, so a writer with ROS 2's
  /// default QoS (both infinite) is heard; the reading service's node detects a missing input
  /// on its own clock instead. Writers: as control. (preferred velocity)
  input,
  /// Reliable, transient-local, keep last 1: a late joiner gets the last value (camera info,
  /// status, configuration, mesh stats).
  status,
};
const char* to_string(QosKind kind);

/// Per-endpoint overrides of the XML profile of its kind.
/// MATCHING RULE (DDS): a reader matches a writer only when the reader's deadline >= the
/// writer's and the reader's lease >= the writer's. Writers of kind sensor/control offer 0.1 s
/// and 0.5 s, so readers may request any deadline >= 0.1 s and lease >= 0.5 s. A writer that
/// overrides must stay at or below what its readers request.
struct EndpointOptions {
  /// Deadline period, s (> 0, finite). Unset = the profile's.
  std::optional<double> deadline_s;
  /// Liveliness lease, s (> 0, finite). Unset = the profile's. A writer's liveliness is
  /// MANUAL_BY_TOPIC (asserted by each sample it writes: it must write more often than its
  /// lease); a reader's is AUTOMATIC (matches any writer).
  std::optional<double> liveliness_lease_s;
  /// Name of a profile in the XML file to use instead of the kind's default
  /// ("<kind>_writer" / "<kind>_reader"). "" = the default.
  std::string profile;
};

namespace detail {
class ParticipantImpl;
class StatsPublisher;
class GraphPublisher;
class WriterCore;
class ReaderCore;
using TypeFactory = std::function<eprosima::fastdds::dds::TopicDataType*()>;
using RawValidator = std::function<std::optional<std::string>(const void* sample)>;
using RawDelivery = std::function<void(void* sample, const SampleMeta& meta)>;

bool writer_write(WriterCore& core, void* sample);
void writer_close(WriterCore& core);
void reader_close(ReaderCore& core);
EndpointStats writer_stats(const WriterCore& core);
const std::string& writer_topic(const WriterCore& core);
EndpointStats reader_stats(const ReaderCore& core);
const std::string& reader_topic(const ReaderCore& core);
}  // namespace detail

class Participant;

/// A typed DataWriter. PubSubType is a fastddsgen-generated type support, e.g.
/// sensor_msgs::msg::ImagePubSubType; its message type is PubSubType::type.
/// Move-only handle; the DDS writer is deleted when the handle goes. It keeps the participant's
/// DDS entities alive, so destruction order between Writer and Participant does not matter.
/// After the destructor returns no event callback of this writer is running or will run (do
/// not destroy a writer from inside its own callback). Thread-safe: write() may be called
/// from any thread.
template <class PubSubType>
class Writer {
 public:
  using Msg = typename PubSubType::type;

  Writer() = default;
  Writer(Writer&&) noexcept = default;
  Writer& operator=(Writer&& other) noexcept {
    if (this != &other) {
      if (core_) detail::writer_close(*core_);
      core_ = std::move(other.core_);
    }
    return *this;
  }
  ~Writer() {
    if (core_) detail::writer_close(*core_);
  }

  /// Publishes one sample. Returns false (and counts a write failure) when DDS refuses it;
  /// never blocks longer than the profile's max_blocking_time (sensor kind: never blocks).
  /// Throws std::logic_error on an empty (moved-from / default) handle.
  bool write(const Msg& sample) {
    if (!core_) throw std::logic_error("orcamesh::mesh::Writer: empty handle");
    return detail::writer_write(*core_, const_cast<Msg*>(&sample));
  }
  /// Counters (all zero for an empty handle).
  EndpointStats stats() const { return core_ ? detail::writer_stats(*core_) : EndpointStats{}; }
  /// Full DDS topic name, e.g. "rt/drone1/cmd_velocity". Throws std::logic_error on an empty handle.
  const std::string& topic() const {
    if (!core_) throw std::logic_error("orcamesh::mesh::Writer: empty handle");
    return detail::writer_topic(*core_);
  }
  explicit operator bool() const { return core_ != nullptr; }

 private:
  friend class Participant;
  explicit Writer(std::shared_ptr<detail::WriterCore> core) : core_(std::move(core)) {}
  std::shared_ptr<detail::WriterCore> core_;
};

/// What a Reader does with samples.
template <class Msg>
struct ReaderHandlers {
  /// Called on a Fast DDS thread for every sample that passed validation, in order. It must
  /// only hand over (copy or move into a mailbox/queue, see handover.hpp) and return. The
  /// reference is valid only during the call.
  std::function<void(const Msg& sample, const SampleMeta& meta)> on_sample;
  /// Instead of on_sample, for large samples: the handler may take the sample's contents (swap
  /// them out, e.g. Latest::exchange) instead of copying them; the reader deserializes the next
  /// sample into whatever the handler leaves. Same rules as on_sample otherwise. When both are
  /// set, only this one is called.
  std::function<void(Msg& sample, const SampleMeta& meta)> on_sample_swap;
  /// The service's own validation, in addition to the built-in one: return a reason to reject
  /// the sample (counted in stats().rejected and never delivered), or std::nullopt to accept.
  /// The built-in orcamesh::mesh::check(sample, ctx) of the message types of idl/ (finite
  /// numbers, consistent sizes, known frames; see validate.hpp) always runs first, and this
  /// hook only sees samples that passed it; types without a built-in check go straight here.
  /// Unset = the built-in check alone.
  std::function<std::optional<std::string>(const Msg& sample)> validate;
  /// Diagnostics only (the monitor, which meters every sample on the wire): skip the built-in
  /// check, so malformed samples reach on_sample. No service on the control path sets this.
  bool skip_builtin_check = false;
  /// Deadline, liveliness and match events (requested side).
  EndpointEvents events;
};

/// A typed DataReader. Move-only handle; same lifetime rules as Writer. Destroying it stops
/// deliveries: after the destructor returns no handler of this reader is running or will run
/// (so the handlers may capture state that dies right after the reader). The destructor waits
/// for a handler in progress: do not destroy a reader from inside its own handler, nor while
/// holding a lock that its handler takes.
template <class PubSubType>
class Reader {
 public:
  using Msg = typename PubSubType::type;

  Reader() = default;
  Reader(Reader&&) noexcept = default;
  Reader& operator=(Reader&& other) noexcept {
    if (this != &other) {
      if (core_) detail::reader_close(*core_);
      core_ = std::move(other.core_);
    }
    return *this;
  }
  ~Reader() {
    if (core_) detail::reader_close(*core_);
  }

  EndpointStats stats() const { return core_ ? detail::reader_stats(*core_) : EndpointStats{}; }
  /// Full DDS topic name. Throws std::logic_error on an empty handle.
  const std::string& topic() const {
    if (!core_) throw std::logic_error("orcamesh::mesh::Reader: empty handle");
    return detail::reader_topic(*core_);
  }
  explicit operator bool() const { return core_ != nullptr; }

 private:
  friend class Participant;
  explicit Reader(std::shared_ptr<detail::ReaderCore> core) : core_(std::move(core)) {}
  std::shared_ptr<detail::ReaderCore> core_;
};

/// One DDS DomainParticipant configured from MeshConfig, with one publisher and one subscriber.
/// Not copyable or movable. All member functions are thread-safe.
class Participant {
 public:
  /// Creates the participant. `name` identifies the process in discovery and stats, e.g.
  /// "detector" (the participant is named "<drone>/<name>"). It is ROS 2 node <name> in
  /// namespace /<drone>: the participant publishes ros_discovery_info with its endpoints
  /// (ros_graph.hpp), re-published after each endpoint it makes or deletes.
  /// Throws std::invalid_argument for an invalid config, MeshError when the QoS file cannot be
  /// found or loaded or DDS refuses the participant.
  Participant(const MeshConfig& config, const std::string& name);
  /// Stops the stats thread and releases the participant; the DDS participant itself is
  /// deleted when the last Writer/Reader made from it is gone (RAII, no SHM segment left).
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on rt/<ns>/<topic> (ns defaults to config().drone). Throws std::invalid_argument
  /// for a bad topic/ns/options, MeshError when DDS refuses the topic or writer (e.g. the
  /// same topic name already used with another type).
  template <class PubSubType>
  Writer<PubSubType> make_writer(std::string_view topic, QosKind kind,
                                 EndpointEvents events = {}, EndpointOptions options = {},
                                 std::string_view ns = {}) {
    return Writer<PubSubType>(create_writer(topic, ns, kind, options, std::move(events),
                                            [] { return new CheckedPubSubType<PubSubType>(); }));
  }

  /// A reader on rt/<ns>/<topic> (ns defaults to config().drone). Throws as make_writer().
  /// Samples may start arriving (on a DDS thread) before this returns.
  template <class PubSubType>
  Reader<PubSubType> make_reader(std::string_view topic, QosKind kind,
                                 ReaderHandlers<typename PubSubType::type> handlers,
                                 EndpointOptions options = {}, std::string_view ns = {}) {
    using Msg = typename PubSubType::type;
    // Built-in check first, then the service's own: a service hook adds to it, never replaces it.
    std::function<std::optional<std::string>(const Msg&)> builtin;
    if constexpr (requires(const Msg& m, const ValidationContext& c) { check(m, c); }) {
      if (!handlers.skip_builtin_check) {
        builtin = [ctx = validation_context(ns)](const Msg& m) { return check(m, ctx); };
      }
    }
    detail::RawValidator raw_validate;
    if (builtin || handlers.validate) {
      raw_validate = [b = std::move(builtin), v = std::move(handlers.validate)](const void* s) {
        const Msg& m = *static_cast<const Msg*>(s);
        if (b) {
          if (std::optional<std::string> reason = b(m)) return reason;
        }
        return v ? v(m) : std::optional<std::string>();
      };
    }
    detail::RawDelivery raw_deliver;
    if (handlers.on_sample_swap) {
      raw_deliver = [f = std::move(handlers.on_sample_swap)](void* s, const SampleMeta& m) {
        f(*static_cast<Msg*>(s), m);
      };
    } else if (handlers.on_sample) {
      raw_deliver = [f = std::move(handlers.on_sample)](void* s, const SampleMeta& m) {
        f(*static_cast<const Msg*>(s), m);
      };
    }
    return Reader<PubSubType>(create_reader(topic, ns, kind, options, std::move(handlers.events),
                                            std::move(raw_validate), std::move(raw_deliver),
                                            [] { return new CheckedPubSubType<PubSubType>(); }));
  }

  const MeshConfig& config() const;
  /// "<drone>/<name>".
  const std::string& name() const;
  /// The QoS XML file that was loaded.
  const std::string& qos_file() const;

  /// Counters of every live endpoint of this participant (also published on
  /// rt/<drone>/mesh/stats every config().stats_period_s).
  std::vector<EndpointStats> stats() const;

  /// This participant's own locators, as RTPS text ("UDPv4:[127.0.0.1]:7412",
  /// "SHM:[_]:...")
  struct Locators {
    std::vector<std::string> metatraffic_unicast;
    std::vector<std::string> metatraffic_multicast;
    std::vector<std::string> default_unicast;
    std::vector<std::string> default_multicast;
  };
  /// The locators this participant announces in discovery (its metatraffic and user-data
  /// locator lists). Fast DDS 2.9 does not expose them through the DDS API, so the first call
  /// creates a short-lived probe participant ("<drone>/<name>_locator_probe", same discovery
  /// settings) that receives this participant's announcement; later calls return the cached
  /// lists. Throws MeshError when they are not known within `timeout`.
  Locators local_locators(std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) const;

  /// What this participant has discovered (participants, writers, readers). Valid for the
  /// participant's lifetime.
  DiscoveryObserver& discovery();

  /// True when this participant publishes ros_discovery_info (ros_graph.hpp): false only when
  /// its DDS Security identity may not write it or DDS refused the writer (said in the log).
  bool in_ros_graph() const;

  /// The context the default validators use for topics in namespace `ns` ("" = own drone).
  ValidationContext validation_context(std::string_view ns = {}) const;

 private:
  std::shared_ptr<detail::WriterCore> create_writer(std::string_view topic, std::string_view ns,
                                                    QosKind kind, const EndpointOptions& options,
                                                    EndpointEvents events,
                                                    detail::TypeFactory type);
  std::shared_ptr<detail::ReaderCore> create_reader(std::string_view topic, std::string_view ns,
                                                    QosKind kind, const EndpointOptions& options,
                                                    EndpointEvents events,
                                                    detail::RawValidator validate,
                                                    detail::RawDelivery deliver,
                                                    detail::TypeFactory type);
  /// Publishes ros_discovery_info (ros_graph.hpp), unless the identity may not write it.
  void start_ros_graph();
  std::shared_ptr<detail::ParticipantImpl> impl_;
  std::unique_ptr<detail::GraphPublisher> graph_publisher_;
  std::unique_ptr<detail::StatsPublisher> stats_publisher_;
};

}  // namespace orcamesh::mesh
