// The only translation unit of the project that talks to Fast DDS entities.
#include "orcamesh/mesh/participant.hpp"

#include "log.hpp"

#include <fastdds/dds/core/policy/ParameterTypes.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/mesh/ros_graph.hpp"
#include "orcamesh/mesh/time.hpp"
#include "orcamesh/mesh/topics.hpp"

#ifndef ORCAMESH_SOURCE_DIR
#define ORCAMESH_SOURCE_DIR ""
#endif

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::Duration_t;

namespace orcamesh::mesh {

const char* to_string(QosKind kind) {
  switch (kind) {
    case QosKind::sensor: return "sensor";
    case QosKind::control: return "control";
    case QosKind::input: return "input";
    case QosKind::status: return "status";
  }
  return "?";
}

std::string guid_to_string(const std::array<std::uint8_t, 16>& guid) {
  std::ostringstream ss;
  ss << std::hex << std::setfill('0');
  for (std::size_t i = 0; i < 16; ++i) {
    if (i == 12) ss << '|';
    else if (i > 0) ss << '.';
    ss << std::setw(2) << static_cast<int>(guid[i]);
  }
  return ss.str();
}

namespace {

template <class T>
std::string stream_text(const T& value) {
  std::ostringstream ss;
  ss << value;
  return ss.str();
}

std::vector<std::string> locator_texts(const eprosima::fastrtps::ResourceLimitedVector<frtps::Locator_t>& list) {
  std::vector<std::string> out;
  for (const auto& l : list) out.push_back(stream_text(l));
  return out;
}

std::string this_host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof(buf) - 1) != 0) return "";
  return buf;
}

std::filesystem::path executable_dir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return p.parent_path();
}

}  // namespace

/// Search order for the QoS XML file (first existing wins):
///  1. MeshConfig::qos_file (must exist: an explicit name that is missing is an error),
///  2. $ORCAMESH_QOS_FILE (idem),
///  3. <dir>/deploy/qos/orcamesh_qos.xml and <dir>/share/orcamesh/qos/orcamesh_qos.xml for
///     <dir> = the executable's folder and each of its parents,
///  4. <source tree>/deploy/qos/orcamesh_qos.xml (the tree this library was built from).
std::string find_qos_file(const std::string& configured) {
  namespace fs = std::filesystem;
  if (!configured.empty()) {
    if (!fs::exists(configured)) throw MeshError("QoS file '" + configured + "' (mesh.qos_file / --qos-file) does not exist");
    return configured;
  }
  if (const char* env = std::getenv("ORCAMESH_QOS_FILE"); env != nullptr && *env != '\0') {
    if (!fs::exists(env)) throw MeshError(std::string("QoS file '") + env + "' ($ORCAMESH_QOS_FILE) does not exist");
    return env;
  }
  std::vector<fs::path> tried;
  for (fs::path dir = executable_dir(); !dir.empty(); dir = dir.parent_path()) {
    for (const fs::path& candidate : {dir / "deploy/qos/orcamesh_qos.xml", dir / "share/orcamesh/qos/orcamesh_qos.xml"}) {
      tried.push_back(candidate);
      if (fs::exists(candidate)) return candidate.string();
    }
    if (dir == dir.parent_path()) break;
  }
  const fs::path source = fs::path(ORCAMESH_SOURCE_DIR) / "deploy/qos/orcamesh_qos.xml";
  if (!std::string(ORCAMESH_SOURCE_DIR).empty() && fs::exists(source)) return source.string();
  throw MeshError("no QoS file found: set mesh.qos_file, --qos-file or $ORCAMESH_QOS_FILE (searched " +
                  std::to_string(tried.size() + 1) + " places from the executable's folder up and " +
                  source.string() + ")");
}

namespace detail {

// ---------------------------------------------------------------------------------------------
// Participant internals.

class ParticipantImpl : public fdds::DomainParticipantListener {
 public:
  ParticipantImpl(const MeshConfig& config, const std::string& name);
  ~ParticipantImpl() override;

  fdds::Topic* acquire_topic(const std::string& topic_name, TypeFactory& factory, fdds::TypeSupport& type_out);
  void release_topic(const std::string& topic_name);

  void on_participant_discovery(fdds::DomainParticipant*, frtps::ParticipantDiscoveryInfo&& info) override;
  void on_subscriber_discovery(fdds::DomainParticipant*, frtps::ReaderDiscoveryInfo&& info) override;
  void on_publisher_discovery(fdds::DomainParticipant*, frtps::WriterDiscoveryInfo&& info) override;

  MeshConfig config;
  std::string full_name;
  std::string identity;  // DDS Security identity ("" when security is off)
  std::string qos_file;
  std::string host;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;

  std::mutex mutex;  // entity creation/deletion, topic and endpoint registries
  struct TopicEntry {
    fdds::Topic* topic = nullptr;
    int users = 0;
  };
  std::map<std::string, TopicEntry> topics;
  std::map<std::string, fdds::TypeSupport> types;
  std::vector<std::weak_ptr<WriterCore>> writers;
  std::vector<std::weak_ptr<ReaderCore>> readers;

  DiscoveryObserver observer;
  frtps::GuidPrefix_t own_prefix;
  mutable std::mutex locators_mutex;
  std::condition_variable locators_cv;
  std::optional<Participant::Locators> own_locators;

  /// Called after an endpoint of this participant was made or deleted (the ROS 2 graph
  /// publisher re-announces the node's entities); outside `mutex`, from any thread.
  void endpoints_changed() {
    std::lock_guard<std::mutex> lock(graph_mutex);
    if (on_endpoints_changed) on_endpoints_changed();
  }
  std::mutex graph_mutex;  // guards on_endpoints_changed (set and cleared by GraphPublisher)
  std::function<void()> on_endpoints_changed;
};

namespace {

fdds::DomainParticipantQos make_participant_qos(const MeshConfig& c, const std::string& full_name,
                                               const std::string& host, const std::string& identity) {
  fdds::DomainParticipantQos q = fdds::PARTICIPANT_QOS_DEFAULT;
  q.name(full_name);
  if (c.security.enabled()) {
    for (const auto& [key, value] : c.security.properties(identity)) q.properties().properties().emplace_back(key, value);
  }
  q.properties().properties().emplace_back("orcamesh.host", host, true);
  q.properties().properties().emplace_back("orcamesh.drone", c.drone, true);
  // ROS 2's graph: rmw_fastrtps takes a participant in only with an enclave (ros_graph.hpp).
  const std::string_view enclave = ros_graph::kUserData;
  q.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));

  // Transports: never the builtin ones (they would use every interface).
  q.transport().use_builtin_transports = false;
  q.transport().send_socket_buffer_size = c.socket_buffer_bytes;
  q.transport().listen_socket_buffer_size = c.socket_buffer_bytes;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = c.socket_buffer_bytes;
  udp->receiveBufferSize = c.socket_buffer_bytes;
  udp->maxInitialPeersRange = c.max_participants_per_host;
  if (c.discovery == DiscoveryMode::localhost) {
    udp->interfaceWhiteList = {"127.0.0.1"};
  } else {
    udp->interfaceWhiteList = c.interfaces;
  }
  if (c.transport == TransportMode::shm_udp) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(c.shm_segment_bytes);
    shm->max_message_size(c.shm_segment_bytes / 2);
    q.transport().user_transports.push_back(shm);
  }
  q.transport().user_transports.push_back(udp);

  auto& b = q.wire_protocol().builtin;
  // Dead participants are dropped after 5 s (default 20 s); announced every second.
  b.discovery_config.leaseDuration = Duration_t(5, 0);
  b.discovery_config.leaseDuration_announcementperiod = Duration_t(1, 0);

  auto udp_locator = [](const std::string& ip, uint32_t port) {
    frtps::Locator_t l;
    l.kind = LOCATOR_KIND_UDPv4;
    frtps::IPLocator::setIPv4(l, ip);
    l.port = port;
    return l;
  };
  auto parse_peer = [&](const std::string& text) {
    const auto colon = text.find(':');
    if (colon == std::string::npos) return udp_locator(text, 0);  // 0: well-known ports
    return udp_locator(text.substr(0, colon), static_cast<uint32_t>(std::stoul(text.substr(colon + 1))));
  };
  // Explicit metatraffic unicast locators mean no metatraffic multicast locator is created;
  // explicit initial peers replace the default multicast announcement address.
  auto listen_on = [&](const std::vector<std::string>& addresses) {
    if (addresses.empty()) {
      b.metatrafficUnicastLocatorList.push_back(udp_locator("0.0.0.0", 0));
    } else {
      for (const auto& a : addresses) b.metatrafficUnicastLocatorList.push_back(udp_locator(a, 0));
    }
  };

  switch (c.discovery) {
    case DiscoveryMode::localhost:
      b.metatrafficUnicastLocatorList.push_back(udp_locator("127.0.0.1", 0));
      b.initialPeersList.push_back(udp_locator("127.0.0.1", 0));
      break;
    case DiscoveryMode::peers:
      listen_on(c.interfaces);
      for (const auto& p : c.peers) b.initialPeersList.push_back(parse_peer(p));
      break;
    case DiscoveryMode::server: {
      // A plain CLIENT hears only of endpoints matching its own; a SUPER_CLIENT of all of them.
      b.discovery_config.discoveryProtocol =
          c.discovery_super_client ? frtps::DiscoveryProtocol_t::SUPER_CLIENT : frtps::DiscoveryProtocol_t::CLIENT;
      std::stringstream ss(c.discovery_server);
      std::string item;
      uint16_t id = 0;
      bool all_loopback = true;
      while (std::getline(ss, item, ';')) {
        if (item.empty()) continue;
        frtps::RemoteServerAttributes server;
        frtps::get_server_client_default_guidPrefix(id++, server.guidPrefix);
        const auto loc = parse_peer(item);
        all_loopback = all_loopback && frtps::IPLocator::isLocal(loc);
        server.metatrafficUnicastLocatorList.push_back(loc);
        b.discovery_config.m_DiscoveryServers.push_back(server);
      }
      if (c.interfaces.empty() && all_loopback) {
        b.metatrafficUnicastLocatorList.push_back(udp_locator("127.0.0.1", 0));
        udp->interfaceWhiteList = {"127.0.0.1"};
      } else {
        listen_on(c.interfaces);
      }
      break;
    }
  }
  return q;
}

DiscoveredParticipant to_discovered(const frtps::ParticipantProxyData& d) {
  DiscoveredParticipant p;
  p.guid_prefix = stream_text(d.m_guid.guidPrefix);
  p.name = d.m_participantName.to_string();
  for (auto it = d.m_properties.begin(); it != d.m_properties.end(); ++it) {
    if (it->first() == "orcamesh.host") p.host = it->second();
    if (it->first() == "orcamesh.drone") p.drone = it->second();
  }
  auto add = [](std::vector<std::string>& out, const frtps::RemoteLocatorList& l) {
    for (const auto& x : l.unicast) out.push_back(stream_text(x));
    for (const auto& x : l.multicast) out.push_back(stream_text(x));
  };
  add(p.metatraffic_locators, d.metatraffic_locators);
  add(p.default_locators, d.default_locators);
#if HAVE_SECURITY
  // "dds.cert.sn": the subject in OpenSSL's one-line form, "/O=orcamesh/CN=drone1.detector".
  for (const auto& prop : d.identity_token_.properties()) {
    if (prop.name() != "dds.cert.sn") continue;
    const std::string& sn = prop.value();
    const auto cn = sn.find("/CN=");
    if (cn == std::string::npos) continue;
    const auto end = sn.find('/', cn + 4);
    p.identity = sn.substr(cn + 4, end == std::string::npos ? std::string::npos : end - cn - 4);
  }
#endif
  return p;
}

}  // namespace

ParticipantImpl::ParticipantImpl(const MeshConfig& c, const std::string& name)
    : config(c), host(this_host_name()) {
  config.validate();
  if (!topics::is_valid_topic(name)) {
    throw std::invalid_argument("participant name '" + name + "' is not valid ([a-z0-9_]+)");
  }
  full_name = config.drone + "/" + name;
  if (config.security.enabled()) {
    identity = config.security.identity_for(config.drone, name);
    config.security.check_files(identity);
  }
  qos_file = find_qos_file(config.qos_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Fast DDS's own messages go to stderr, with the services' logs: stdout carries only what a
  // service prints on purpose (its counters line, a report).
  static const bool log_to_stderr = [] {
    fdds::Log::ClearConsumers();
    auto consumer = std::make_unique<fdds::StdoutErrConsumer>();
    consumer->stderr_threshold(fdds::Log::Kind::Info);
    fdds::Log::RegisterConsumer(std::move(consumer));
    // ORCAMESH_DDS_LOG=warning|info: more of Fast DDS's own log (e.g. why a handshake failed).
    if (const char* level = std::getenv("ORCAMESH_DDS_LOG")) {
      const std::string l(level);
      if (l == "warning") fdds::Log::SetVerbosity(fdds::Log::Kind::Warning);
      if (l == "info") fdds::Log::SetVerbosity(fdds::Log::Kind::Info);
    }
    return true;
  }();
  (void)log_to_stderr;
  if (factory->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK) {
    throw MeshError("QoS file '" + qos_file + "' could not be loaded (XML error?)");
  }
  const auto qos = make_participant_qos(config, full_name, host, identity);
  participant = factory->create_participant(static_cast<fdds::DomainId_t>(config.domain_id), qos, this,
                                            fdds::StatusMask::none());
  if (participant == nullptr) {
    throw MeshError("DDS refused the participant '" + full_name + "'" +
                    (identity.empty() ? std::string()
                                      : " (DDS Security, identity '" + identity + "' in " + config.security.dir +
                                            ": an expired or foreign certificate, or bad signed documents? Fast DDS "
                                            "says why above)"));
  }
  own_prefix = participant->guid().guidPrefix;
  {
    DiscoveryEvent self;
    self.kind = DiscoveryEvent::Kind::participant_added;
    self.participant.guid_prefix = stream_text(own_prefix);
    self.participant.name = full_name;
    self.participant.host = host;
    self.participant.drone = config.drone;
    self.participant.local = true;  // locators: see Participant::local_locators()
    observer.apply(self);
  }
  publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher == nullptr || subscriber == nullptr) {
    participant->set_listener(nullptr);
    if (publisher) participant->delete_publisher(publisher);
    if (subscriber) participant->delete_subscriber(subscriber);
    factory->delete_participant(participant);
    throw MeshError("DDS refused the publisher/subscriber of '" + full_name + "'");
  }
}

ParticipantImpl::~ParticipantImpl() {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant->set_listener(nullptr);
  for (auto& [name, entry] : topics) participant->delete_topic(entry.topic);
  participant->delete_publisher(publisher);
  participant->delete_subscriber(subscriber);
  factory->delete_participant(participant);
}

fdds::Topic* ParticipantImpl::acquire_topic(const std::string& topic_name, TypeFactory& factory,
                                          fdds::TypeSupport& type_out) {
  fdds::TypeSupport type(factory());
  const std::string type_name = type.get_type_name();
  auto known = types.find(type_name);
  if (known == types.end()) {
    if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw MeshError("DDS refused to register type '" + type_name + "'");
    }
    known = types.emplace(type_name, type).first;
  }
  type_out = known->second;
  auto it = topics.find(topic_name);
  if (it != topics.end()) {
    if (it->second.topic->get_type_name() != type_name) {
      throw MeshError("topic '" + topic_name + "' already used with type '" + it->second.topic->get_type_name() +
                      "', not '" + type_name + "'");
    }
    ++it->second.users;
    return it->second.topic;
  }
  fdds::Topic* t = participant->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw MeshError("DDS refused topic '" + topic_name + "' of type '" + type_name + "'");
  topics[topic_name] = TopicEntry{t, 1};
  return t;
}

void ParticipantImpl::release_topic(const std::string& topic_name) {
  auto it = topics.find(topic_name);
  if (it == topics.end()) return;
  if (--it->second.users == 0) {
    participant->delete_topic(it->second.topic);
    topics.erase(it);
  }
}

void ParticipantImpl::on_participant_discovery(fdds::DomainParticipant* dp, frtps::ParticipantDiscoveryInfo&& info) {
  using S = frtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  DiscoveryEvent e;
  e.participant = to_discovered(info.info);
  // May run inside create_participant(), before own_prefix is set: ask the participant.
  const bool local = dp != nullptr && info.info.m_guid.guidPrefix == dp->guid().guidPrefix;
  e.participant.local = local;
  switch (info.status) {
    case S::DISCOVERED_PARTICIPANT:
    case S::CHANGED_QOS_PARTICIPANT:
      e.kind = DiscoveryEvent::Kind::participant_added;
      break;
    case S::DROPPED_PARTICIPANT:
      // Its lease expired: no announcement reached us in time (it died, or one of the two
      // processes stalled). Worth a line: with security, Fast DDS 2.9 cannot authenticate
      // again a participant that one side dropped and the other did not.
      // The name is what the remote announced, so it is printed escaped ({:?} without its
      // quotes): a crafted name cannot forge lines or terminal codes in this log.
      {
        const std::string escaped = fmt::format("{:?}", e.participant.name);
        detail::log().warn("{}: dropped participant '{}' ({}): its lease expired", full_name,
                           escaped.substr(1, escaped.size() - 2), e.participant.guid_prefix);
      }
      e.kind = DiscoveryEvent::Kind::participant_removed;
      break;
    default:  // REMOVED_PARTICIPANT, IGNORED_PARTICIPANT
      e.kind = DiscoveryEvent::Kind::participant_removed;
      break;
  }
  if (local && e.kind == DiscoveryEvent::Kind::participant_added) {
    Participant::Locators l;
    l.metatraffic_unicast = locator_texts(info.info.metatraffic_locators.unicast);
    l.metatraffic_multicast = locator_texts(info.info.metatraffic_locators.multicast);
    l.default_unicast = locator_texts(info.info.default_locators.unicast);
    l.default_multicast = locator_texts(info.info.default_locators.multicast);
    {
      std::lock_guard<std::mutex> lock(locators_mutex);
      own_locators = std::move(l);
    }
    locators_cv.notify_all();
  }
  observer.apply(e);
}

namespace {
template <class Info>
void endpoint_event(DiscoveryObserver& observer, bool is_writer, bool added, const Info& d) {
  DiscoveryEvent e;
  e.kind = added ? DiscoveryEvent::Kind::endpoint_added : DiscoveryEvent::Kind::endpoint_removed;
  e.endpoint.guid = stream_text(d.guid().guidPrefix) + "|" + stream_text(d.guid().entityId);
  e.endpoint.participant_guid_prefix = stream_text(d.guid().guidPrefix);
  e.endpoint.is_writer = is_writer;
  e.endpoint.topic = d.topicName().to_string();
  e.endpoint.type = d.typeName().to_string();
  e.endpoint.reliable = d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.endpoint.transient_local = d.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  observer.apply(e);
}
}  // namespace

void ParticipantImpl::on_subscriber_discovery(fdds::DomainParticipant*, frtps::ReaderDiscoveryInfo&& info) {
  using S = frtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
  const bool added = info.status == S::DISCOVERED_READER || info.status == S::CHANGED_QOS_READER;
  endpoint_event(observer, false, added, info.info);
}

void ParticipantImpl::on_publisher_discovery(fdds::DomainParticipant*, frtps::WriterDiscoveryInfo&& info) {
  using S = frtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  const bool added = info.status == S::DISCOVERED_WRITER || info.status == S::CHANGED_QOS_WRITER;
  endpoint_event(observer, true, added, info.info);
}

// ---------------------------------------------------------------------------------------------
// Endpoints.

struct Counters {
  std::atomic<std::uint64_t> sent{0}, write_failures{0}, received{0}, rejected{0}, deadline_misses{0},
      liveliness_losses{0}, incompatible_qos{0}, samples_lost{0};
  std::atomic<std::int32_t> matched{0};
  mutable std::mutex reason_mutex;
  std::string last_rejection;

  EndpointStats snapshot(const std::string& topic, const std::string& type, bool is_writer) const {
    EndpointStats s;
    s.topic = topic;
    s.type = type;
    s.is_writer = is_writer;
    s.sent = sent.load();
    s.write_failures = write_failures.load();
    s.received = received.load();
    s.rejected = rejected.load();
    s.deadline_misses = deadline_misses.load();
    s.liveliness_losses = liveliness_losses.load();
    s.incompatible_qos = incompatible_qos.load();
    s.samples_lost = samples_lost.load();
    s.matched = matched.load();
    std::lock_guard<std::mutex> lock(reason_mutex);
    s.last_rejection = last_rejection;
    return s;
  }
};

void apply_options(const EndpointOptions& o, fdds::DeadlineQosPolicy& deadline, fdds::LivelinessQosPolicy& liveliness,
                   bool is_writer) {
  auto positive = [](const char* what, double v) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(std::string("EndpointOptions.") + what + " must be finite and > 0, got " +
                                  std::to_string(v));
    }
  };
  if (o.deadline_s) {
    positive("deadline_s", *o.deadline_s);
    deadline.period = Duration_t(static_cast<long double>(*o.deadline_s));
  }
  if (o.liveliness_lease_s) {
    positive("liveliness_lease_s", *o.liveliness_lease_s);
    // Writers: each sample asserts liveliness (no periodic participant-wide announcements, see
    // deploy/qos/README.md); readers request the least strict kind, which matches any writer.
    liveliness.kind = is_writer ? fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS : fdds::AUTOMATIC_LIVELINESS_QOS;
    liveliness.lease_duration = Duration_t(static_cast<long double>(*o.liveliness_lease_s));
  }
}

std::string profile_name(const EndpointOptions& o, QosKind kind, bool is_writer) {
  if (!o.profile.empty()) return o.profile;
  return std::string(to_string(kind)) + (is_writer ? "_writer" : "_reader");
}

class WriterCore : public fdds::DataWriterListener {
 public:
  WriterCore(std::shared_ptr<ParticipantImpl> p, std::string topic, EndpointEvents ev)
      : participant(std::move(p)), topic_name(std::move(topic)), events(std::move(ev)) {}
  ~WriterCore() override {
    // Not under the participant mutex: a listener call in flight must be able to finish.
    if (writer != nullptr) {
      writer->set_listener(nullptr);
      participant->publisher->delete_datawriter(writer);
    }
    if (topic_acquired) {
      std::lock_guard<std::mutex> lock(participant->mutex);
      participant->release_topic(topic_name);
    }
    if (writer != nullptr) participant->endpoints_changed();
  }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    counters.matched.store(s.current_count);
    std::lock_guard<std::mutex> lock(callback_mutex);
    if (!closed && events.on_matched) events.on_matched(MatchChanged{s.current_count, s.current_count_change});
  }
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) override {
    counters.deadline_misses.store(static_cast<std::uint64_t>(s.total_count));
    std::lock_guard<std::mutex> lock(callback_mutex);
    if (!closed && events.on_deadline_missed) {
      events.on_deadline_missed(DeadlineMissed{static_cast<std::uint64_t>(s.total_count), static_cast<std::int32_t>(s.total_count_change)});
    }
  }
  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) override {
    counters.liveliness_losses.store(static_cast<std::uint64_t>(s.total_count));
    std::lock_guard<std::mutex> lock(callback_mutex);
    if (!closed && events.on_liveliness_changed) events.on_liveliness_changed(LivelinessChanged{0, 0, 0, 0});
  }
  void close() {
    std::lock_guard<std::mutex> lock(callback_mutex);
    closed = true;
  }
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) override {
    counters.incompatible_qos.store(static_cast<std::uint64_t>(s.total_count));
  }

  std::shared_ptr<ParticipantImpl> participant;
  std::string topic_name;
  std::string type_name;
  EndpointEvents events;
  fdds::DataWriter* writer = nullptr;
  bool topic_acquired = false;
  std::mutex callback_mutex;  // held while a user callback runs
  bool closed = false;        // set by the handle's destructor: no more user callbacks
  Counters counters;
};

class ReaderCore : public fdds::DataReaderListener {
 public:
  ReaderCore(std::shared_ptr<ParticipantImpl> p, std::string topic, EndpointEvents ev, RawValidator v, RawDelivery d)
      : participant(std::move(p)), topic_name(std::move(topic)), events(std::move(ev)), validate(std::move(v)),
        deliver(std::move(d)) {}
  ~ReaderCore() override {
    // Not under the participant mutex: a listener call in flight must be able to finish.
    if (reader != nullptr) {
      reader->set_listener(nullptr);
      participant->subscriber->delete_datareader(reader);
    }
    if (topic_acquired) {
      std::lock_guard<std::mutex> lock(participant->mutex);
      participant->release_topic(topic_name);
    }
    if (reader != nullptr) participant->endpoints_changed();
    if (buffer != nullptr) type.delete_data(buffer);
  }

  void on_data_available(fdds::DataReader* r) override {
    std::lock_guard<std::mutex> lock(take_mutex);
    if (closed) return;
    fdds::SampleInfo info;
    while (r->take_next_sample(buffer, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      counters.received.fetch_add(1);
      if (validate) {
        if (std::optional<std::string> reason = validate(buffer)) {
          counters.rejected.fetch_add(1);
          std::lock_guard<std::mutex> reason_lock(counters.reason_mutex);
          counters.last_rejection = std::move(*reason);
          continue;
        }
      }
      if (!deliver) continue;
      SampleMeta meta;
      meta.source_time_s = static_cast<double>(info.source_timestamp.seconds()) +
                           static_cast<double>(info.source_timestamp.nanosec()) * 1e-9;
      meta.reception_time_s = static_cast<double>(info.reception_timestamp.seconds()) +
                              static_cast<double>(info.reception_timestamp.nanosec()) * 1e-9;
      for (std::size_t i = 0; i < 16; ++i) meta.writer_guid[i] = info.publication_handle.value[i];
      deliver(buffer, meta);
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    counters.matched.store(s.current_count);
    std::lock_guard<std::mutex> lock(take_mutex);
    if (!closed && events.on_matched) events.on_matched(MatchChanged{s.current_count, s.current_count_change});
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) override {
    counters.deadline_misses.store(static_cast<std::uint64_t>(s.total_count));
    std::lock_guard<std::mutex> lock(take_mutex);
    if (!closed && events.on_deadline_missed) {
      events.on_deadline_missed(DeadlineMissed{static_cast<std::uint64_t>(s.total_count), static_cast<std::int32_t>(s.total_count_change)});
    }
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    if (s.not_alive_count_change > 0) counters.liveliness_losses.fetch_add(static_cast<std::uint64_t>(s.not_alive_count_change));
    std::lock_guard<std::mutex> lock(take_mutex);
    if (!closed && events.on_liveliness_changed) {
      events.on_liveliness_changed(
          LivelinessChanged{s.alive_count, s.not_alive_count, s.alive_count_change, s.not_alive_count_change});
    }
  }
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override {
    counters.incompatible_qos.store(static_cast<std::uint64_t>(s.total_count));
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    counters.samples_lost.store(static_cast<std::uint64_t>(s.total_count));
  }

  std::shared_ptr<ParticipantImpl> participant;
  std::string topic_name;
  std::string type_name;
  EndpointEvents events;
  RawValidator validate;
  RawDelivery deliver;
  fdds::TypeSupport type;
  void* buffer = nullptr;
  void close() {
    std::lock_guard<std::mutex> lock(take_mutex);
    closed = true;
  }

  std::mutex take_mutex;  // held while taking samples and while any user callback runs
  bool closed = false;    // set by the handle's destructor: no more user callbacks
  fdds::DataReader* reader = nullptr;
  bool topic_acquired = false;
  Counters counters;
};

bool writer_write(WriterCore& core, void* sample) {
  if (core.writer->write(sample)) {
    core.counters.sent.fetch_add(1);
    return true;
  }
  core.counters.write_failures.fetch_add(1);
  return false;
}
void writer_close(WriterCore& core) { core.close(); }
void reader_close(ReaderCore& core) { core.close(); }
EndpointStats writer_stats(const WriterCore& core) {
  return core.counters.snapshot(core.topic_name, core.type_name, true);
}
const std::string& writer_topic(const WriterCore& core) { return core.topic_name; }
EndpointStats reader_stats(const ReaderCore& core) {
  return core.counters.snapshot(core.topic_name, core.type_name, false);
}
const std::string& reader_topic(const ReaderCore& core) { return core.topic_name; }

// ---------------------------------------------------------------------------------------------
// Periodic rt/<drone>/mesh/stats.

class StatsPublisher {
 public:
  StatsPublisher(Participant& owner, double period_s)
      : owner_(owner),
        writer_(owner.make_writer<orcamesh_msgs::msg::MeshStatsPubSubType>(topics::mesh_stats, QosKind::status)),
        period_(std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::duration<double>(period_s))),
        thread_([this] { run(); }) {}
  ~StatsPublisher() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!cv_.wait_for(lock, period_, [this] { return stop_; })) {
      lock.unlock();
      publish();
      lock.lock();
    }
  }
  void publish() {
    orcamesh_msgs::msg::MeshStats m;
    m.header().stamp(wall_now());
    m.drone(owner_.config().drone);
    m.participant(owner_.name());
    for (const EndpointStats& s : owner_.stats()) {
      orcamesh_msgs::msg::EndpointStats e;
      e.topic(s.topic);
      e.type(s.type);
      e.is_writer(s.is_writer);
      e.sent(s.sent);
      e.write_failures(s.write_failures);
      e.received(s.received);
      e.rejected(s.rejected);
      e.deadline_misses(s.deadline_misses);
      e.liveliness_losses(s.liveliness_losses);
      e.incompatible_qos(s.incompatible_qos);
      e.samples_lost(s.samples_lost);
      e.matched(s.matched);
      e.last_rejection(s.last_rejection);
      m.endpoints().push_back(std::move(e));
    }
    writer_.write(m);
  }

  Participant& owner_;
  Writer<orcamesh_msgs::msg::MeshStatsPubSubType> writer_;
  std::chrono::milliseconds period_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;  // last: started after everything above exists
};

// ---------------------------------------------------------------------------------------------
// ros_discovery_info: the participant's node and its endpoints, for ROS 2 tools (ros_graph.hpp).

namespace {
ros_graph::Guid guid_bytes(const frtps::GUID_t& g) {
  ros_graph::Guid out{};
  std::copy(std::begin(g.guidPrefix.value), std::end(g.guidPrefix.value), out.begin());
  std::copy(std::begin(g.entityId.value), std::end(g.entityId.value), out.begin() + 12);
  return out;
}
}  // namespace

class GraphPublisher {
 public:
  /// Throws MeshError when DDS refuses the writer (e.g. permissions without ros_discovery_info).
  explicit GraphPublisher(std::shared_ptr<ParticipantImpl> impl)
      : impl_(std::move(impl)), node_(ros_graph::node_of(impl_->full_name)) {
    fdds::DataWriterQos q;
    if (impl_->publisher->get_datawriter_qos_from_profile("status_writer", q) != ReturnCode_t::RETCODE_OK) {
      throw MeshError("writer '" + std::string(ros_graph::kTopic) + "': profile 'status_writer' not in " + impl_->qos_file);
    }
    TypeFactory factory = [] { return new CheckedPubSubType<rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType>(); };
    fdds::Topic* t = nullptr;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      fdds::TypeSupport ts;
      t = impl_->acquire_topic(std::string(ros_graph::kTopic), factory, ts);
    }
    writer_ = impl_->publisher->create_datawriter(t, q, nullptr, fdds::StatusMask::none());
    if (writer_ == nullptr) {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      impl_->release_topic(std::string(ros_graph::kTopic));
      throw MeshError("DDS refused the writer on '" + std::string(ros_graph::kTopic) + "'");
    }
    {
      std::lock_guard<std::mutex> lock(impl_->graph_mutex);
      impl_->on_endpoints_changed = [this] { mark_dirty(); };
    }
    thread_ = std::thread([this] { run(); });
  }
  ~GraphPublisher() {
    {
      std::lock_guard<std::mutex> lock(impl_->graph_mutex);
      impl_->on_endpoints_changed = nullptr;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
    impl_->publisher->delete_datawriter(writer_);
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->release_topic(std::string(ros_graph::kTopic));
  }
  GraphPublisher(const GraphPublisher&) = delete;
  GraphPublisher& operator=(const GraphPublisher&) = delete;

 private:
  void mark_dirty() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      dirty_ = true;
    }
    cv_.notify_all();
  }
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [this] { return stop_ || dirty_; });
      if (stop_) return;
      // A service makes its endpoints in a burst at start-up: one announcement for the burst.
      cv_.wait_for(lock, std::chrono::milliseconds(20), [this] { return stop_; });
      if (stop_) return;
      dirty_ = false;
      lock.unlock();
      publish();
      lock.lock();
    }
  }
  void publish() {
    // Strong references are dropped outside the participant mutex (the last one may delete a core).
    std::vector<std::shared_ptr<WriterCore>> writers;
    std::vector<std::shared_ptr<ReaderCore>> readers;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      for (const auto& w : impl_->writers) {
        if (auto c = w.lock()) writers.push_back(std::move(c));
      }
      for (const auto& r : impl_->readers) {
        if (auto c = r.lock()) readers.push_back(std::move(c));
      }
    }
    std::vector<ros_graph::Guid> writer_gids, reader_gids;
    for (const auto& c : writers) writer_gids.push_back(guid_bytes(c->writer->guid()));
    for (const auto& c : readers) reader_gids.push_back(guid_bytes(c->reader->guid()));
    auto info = ros_graph::entities_info(guid_bytes(impl_->participant->guid()), node_, reader_gids, writer_gids);
    if (writer_->write(&info)) {
      published_.fetch_add(1);
    }
  }

  std::shared_ptr<ParticipantImpl> impl_;
  ros_graph::NodeName node_;
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> published_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool dirty_ = true;  // the first announcement, even before any endpoint
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace detail

// -------------------------------------------------------------------------------------------------

Participant::Participant(const MeshConfig& config, const std::string& name)
    : impl_(std::make_shared<detail::ParticipantImpl>(config, name)) {
  start_ros_graph();
  const std::string stats_topic = topics::name(config.drone, topics::mesh_stats);
  if (config.stats_period_s > 0.0 && !impl_->identity.empty() &&
      !config.security.may_publish(impl_->identity, stats_topic)) {
    // Pilots, the logger and the monitor may write nothing but their own topics
    // (deploy/security/make-pki.sh): their permissions leave out mesh/stats.
    detail::log().info("{}: no {} report (identity '{}' may not write it)", impl_->full_name, stats_topic, impl_->identity);
  } else if (config.stats_period_s > 0.0) {
    try {
      stats_publisher_ = std::make_unique<detail::StatsPublisher>(*this, config.stats_period_s);
    } catch (const MeshError&) {
      // Pilots, the logger and the monitor may write nothing but their own topics
      // (deploy/security/make-pki.sh): their permissions leave out mesh/stats.
      if (impl_->identity.empty()) throw;
      detail::log().warn("{}: no {} report (DDS refused its writer)", impl_->full_name, stats_topic);
    }
  }
  if (!impl_->identity.empty()) {
    detail::log().info("{}: DDS Security on, identity '{}' ({})", impl_->full_name, impl_->identity, config.security.dir);
  }
}

Participant::~Participant() {
  stats_publisher_.reset();
  graph_publisher_.reset();
}

void Participant::start_ros_graph() {
  const std::string topic(ros_graph::kTopic);
  if (!impl_->identity.empty() && !impl_->config.security.may_publish(impl_->identity, topic)) {
    detail::log().info("{}: not in the ROS 2 graph (identity '{}' may not write {})", impl_->full_name, impl_->identity,
                       topic);
    return;
  }
  try {
    graph_publisher_ = std::make_unique<detail::GraphPublisher>(impl_);
  } catch (const MeshError& e) {
    detail::log().warn("{}: not in the ROS 2 graph: {}", impl_->full_name, e.what());
  }
}

const MeshConfig& Participant::config() const { return impl_->config; }
const std::string& Participant::name() const { return impl_->full_name; }
const std::string& Participant::qos_file() const { return impl_->qos_file; }
DiscoveryObserver& Participant::discovery() { return impl_->observer; }
bool Participant::in_ros_graph() const { return graph_publisher_ != nullptr; }

ValidationContext Participant::validation_context(std::string_view ns) const {
  return ValidationContext{ns.empty() ? impl_->config.drone : std::string(ns)};
}

std::vector<EndpointStats> Participant::stats() const {
  // The strong references are dropped outside the mutex: the last one may destroy a core.
  std::vector<std::shared_ptr<detail::WriterCore>> writers;
  std::vector<std::shared_ptr<detail::ReaderCore>> readers;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (const auto& w : impl_->writers) {
      if (auto c = w.lock()) writers.push_back(std::move(c));
    }
    for (const auto& r : impl_->readers) {
      if (auto c = r.lock()) readers.push_back(std::move(c));
    }
  }
  std::vector<EndpointStats> out;
  for (const auto& c : writers) out.push_back(detail::writer_stats(*c));
  for (const auto& c : readers) out.push_back(detail::reader_stats(*c));
  return out;
}

namespace {
// Fast DDS 2.9 neither reports a participant to its own listener nor exposes its effective
// locators through the DDS API. A short-lived probe participant with the same discovery
// settings receives the participant's announcement, which carries exactly its locator lists.
class LocatorProbe : public fdds::DomainParticipantListener {
 public:
  explicit LocatorProbe(frtps::GuidPrefix_t target) : target_(target) {}
  void on_participant_discovery(fdds::DomainParticipant*, frtps::ParticipantDiscoveryInfo&& info) override {
    if (info.info.m_guid.guidPrefix != target_) return;
    if (info.status != frtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    Participant::Locators l;
    l.metatraffic_unicast = locator_texts(info.info.metatraffic_locators.unicast);
    l.metatraffic_multicast = locator_texts(info.info.metatraffic_locators.multicast);
    l.default_unicast = locator_texts(info.info.default_locators.unicast);
    l.default_multicast = locator_texts(info.info.default_locators.multicast);
    {
      std::lock_guard<std::mutex> lock(mutex);
      result = std::move(l);
    }
    cv.notify_all();
  }
  frtps::GuidPrefix_t target_;
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<Participant::Locators> result;
};
}  // namespace

Participant::Locators Participant::local_locators(std::chrono::milliseconds timeout) const {
  {
    std::lock_guard<std::mutex> lock(impl_->locators_mutex);
    if (impl_->own_locators) return *impl_->own_locators;
  }
  LocatorProbe probe(impl_->own_prefix);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  auto qos = detail::make_participant_qos(impl_->config, impl_->full_name + "_locator_probe", impl_->host,
                                          impl_->identity);
  fdds::DomainParticipant* dp = factory->create_participant(static_cast<fdds::DomainId_t>(impl_->config.domain_id),
                                                            qos, &probe, fdds::StatusMask::none());
  if (dp == nullptr) throw MeshError("participant '" + impl_->full_name + "': DDS refused the locator probe");
  std::optional<Participant::Locators> found;
  {
    std::unique_lock<std::mutex> lock(probe.mutex);
    probe.cv.wait_for(lock, timeout, [&] { return probe.result.has_value(); });
    found = probe.result;
  }
  dp->set_listener(nullptr);
  factory->delete_participant(dp);
  if (!found) {
    throw MeshError("participant '" + impl_->full_name + "': own locators not known after " +
                    std::to_string(timeout.count()) + " ms");
  }
  std::lock_guard<std::mutex> lock(impl_->locators_mutex);
  impl_->own_locators = found;
  return *found;
}

std::shared_ptr<detail::WriterCore> Participant::create_writer(std::string_view topic, std::string_view ns,
                                                               QosKind kind, const EndpointOptions& options,
                                                               EndpointEvents events, detail::TypeFactory type) {
  const std::string full = topics::name(ns.empty() ? impl_->config.drone : ns, topic);
  fdds::DataWriterQos q;
  const std::string profile = detail::profile_name(options, kind, true);
  if (impl_->publisher->get_datawriter_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
    throw MeshError("writer '" + full + "': profile '" + profile + "' not in " + impl_->qos_file);
  }
  detail::apply_options(options, q.deadline(), q.liveliness(), true);
  auto core = std::make_shared<detail::WriterCore>(impl_, full, std::move(events));
  fdds::Topic* t = nullptr;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    fdds::TypeSupport ts;
    t = impl_->acquire_topic(full, type, ts);
    core->topic_acquired = true;  // released by ~WriterCore from here on
    core->type_name = ts.get_type_name();
  }
  core->writer = impl_->publisher->create_datawriter(t, q, core.get(), fdds::StatusMask::all());
  if (core->writer == nullptr) {
    throw MeshError("DDS refused the writer on '" + full + "' (profile '" + profile + "'; " +
                    (impl_->identity.empty() ? std::string("inconsistent QoS?")
                                             : "not permitted to identity '" + impl_->identity + "', or inconsistent QoS?") +
                    ")");
  }
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    std::erase_if(impl_->writers, [](const auto& w) { return w.expired(); });
    impl_->writers.push_back(core);
  }
  impl_->endpoints_changed();
  return core;
}

std::shared_ptr<detail::ReaderCore> Participant::create_reader(std::string_view topic, std::string_view ns,
                                                               QosKind kind, const EndpointOptions& options,
                                                               EndpointEvents events, detail::RawValidator validate,
                                                               detail::RawDelivery deliver, detail::TypeFactory type) {
  const std::string full = topics::name(ns.empty() ? impl_->config.drone : ns, topic);
  fdds::DataReaderQos q;
  const std::string profile = detail::profile_name(options, kind, false);
  if (impl_->subscriber->get_datareader_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
    throw MeshError("reader '" + full + "': profile '" + profile + "' not in " + impl_->qos_file);
  }
  detail::apply_options(options, q.deadline(), q.liveliness(), false);
  auto core = std::make_shared<detail::ReaderCore>(impl_, full, std::move(events), std::move(validate),
                                                   std::move(deliver));
  fdds::Topic* t = nullptr;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    t = impl_->acquire_topic(full, type, core->type);
    core->topic_acquired = true;  // released by ~ReaderCore from here on
    core->type_name = core->type.get_type_name();
  }
  core->buffer = core->type.create_data();
  core->reader = impl_->subscriber->create_datareader(t, q, core.get(), fdds::StatusMask::all());
  if (core->reader == nullptr) {
    throw MeshError("DDS refused the reader on '" + full + "' (profile '" + profile + "'; " +
                    (impl_->identity.empty() ? std::string("inconsistent QoS?")
                                             : "not permitted to identity '" + impl_->identity + "', or inconsistent QoS?") +
                    ")");
  }
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    std::erase_if(impl_->readers, [](const auto& r) { return r.expired(); });
    impl_->readers.push_back(core);
  }
  impl_->endpoints_changed();
  return core;
}

}  // namespace orcamesh::mesh
