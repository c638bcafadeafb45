#include "orcamesh/monitor/monitor.hpp"

#include <atomic>
#include <chrono>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <spdlog/spdlog.h>

#include "orcamesh/observe/writer_liveness.hpp"

namespace orcamesh::monitor {

using json = nlohmann::json;

namespace {

/// Topics whose writers offer a liveliness lease (QosKind sensor and control).
// Not preferred_velocity: user input (QosKind::input), whose writer may offer no lease (a ROS 2
// node with default QoS), and asking one would lose the match.
const std::set<std::string> kLeasedTopics = {
    std::string(mesh::topics::camera_image), std::string(mesh::topics::odometry),
    std::string(mesh::topics::detections),   std::string(mesh::topics::relative_states),
    std::string(mesh::topics::cmd_velocity), std::string(mesh::topics::mocap)};

observe::Graph to_graph(const mesh::DiscoveryGraph& g) {
  observe::Graph out;
  for (const auto& p : g.participants) {
    observe::ParticipantInfo q;
    q.guid_prefix = p.guid_prefix;
    q.name = p.name;
    q.host = p.host;
    q.drone = p.drone;
    q.identity = p.identity;  // certified (DDS Security): the isolation check judges by it
    q.locators = p.metatraffic_locators;
    q.locators.insert(q.locators.end(), p.default_locators.begin(), p.default_locators.end());
    q.local = p.local;
    out.participants.push_back(q);
  }
  for (const auto& e : g.endpoints) {
    observe::EndpointInfo f;
    f.guid = e.guid;
    f.participant_guid_prefix = e.participant_guid_prefix;
    f.is_writer = e.is_writer;
    f.topic = e.topic;
    f.type = e.type;
    f.reliable = e.reliable;
    out.endpoints.push_back(f);
  }
  return out;
}

bool is_stats_topic(const std::string& dds_topic) {
  std::string ns, rest;
  return observe::split_topic(dds_topic, ns, rest) && rest == mesh::topics::mesh_stats;
}

void write_json(const std::string& path, const json& j) {
  if (!path.empty()) std::ofstream(path) << j.dump(2) << "\n";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

/// Everything counted for one topic. Written from DDS threads (meter, liveness), read by observed().
struct Monitor::TopicState {
  explicit TopicState(std::string t) : type(std::move(t)) {}
  std::string type;
  observe::TopicMeter meter;
  /// Writers alive and lost, from their samples (writer_liveness.hpp says why not from DDS's
  /// liveliness events); only for topics whose writers offer a lease (kLeasedTopics).
  std::optional<observe::WriterLiveness> liveness;
  std::shared_ptr<void> reader;  // the typed mesh::Reader, kept alive here
  std::function<int()> matched;  // the reader's matched writers (while `reader` is set)
  std::string subscribe_error;
};

Monitor::Monitor(mesh::Participant& participant, bool subscribe, bool image_payloads)
    : participant_(participant), subscribe_(subscribe), image_payloads_(image_payloads) {
  register_type<sensor_msgs::msg::ImagePubSubType>();
  register_type<sensor_msgs::msg::CameraInfoPubSubType>();
  register_type<nav_msgs::msg::OdometryPubSubType>();
  register_type<geometry_msgs::msg::TwistStampedPubSubType>();
  register_type<orcamesh_msgs::msg::DetectionsPubSubType>();
  register_type<orcamesh_msgs::msg::RelativeStatesPubSubType>();
  register_type<orcamesh_msgs::msg::AvoidanceStatusPubSubType>();
  register_type<orcamesh_msgs::msg::MocapFramePubSubType>();
}

Monitor::~Monitor() {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  for (auto& [name, s] : topics_) s->reader.reset();
}

void Monitor::update() {
  const mesh::DiscoveryGraph g = participant_.discovery().snapshot();
  std::map<std::string, int> writers_shown;  // per topic, local writers included (a reader matches them too)
  for (const mesh::DiscoveredEndpoint& e : g.endpoints) {
    if (!e.is_writer) continue;
    bool local = false;
    for (const auto& p : g.participants)
      if (p.guid_prefix == e.participant_guid_prefix) local = p.local;
    ++writers_shown[e.topic];
    if (local) continue;
    std::string ns, rest;
    if (!observe::split_topic(e.topic, ns, rest)) continue;
    std::lock_guard<std::mutex> lock(topics_mutex_);
    if (topics_.count(e.topic)) continue;
    auto state = std::make_unique<TopicState>(e.type);
    if (rest == mesh::topics::mesh_stats) {
      subscribe_stats(*state, ns, rest);
    } else if (subscribe_) {
      const auto it = factories_.find(e.type);
      if (!image_payloads_ && e.type == sensor_msgs::msg::ImagePubSubType().getName()) {
        state->subscribe_error = "image payloads not taken (--no-images): sent_hz and own_counters give its rates";
      } else if (it != factories_.end()) {
        try {
          it->second(*state, ns, rest);
        } catch (const std::exception& ex) {
          state->subscribe_error = ex.what();
        }
      } else {
        state->subscribe_error = "type not known to the monitor";
      }
    }
    topics_.emplace(e.topic, std::move(state));
  }
  // Settled: every reader has matched every writer discovery shows on its topic (local writers
  // counted, a reader matches them too). A reader short of its writers is reported
  // (reader_matched), not made again: deleting a secured reader while one of its matches
  // completes crashes Fast DDS 2.9 (EDP::pairing_remote_writer_with_local_reader_after_security
  // calls the reader's listener after the deletion cleared it; a SIGSEGV here, b8e47a1).
  std::lock_guard<std::mutex> lock(topics_mutex_);
  bool settled = true;
  for (auto& [name, s] : topics_) {
    if (!s->reader || !s->matched) continue;
    const auto shown = writers_shown.find(name);
    if (shown != writers_shown.end() && s->matched() < shown->second) settled = false;
  }
  settled_ = settled;
}

void Monitor::reset_meters() {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  for (auto& [name, s] : topics_) s->meter.reset();
  t_reset_ = mesh::wall_now_s();
  std::lock_guard<std::mutex> stats_lock(stats_mutex_);
  stats_at_reset_.clear();  // filled again from the next mesh stats of each participant
}

namespace {
observe::CounterSample counter_sample(const orcamesh_msgs::msg::MeshStats& m) {
  observe::CounterSample c;
  c.stamp_s = mesh::to_seconds(m.header().stamp());
  for (const auto& e : m.endpoints()) {
    c.counts[{e.topic(), e.is_writer()}] = {e.is_writer() ? e.sent() : e.received(), e.samples_lost()};
  }
  return c;
}
}  // namespace

observe::ReportInputs Monitor::observed() {
  const double now = mesh::wall_now_s();
  observe::ReportInputs in;
  in.measured_s = now - t_reset_;
  in.observer = participant_.name();
  in.graph = to_graph(participant_.discovery().snapshot());
  {
    // Deadline and liveliness counters from the mesh stats of every participant.
    std::lock_guard<std::mutex> lock(stats_mutex_);
    for (const auto& [who, st] : stats_by_participant_) {
      for (const auto& e : st.endpoints()) {
        observe::TopicHealth& h = in.health[e.topic()];
        (e.is_writer() ? h.writer_deadline_misses : h.reader_deadline_misses) += e.deadline_misses();
        h.liveliness_losses += e.liveliness_losses();
        h.rejected += e.rejected();
      }
      if (const auto first = stats_at_reset_.find(who); first != stats_at_reset_.end()) {
        observe::add_counter_rates(who, counter_sample(first->second), counter_sample(st), in.counter_rates);
      }
    }
  }
  std::lock_guard<std::mutex> lock(topics_mutex_);
  for (auto& [name, s] : topics_) {
    if (!is_stats_topic(name) && s->reader) in.snapshots.emplace_back(name, s->meter.snapshot(now));
    const double steady_now_s = seconds_since(steady_epoch_);
    const observe::WriterLiveness::Counts live = s->liveness ? s->liveness->counts(steady_now_s) : observe::WriterLiveness::Counts{};
    in.readers[name] = {live.alive, live.lost, s->subscribe_error,
                        s->reader && s->matched ? std::optional<int>(s->matched()) : std::nullopt};
  }
  return in;
}

template <class PubSub>
void Monitor::register_type() {
  PubSub support;
  const std::string name = support.getName();
  factories_[name] = [this](TopicState& state, const std::string& ns, const std::string& rest) {
    using Msg = typename PubSub::type;
    mesh::ReaderHandlers<Msg> h;
    TopicState* s = &state;
    // Liveliness is only judged for writers that offer a lease (sensor and control topics,
    // 0.5 s), over twice their lease; asking a lease of status writers (none) would lose the match.
    mesh::EndpointOptions options;
    if (kLeasedTopics.count(rest)) {
      options.liveliness_lease_s = 1.0;
      state.liveness.emplace(*options.liveliness_lease_s);
    }
    const std::chrono::steady_clock::time_point epoch = steady_epoch_;
    h.on_sample = [s, epoch](const Msg& m, const mesh::SampleMeta& meta) {
      s->meter.add(meta.reception_time_s, meta.source_time_s, mesh::to_seconds(m.header().stamp()));
      if (s->liveness) s->liveness->on_sample(meta.writer_guid, seconds_since(epoch));
    };
    h.skip_builtin_check = true;  // count everything on the wire, malformed samples too
    auto reader = std::make_shared<mesh::Reader<PubSub>>(
        participant_.make_reader<PubSub>(rest, mesh::QosKind::sensor, std::move(h), options, ns));
    state.matched = [r = reader.get()] { return r->stats().matched; };
    state.reader = std::move(reader);
  };
}

void Monitor::subscribe_stats(TopicState& state, const std::string& ns, const std::string& rest) {
  using PubSub = orcamesh_msgs::msg::MeshStatsPubSubType;
  using Msg = orcamesh_msgs::msg::MeshStats;
  mesh::ReaderHandlers<Msg> h;
  h.on_sample = [this](const Msg& m, const mesh::SampleMeta&) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_by_participant_[m.participant()] = m;
    stats_at_reset_.emplace(m.participant(), m);  // kept when there is one already
  };
  h.skip_builtin_check = true;
  try {
    auto reader = std::make_shared<mesh::Reader<PubSub>>(
        participant_.make_reader<PubSub>(rest, mesh::QosKind::status, std::move(h), {}, ns));
    state.matched = [r = reader.get()] { return r->stats().matched; };
    state.reader = std::move(reader);
  } catch (const std::exception& ex) {
    state.subscribe_error = ex.what();
  }
}

mesh::MeshConfig observer_config(mesh::MeshOptions& options, bool drone_option_given) {
  mesh::MeshConfig cfg = options.resolve();
  if (!drone_option_given && !(options.config_file() && options.config_file()->has("mesh")))
    cfg.drone = std::string(mesh::topics::world);
  if (options.config_file()) options.config_file()->reject_unknown_keys();
  if (cfg.discovery == mesh::DiscoveryMode::server) cfg.discovery_super_client = true;
  return cfg;
}

int run_once(Monitor& m, const mesh::ShutdownSignal& stop, RunOptions o, observe::ReportChecks checks,
             bool print_report, bool check_isolation, std::ostream& os) {
  if (o.duration_s <= 0.0) o.duration_s = print_report ? 10.0 : 3.0;
  const auto t0 = std::chrono::steady_clock::now();
  bool warm = o.warmup_s <= 0.0;
  double window_start_s = 0.0;
  for (;;) {
    m.update();
    const double t = seconds_since(t0);
    // After a warm-up the window waits (at most settle_max_s) until every reader has matched
    // the writers on its topic: a rate over time the monitor was not yet subscribed is no rate.
    if (!warm && t >= o.warmup_s && (m.settled() || t >= o.warmup_s + o.settle_max_s)) {
      if (t > o.warmup_s + 0.2)
        spdlog::info("monitor: the window starts {:.1f} s after the warm-up, once {}", t - o.warmup_s,
                     m.settled() ? "every reader matched its writers"
                                 : fmt::format("the readers had had {:g} s more to match", o.settle_max_s));
      m.reset_meters();
      warm = true;
      window_start_s = t;
    }
    if ((warm && t >= window_start_s + o.duration_s) || stop.requested()) break;
    stop.wait_for(std::chrono::milliseconds(100));
  }
  if (!o.stalls_path.empty()) checks.stalls = observe::read_stalls(o.stalls_path);
  const json j = observe::make_report(m.observed(), checks);
  if (print_report) observe::print_report(j, os);
  observe::print_isolation(j["isolation"], os);
  if (!checks.expectations.empty()) {
    if (!o.stalls_path.empty()) os << "machine stalls read: " << checks.stalls.size() << "\n";
    observe::print_rate_checks(j, os);
  }
  write_json(o.json_path, j);
  if (check_isolation && !j["isolation"]["ok"].get<bool>()) return 3;
  if (!checks.expectations.empty() && !j["rates"]["ok"].get<bool>()) return 4;
  return 0;
}

int run_live(Monitor& m, const mesh::ShutdownSignal& stop, const RunOptions& o, const observe::ReportChecks& checks,
             const std::string& title, std::ostream& os) {
  auto next = std::chrono::steady_clock::now();
  const auto t0 = next;
  bool warm = o.warmup_s <= 0.0;
  while (!stop.requested()) {
    m.update();
    const double t = seconds_since(t0);
    if (!warm && t >= o.warmup_s) {
      m.reset_meters();
      warm = true;
    }
    if (o.duration_s > 0.0 && t >= o.warmup_s + o.duration_s) break;
    if (std::chrono::steady_clock::now() >= next) {
      const json j = observe::make_report(m.observed(), checks);
      std::ostringstream text;
      if (!o.plain) text << "\033[H\033[2J";
      text << title << "\n";
      observe::print_report(j, text);
      observe::print_isolation(j["isolation"], text);
      os << text.str() << std::flush;
      write_json(o.json_path, j);
      next += std::chrono::milliseconds(static_cast<int>(o.period_s * 1000));
    }
    stop.wait_for(std::chrono::milliseconds(200));
  }
  return 0;
}

}  // namespace orcamesh::monitor
