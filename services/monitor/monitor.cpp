// orcamesh_monitor: the operator's view of the mesh, like the ROS 2 topic tools.
//
// From discovery: participants and their hosts, topics and types, who reads whom. For every
// topic of a type in idl/ it subscribes once (best effort, keep last 1: it never slows a
// writer down, and every sample that arrives is counted in the callback, so at 30 Hz on many
// drones it does not fall behind) and measures rate, gaps, transport latency (reception - DDS
// source stamp) and age (reception - header stamp). From every participant's
// rt/<ns>/mesh/stats: deadline misses and liveliness losses per endpoint. From its own
// readers: the number of live writers per topic and how often one was lost.
//
// Modes:
//   live (default)    a table refreshed every --period s in the terminal (--plain: appended
//                     text, for logs)
//   --once            count for --duration s, print the report, write --json FILE, exit
//   --check-isolation after --duration s (default 3), prove from discovery that no
//                     control-path reader of a drone matches a writer of another drone;
//                     exit 3 naming every offending pair
//   --expect P=HZ     with --once: every topic matching P (relative "odometry" or full
//                     "rt/drone1/odometry") must run within --rate-tolerance of HZ; exit 4
//                     otherwise
//   --stalls FILE     with --expect: the machine's own stalls (machine_stall_probe --out,
//                     read at the report): a topic passes when the range from its mean rate
//                     to its rate outside them meets the tolerance band, so a virtual machine
//                     whose host stops it for a second does not fail a mesh that kept its
//                     rate whenever it could run (observe::check_rates, observe/stalls.hpp)
// Discovery: in server mode the monitor is always a discovery-server SUPER_CLIENT
// (MeshConfig::discovery_super_client), so it learns every endpoint, not only matching ones.
// Exit codes: 0 ok, 1 bad arguments or DDS error, 3 isolation violated (or nothing to
// check), 4 a rate expectation failed.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/observe/graph.hpp"
#include "orcamesh/observe/meter.hpp"

namespace mesh = orcamesh::mesh;
namespace observe = orcamesh::observe;
using json = nlohmann::json;

namespace {

/// Everything counted for one topic. Written from DDS threads (meter, atomics), read by main.
struct TopicState {
  explicit TopicState(std::string t) : type(std::move(t)) {}
  std::string type;
  observe::TopicMeter meter;
  std::atomic<int> writers_alive{0};
  std::atomic<std::uint64_t> writers_lost{0};
  std::shared_ptr<void> reader;  // the typed mesh::Reader, kept alive here
  std::string subscribe_error;
};

/// Topics whose writers offer a liveliness lease (QosKind sensor and control).
const std::set<std::string> kLeasedTopics = {
    std::string(mesh::topics::camera_image),    std::string(mesh::topics::odometry),
    std::string(mesh::topics::detections),      std::string(mesh::topics::relative_states),
    std::string(mesh::topics::preferred_velocity), std::string(mesh::topics::cmd_velocity),
    std::string(mesh::topics::mocap)};

/// Latest mesh stats per participant.
struct StatsBoard {
  std::mutex mutex;
  std::map<std::string, orcamesh_msgs::msg::MeshStats> by_participant;
};

class Monitor {
 public:
  Monitor(mesh::Participant& participant, bool subscribe) : participant_(participant), subscribe_(subscribe) {
    register_type<sensor_msgs::msg::ImagePubSubType>();
    register_type<sensor_msgs::msg::CameraInfoPubSubType>();
    register_type<nav_msgs::msg::OdometryPubSubType>();
    register_type<geometry_msgs::msg::TwistStampedPubSubType>();
    register_type<orcamesh_msgs::msg::DetectionsPubSubType>();
    register_type<orcamesh_msgs::msg::RelativeStatesPubSubType>();
    register_type<orcamesh_msgs::msg::AvoidanceStatusPubSubType>();
    register_type<orcamesh_msgs::msg::MocapFramePubSubType>();
  }

  /// Subscribes to topics that appeared since the last call.
  void update() {
    const mesh::DiscoveryGraph g = participant_.discovery().snapshot();
    for (const mesh::DiscoveredEndpoint& e : g.endpoints) {
      if (!e.is_writer) continue;
      bool local = false;
      for (const auto& p : g.participants)
        if (p.guid_prefix == e.participant_guid_prefix) local = p.local;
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
        if (it != factories_.end()) {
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
  }

  void reset_meters() {
    std::lock_guard<std::mutex> lock(topics_mutex_);
    for (auto& [name, s] : topics_) s->meter.reset();
    t_reset_ = mesh::wall_now_s();
  }

  observe::Graph graph() const {
    const mesh::DiscoveryGraph g = participant_.discovery().snapshot();
    observe::Graph out;
    for (const auto& p : g.participants) {
      observe::ParticipantInfo q;
      q.guid_prefix = p.guid_prefix;
      q.name = p.name;
      q.host = p.host;
      q.drone = p.drone;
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

  std::vector<std::pair<std::string, observe::MeterSnapshot>> snapshots(double now_s) {
    std::vector<std::pair<std::string, observe::MeterSnapshot>> out;
    std::lock_guard<std::mutex> lock(topics_mutex_);
    for (auto& [name, s] : topics_) {
      std::string ns, rest;
      if (observe::split_topic(name, ns, rest) && rest == mesh::topics::mesh_stats) continue;
      if (s->reader) out.emplace_back(name, s->meter.snapshot(now_s));
    }
    return out;
  }

  /// The whole report as JSON.
  json report(const observe::IsolationParams& iso, const std::vector<observe::RateExpectation>& expect,
              double tolerance, const std::vector<observe::Stall>& stalls = {}) {
    const double now = mesh::wall_now_s();
    const observe::Graph g = graph();
    json j;
    j["measured_s"] = now - t_reset_;
    j["observer"] = participant_.name();
    for (const auto& p : g.participants) {
      if (p.local) continue;
      // Host names are shared by network namespaces of one machine: the unicast addresses
      // tell the hosts apart.
      std::set<std::string> addresses;
      for (const std::string& l : p.locators) {
        const auto open = l.find('[');
        const auto close = l.find(']');
        if (l.rfind("UDPv4", 0) == 0 && open != std::string::npos && close > open) {
          const std::string a = l.substr(open + 1, close - open - 1);
          if (a != "0.0.0.0" && a.rfind("239.", 0) != 0) addresses.insert(a);
        }
      }
      j["participants"].push_back({{"name", p.name}, {"host", p.host}, {"namespace", p.drone},
                                   {"addresses", std::vector<std::string>(addresses.begin(), addresses.end())},
                                   {"guid_prefix", p.guid_prefix}, {"locators", p.locators}});
    }
    if (!j.contains("participants")) j["participants"] = json::array();

    // Deadline and liveliness counters from the mesh stats of every participant.
    struct Health {
      std::uint64_t reader_deadline_misses = 0, writer_deadline_misses = 0, liveliness_losses = 0, rejected = 0;
    };
    std::map<std::string, Health> health;
    {
      std::lock_guard<std::mutex> lock(stats_.mutex);
      for (const auto& [who, st] : stats_.by_participant) {
        for (const auto& e : st.endpoints()) {
          Health& h = health[e.topic()];
          (e.is_writer() ? h.writer_deadline_misses : h.reader_deadline_misses) += e.deadline_misses();
          h.liveliness_losses += e.liveliness_losses();
          h.rejected += e.rejected();
        }
      }
    }
    const auto snaps = snapshots(now);
    std::map<std::string, observe::MeterSnapshot> snap_by_topic(snaps.begin(), snaps.end());
    auto ms = [](const std::optional<double>& v) { return v ? json(*v * 1e3) : json(nullptr); };
    j["topics"] = json::array();
    for (const observe::TopicLinks& l : observe::topic_links(g)) {
      json t = {{"topic", l.topic}, {"type", l.type}, {"writers", l.writers}, {"readers", l.readers}};
      const auto it = snap_by_topic.find(l.topic);
      if (it != snap_by_topic.end()) {
        const observe::MeterSnapshot& s = it->second;
        t["samples"] = s.samples;
        t["rate_hz"] = s.mean_rate_hz ? json(*s.mean_rate_hz) : json(nullptr);
        t["window_rate_hz"] = s.window_rate_hz;
        t["max_gap_ms"] = ms(s.max_gap_s);
        t["latency_ms"] = {{"median", ms(s.latency_median_s)}, {"p99", ms(s.latency_p99_s)}, {"max", ms(s.latency_max_s)}};
        t["age_ms"] = {{"median", ms(s.age_median_s)}, {"p99", ms(s.age_p99_s)}, {"max", ms(s.age_max_s)}};
        t["bad_stamps"] = s.bad_stamps;
      }
      {
        std::lock_guard<std::mutex> lock(topics_mutex_);
        const auto st = topics_.find(l.topic);
        if (st != topics_.end()) {
          t["writers_alive"] = st->second->writers_alive.load();
          t["writers_lost"] = st->second->writers_lost.load();
          if (!st->second->subscribe_error.empty()) t["not_measured"] = st->second->subscribe_error;
        }
      }
      const auto h = health.find(l.topic);
      if (h != health.end()) {
        t["reader_deadline_misses"] = h->second.reader_deadline_misses;
        t["writer_deadline_misses"] = h->second.writer_deadline_misses;
        t["liveliness_losses"] = h->second.liveliness_losses;
        t["rejected"] = h->second.rejected;
      }
      j["topics"].push_back(t);
    }
    const observe::IsolationResult r = observe::check_isolation(g, iso);
    json v = json::array();
    for (const auto& x : r.violations)
      v.push_back({{"reader", x.reader_participant}, {"reader_host", x.reader_host}, {"topic", x.topic},
                   {"writer", x.writer_participant}, {"writer_host", x.writer_host}, {"reason", x.reason},
                   {"text", x.describe()}});
    j["isolation"] = {{"ok", r.ok() && r.control_participants > 0},
                      {"control_participants", r.control_participants},
                      {"control_readers", r.control_readers},
                      {"matches_checked", r.matches_checked},
                      {"violations", v},
                      {"warnings", r.warnings}};
    json rates = json::array();
    bool rates_ok = true;
    for (const auto& x : observe::check_rates(snaps, expect, tolerance, stalls)) {
      rates.push_back({{"pattern", x.pattern}, {"topic", x.topic}, {"expected_hz", x.expected_hz},
                       {"measured_hz", x.measured_hz ? json(*x.measured_hz) : json(nullptr)},
                       {"stalled_s", x.stalled_s},
                       {"outside_stalls_hz", x.outside_stalls_hz ? json(*x.outside_stalls_hz) : json(nullptr)},
                       {"ok", x.ok}, {"why", x.why}});
      rates_ok = rates_ok && x.ok;
    }
    j["rates"] = {{"tolerance", tolerance}, {"ok", rates_ok}, {"machine_stalls", stalls.size()}, {"checks", rates}};
    return j;
  }

 private:
  template <class PubSub>
  void register_type() {
    PubSub support;
    const std::string name = support.getName();
    factories_[name] = [this](TopicState& state, const std::string& ns, const std::string& rest) {
      using Msg = typename PubSub::type;
      mesh::ReaderHandlers<Msg> h;
      TopicState* s = &state;
      h.on_sample = [s](const Msg& m, const mesh::SampleMeta& meta) {
        s->meter.add(meta.reception_time_s, meta.source_time_s, mesh::to_seconds(m.header().stamp()));
      };
      h.skip_builtin_check = true;  // count everything on the wire, malformed samples too
      h.events.on_liveliness_changed = [s](const mesh::LivelinessChanged& c) {
        s->writers_alive.store(c.alive_count);
        if (c.alive_change < 0) s->writers_lost.fetch_add(static_cast<std::uint64_t>(-c.alive_change));
      };
      // Liveliness is only tracked for writers that offer a lease (sensor and control topics,
      // 0.5 s); asking it of status writers (no lease) would lose the match.
      mesh::EndpointOptions options;
      if (kLeasedTopics.count(rest)) options.liveliness_lease_s = 1.0;
      state.reader = std::make_shared<mesh::Reader<PubSub>>(
          participant_.make_reader<PubSub>(rest, mesh::QosKind::sensor, std::move(h), options, ns));
    };
  }

  void subscribe_stats(TopicState& state, const std::string& ns, const std::string& rest) {
    using PubSub = orcamesh_msgs::msg::MeshStatsPubSubType;
    using Msg = orcamesh_msgs::msg::MeshStats;
    mesh::ReaderHandlers<Msg> h;
    StatsBoard* board = &stats_;
    h.on_sample = [board](const Msg& m, const mesh::SampleMeta&) {
      std::lock_guard<std::mutex> lock(board->mutex);
      board->by_participant[m.participant()] = m;
    };
    h.skip_builtin_check = true;
    try {
      state.reader = std::make_shared<mesh::Reader<PubSub>>(
          participant_.make_reader<PubSub>(rest, mesh::QosKind::status, std::move(h), {}, ns));
    } catch (const std::exception& ex) {
      state.subscribe_error = ex.what();
    }
  }

  mesh::Participant& participant_;
  bool subscribe_;
  std::map<std::string, std::function<void(TopicState&, const std::string&, const std::string&)>> factories_;
  mutable std::mutex topics_mutex_;
  std::map<std::string, std::unique_ptr<TopicState>> topics_;
  StatsBoard stats_;
  double t_reset_ = mesh::wall_now_s();

 public:
  ~Monitor() {
    // Readers first (no callback runs after their destructor), then the states they write.
    std::lock_guard<std::mutex> lock(topics_mutex_);
    for (auto& [name, s] : topics_) s->reader.reset();
  }
};

std::string fmt(const json& v, int precision = 1) {
  if (v.is_null()) return "-";
  if (v.is_number_float()) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(precision) << v.get<double>();
    return os.str();
  }
  return v.dump();
}

std::string short_type(const std::string& type) {
  // "sensor_msgs::msg::dds_::Image_" -> "sensor_msgs/Image"
  const auto first = type.find("::");
  const auto last = type.rfind("::");
  if (first == std::string::npos || last == first) return type;
  std::string t = type.substr(last + 2);
  if (!t.empty() && t.back() == '_') t.pop_back();
  return type.substr(0, first) + "/" + t;
}

void print_report(const json& j, std::ostream& os) {
  os << "participants: " << j["participants"].size() << "   (measured " << fmt(j["measured_s"]) << " s)\n";
  for (const auto& p : j["participants"])
  {
    std::string addresses;
    for (const auto& a : p["addresses"]) addresses += (addresses.empty() ? "" : ",") + a.get<std::string>();
    os << "  " << std::left << std::setw(28) << p["name"].get<std::string>() << " host " << std::setw(12)
       << p["host"].get<std::string>() << " ns " << std::setw(8) << p["namespace"].get<std::string>() << " at "
       << addresses << "\n";
  }
  os << "topics: " << j["topics"].size() << "\n";
  os << "  " << std::left << std::setw(32) << "topic" << std::setw(28) << "type" << std::right << std::setw(8)
     << "rate" << std::setw(8) << "win" << std::setw(9) << "lat50" << std::setw(9) << "lat99" << std::setw(9) << "age50"
     << std::setw(9) << "gap" << std::setw(7) << "dlmiss" << std::setw(6) << "live" << "\n";
  for (const auto& t : j["topics"]) {
    const json none;
    auto get = [&](const char* k) -> const json& { return t.contains(k) ? t[k] : none; };
    auto sub = [&](const char* k, const char* s) -> const json& {
      return t.contains(k) && t[k].contains(s) ? t[k][s] : none;
    };
    std::string live = t.contains("writers_alive") ? std::to_string(t["writers_alive"].get<int>()) : "-";
    if (t.contains("writers_lost") && t["writers_lost"].get<std::uint64_t>() > 0)
      live += "!" + std::to_string(t["writers_lost"].get<std::uint64_t>());
    os << "  " << std::left << std::setw(32) << t["topic"].get<std::string>() << std::setw(28)
       << short_type(t["type"].get<std::string>()) << std::right << std::setw(8) << fmt(get("rate_hz"))
       << std::setw(8) << fmt(get("window_rate_hz")) << std::setw(9) << fmt(sub("latency_ms", "median"), 2)
       << std::setw(9) << fmt(sub("latency_ms", "p99"), 2) << std::setw(9) << fmt(sub("age_ms", "median"), 1)
       << std::setw(9) << fmt(get("max_gap_ms"), 0) << std::setw(7) << fmt(get("reader_deadline_misses"))
       << std::setw(6) << live << "\n";
    std::string links = "      ";
    for (const auto& w : t["writers"]) links += w.get<std::string>() + " ";
    links += "->";
    for (const auto& r : t["readers"]) links += " " + r.get<std::string>();
    os << links << "\n";
  }
  os << "(rate: mean Hz since start; win: last 2 s; lat: reception - source stamp, ms; age: reception - header"
        " stamp, ms; gap: longest interval, ms; dlmiss: readers' deadline misses; live: writers alive[!lost])\n";
}

void print_isolation(const json& iso, std::ostream& os) {
  if (iso["ok"].get<bool>()) {
    os << "isolation: OK: " << iso["control_participants"] << " control-path participants, "
       << iso["control_readers"] << " readers, " << iso["matches_checked"]
       << " reader-writer matches, none across drones\n";
  } else if (iso["violations"].empty()) {
    os << "isolation: NOTHING TO CHECK: no control-path participant (detector, estimator, avoidance) was discovered\n";
  } else {
    os << "isolation: VIOLATED (" << iso["violations"].size() << "):\n";
    for (const auto& v : iso["violations"]) os << "  " << v["text"].get<std::string>() << "\n";
  }
  for (const auto& w : iso["warnings"]) os << "  warning: " << w.get<std::string>() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "orcamesh_monitor: participants, topics, rates, latency, deadline misses, liveliness and who reads whom\n"
      "in the orcamesh DDS mesh; live view, one-shot report (--once) and the isolation check.\n"
      "Reads: every rt/<ns>/<topic> of a known type (best effort, keep last 1) and rt/<ns>/mesh/stats.\n"
      "Writes: nothing but its own rt/world/mesh/stats. Participant: world/monitor."};
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  bool once = false, check_isolation = false, plain = false, no_subscribe = false;
  double duration_s = 0.0, period_s = 1.0, warmup_s = 0.0, tolerance = 0.1;
  std::string json_path, stalls_path;
  std::vector<std::string> expectations_text;
  std::vector<std::string> control_services = {"detector", "estimator", "avoidance"};
  app.add_flag("--once", once, "count for --duration s, print one report, exit");
  app.add_option("--duration", duration_s, "seconds to observe (--once: default 10; --check-isolation: default 3)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--warmup", warmup_s, "discard the counts of the first S seconds (start-up)")->check(CLI::NonNegativeNumber);
  app.add_option("--period", period_s, "live view refresh period, s")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--plain", plain, "live view as appended plain text (no screen control), for logs");
  app.add_option("--json", json_path, "write the report as JSON here (--once: at the end; live: every period)");
  app.add_flag("--check-isolation", check_isolation,
               "exit 3 unless discovery shows no control-path reader of a drone matching a writer of another drone");
  app.add_option("--control-services", control_services, "services forming a drone's control path")->capture_default_str();
  app.add_option("--expect", expectations_text, "PATTERN=HZ: with --once, exit 4 unless matching topics run at HZ");
  app.add_option("--rate-tolerance", tolerance, "relative tolerance of --expect")->capture_default_str();
  app.add_option("--stalls", stalls_path,
                 "machine stalls, one 'start_s end_s' line each (machine_stall_probe --out), read at the report: "
                 "an --expect topic passes when the range from its mean rate to its rate outside them meets the "
                 "tolerance band")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-subscribe", no_subscribe, "discovery only: do not subscribe to data topics");
  CLI11_PARSE(app, argc, argv);

  try {
    std::vector<observe::RateExpectation> expectations;
    for (const auto& e : expectations_text) expectations.push_back(observe::parse_rate_expectation(e));
    observe::IsolationParams iso;
    iso.control_services = std::set<std::string>(control_services.begin(), control_services.end());

    auto& stop = mesh::ShutdownSignal::install();
    mesh::MeshConfig cfg = mesh_options.resolve();
    if (app.count("--drone") == 0 && !(mesh_options.config_file() && mesh_options.config_file()->has("mesh")))
      cfg.drone = std::string(mesh::topics::world);
    if (mesh_options.config_file()) mesh_options.config_file()->reject_unknown_keys();
    // The monitor must see the whole graph, not only endpoints matching its own: against a
    // discovery server it is always a SUPER_CLIENT (a plain client would see almost nothing
    // and the isolation check would have nothing to check).
    if (cfg.discovery == mesh::DiscoveryMode::server) cfg.discovery_super_client = true;
    mesh::Participant participant(cfg, "monitor");
    Monitor monitor(participant, !no_subscribe);

    if (once || check_isolation) {
      if (duration_s <= 0.0) duration_s = once ? 10.0 : 3.0;
      const auto t0 = std::chrono::steady_clock::now();
      bool warm = warmup_s <= 0.0;
      for (;;) {
        monitor.update();
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!warm && t >= warmup_s) {
          monitor.reset_meters();
          warm = true;
        }
        if (t >= warmup_s + duration_s || stop.requested()) break;
        stop.wait_for(std::chrono::milliseconds(100));
      }
      const std::vector<observe::Stall> stalls =
          stalls_path.empty() ? std::vector<observe::Stall>{} : observe::read_stalls(stalls_path);
      const json j = monitor.report(iso, expectations, tolerance, stalls);
      if (once) print_report(j, std::cout);
      print_isolation(j["isolation"], std::cout);
      if (!expectations.empty()) {
        if (!stalls_path.empty()) std::cout << "machine stalls read: " << stalls.size() << "\n";
        for (const auto& c : j["rates"]["checks"]) {
          std::cout << (c["ok"].get<bool>() ? "rate ok:   " : "rate FAIL: ")
                    << (c["topic"].get<std::string>().empty() ? c["pattern"].get<std::string>()
                                                               : c["topic"].get<std::string>())
                    << " " << fmt(c["measured_hz"]) << " Hz";
          if (c["stalled_s"].get<double>() > 0.0)
            std::cout << " (" << fmt(c["outside_stalls_hz"]) << " Hz outside " << fmt(c["stalled_s"], 2)
                      << " s of machine stalls)";
          std::cout << ", expected " << fmt(c["expected_hz"]) << " Hz +-" << tolerance * 100 << " %";
          if (!c["ok"].get<bool>()) std::cout << ": " << c["why"].get<std::string>();
          std::cout << "\n";
        }
      }
      if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
      if (check_isolation && !j["isolation"]["ok"].get<bool>()) return 3;
      if (!expectations.empty() && !j["rates"]["ok"].get<bool>()) return 4;
      return 0;
    }

    // Live view.
    auto next = std::chrono::steady_clock::now();
    const auto t0 = next;
    bool warm = warmup_s <= 0.0;
    while (!stop.requested()) {
      monitor.update();
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!warm && t >= warmup_s) {
        monitor.reset_meters();
        warm = true;
      }
      if (duration_s > 0.0 && t >= warmup_s + duration_s) break;
      if (std::chrono::steady_clock::now() >= next) {
        const json j = monitor.report(iso, expectations, tolerance);
        std::ostringstream os;
        if (!plain) os << "\033[H\033[2J";
        os << "orcamesh_monitor  domain " << cfg.domain_id << "  discovery " << mesh::to_string(cfg.discovery) << "\n";
        print_report(j, os);
        print_isolation(j["isolation"], os);
        std::cout << os.str() << std::flush;
        if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
        next += std::chrono::milliseconds(static_cast<int>(period_s * 1000));
      }
      stop.wait_for(std::chrono::milliseconds(200));
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "orcamesh_monitor: " << e.what() << "\n";
    return 1;
  }
}
