// orcamesh_ros2_client: a ROS 2 user's view of a running orcamesh flight, through Eclipse Cyclone
// DDS (the vendor behind rmw_cyclonedds_cpp) and IDL in rosidl's form, independent of the
// project's Fast DDS code and idl/. It
//   - discovers the mesh's participants (their names) and every rt/ publication, and checks each
//     one's ROS 2 type name and offered QoS against topic_table.cpp;
//   - reads every rt/ topic with the rclcpp profile a ROS 2 node would use (SensorDataQoS for
//     images and odometry, QoS(10) for the control path, transient local for latched status) and
//     checks every payload (payload_checks.cpp), the stamps per writer and against motion capture;
//   - flies --pilot-drone as a ROS 2 teleop node would: writes its preferred_velocity (world frame,
//     geometry_msgs/TwistStamped) and checks, from the drone's avoidance/status and cmd_velocity,
//     that its avoidance took each of two velocities in turn, and which participants read it.
// Exit 0 when every check passed (last line PASS), 1 with a FAIL line per unmet check.

#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "client_report.hpp"
#include "cyclone_config.hpp"
#include "payload_checks.hpp"
#include "topic_table.hpp"

namespace orcamesh::ros2_client {
namespace {

std::atomic<bool> g_stop{false};  // SIGINT/SIGTERM: end the run and judge what was seen
void on_signal(int) { g_stop.store(true); }

struct Options {
  std::uint32_t domain = 0;
  CycloneSetup cyclone;
  Expect expect;
  std::string pilot_drone = "drone1";
  std::string writer_qos = "ros2_default";
  std::vector<std::string> participants;   ///< names that must be discovered
  std::vector<std::string> pilot_readers;  ///< participants that must read the preferred velocity
  double timeout_s = 45;
  std::uint64_t min_samples = 5;
  double stamp_window_s = 3.0;
  /// > 0: only listen, until SIGINT/SIGTERM or this long, and pass when nothing of the mesh was
  /// discovered (the client cannot join this discovery mode; see README.md here).
  double expect_alone_s = 0;
};

double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
std::string guid_text(const dds_guid_t& g) {
  std::string s;
  char b[3];
  for (unsigned char c : g.v) {
    std::snprintf(b, sizeof b, "%02x", c);
    s += b;
  }
  return s;
}
void check_dds(dds_return_t rc, const char* what) {
  if (rc < 0) throw std::runtime_error(std::string(what) + ": " + dds_strretcode(rc));
}

/// The ROS 2 teleop side: two velocities in turn, each until the avoidance has reported taking it;
/// then it stops writing, as a teleop node that dies (its writer offers no deadline or lease with
/// ROS 2's default QoS), and the avoidance must fall back to hovering on its own clock.
struct Pilot {
  struct Phase {
    double x, y, z;
    std::uint64_t statuses = 0;  ///< avoidance/status samples with v_pref_world == this, not hovering
    std::uint64_t commands = 0;  ///< cmd_velocity samples within 0.02 m/s of this
  };
  std::vector<Phase> phases{{0.4, 0.1, 0.0}, {0.6, -0.1, 0.0}};
  std::size_t current = 0;
  std::uint64_t hovers_after_stop = 0;  ///< statuses in the no-preferred-velocity hover after the writes stopped
  static constexpr std::uint64_t kStatusesPerPhase = 10;

  const Phase& now() const { return phases[std::min(current, phases.size() - 1)]; }
  void on_status(const orcamesh_msgs_msg_dds__AvoidanceStatus_& s) {
    if (done()) {
      if (s.mode == 1 && s.mode_reason != nullptr && std::strcmp(s.mode_reason, "hover_no_preferred") == 0) {
        ++hovers_after_stop;
      }
      return;
    }
    Phase& p = phases[current];
    const auto& v = s.v_pref_world;
    // Taken into a decision: not the hover failsafe (it reports v_pref while it hovers, e.g.
    // before the world's first odometry).
    if (s.mode != 1 && std::abs(v.x - p.x) < 1e-9 && std::abs(v.y - p.y) < 1e-9 && std::abs(v.z - p.z) < 1e-9) {
      if (++p.statuses >= kStatusesPerPhase) ++current;
    }
  }
  void on_command(const geometry_msgs_msg_dds__TwistStamped_& c) {
    if (done()) return;
    Phase& p = phases[current];
    const auto& v = c.twist.linear;
    if (std::hypot(v.x - p.x, v.y - p.y, v.z - p.z) < 0.02) ++p.commands;
  }
  bool done() const { return current >= phases.size(); }
};

dds_qos_t* pilot_writer_qos(const std::string& kind) {
  dds_qos_t* q = make_qos(Ros2Profile::default_qos);
  if (kind == "mesh") {
    // rclcpp::QoS(10).deadline(100ms).liveliness(MANUAL_BY_TOPIC).liveliness_lease_duration(500ms):
    // what the mesh's control readers request today (deploy/qos/README.md).
    dds_qset_deadline(q, DDS_MSECS(100));
    dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_TOPIC, DDS_MSECS(500));
  } else if (kind != "ros2_default") {
    dds_delete_qos(q);
    throw std::invalid_argument("--writer-qos: '" + kind + "' is not mesh or ros2_default");
  }
  return q;
}

class Client {
 public:
  explicit Client(const Options& o) : o_(o) {
    const std::string xml = cyclone_config_xml(o.cyclone);
    check_dds(dds_create_domain(o.domain, xml.c_str()), "dds_create_domain");
    dds_qos_t* pq = dds_create_qos();
    dds_qset_entity_name(pq, "ros2_cyclone_client");
    dds_qset_ignorelocal(pq, DDS_IGNORELOCAL_PARTICIPANT);
    participant_ = dds_create_participant(o.domain, pq, nullptr);
    dds_delete_qos(pq);
    check_dds(participant_, "dds_create_participant");
    check_dds(dds_get_guid(participant_, &own_guid_), "dds_get_guid");
    participants_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
    check_dds(participants_reader_, "reader of DCPSParticipant");
    publications_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    check_dds(publications_reader_, "reader of DCPSPublication");

    pilot_topic_name_ = "rt/" + o.pilot_drone + "/preferred_velocity";
    dds_qos_t* wq = pilot_writer_qos(o.writer_qos);
    writer_ = dds_create_writer(participant_, topic_for(pilot_topic_name_, &geometry_msgs_msg_dds__TwistStamped__desc),
                                wq, nullptr);
    dds_delete_qos(wq);
    check_dds(writer_, "writer of preferred_velocity");
    for (const auto& t : expected_topics(o.expect.drones)) {
      if (t != pilot_topic_name_) required_.push_back(t);  // the client is that topic's only writer
    }
  }
  ~Client() { dds_delete(participant_); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// --expect-alone: listens and returns a failure per participant or rt/ topic discovered.
  std::vector<std::string> run_alone() {
    const auto start = std::chrono::steady_clock::now();
    while (!g_stop.load() && std::chrono::steady_clock::now() - start < std::chrono::duration<double>(o_.expect_alone_s)) {
      take_participants();
      take_publications();
      write_preferred();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::vector<std::string> fails;
    for (const auto& [guid, name] : participant_names_) fails.push_back("participant " + name + " discovered");
    for (const auto& [topic, r] : results_) fails.push_back("topic " + topic + " discovered");
    std::printf("ros2 client: %zu participants and %zu rt/ topics discovered in %.1f s (expected none)\n",
                participant_names_.size(), results_.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (!fails.empty()) {
      fails.push_back("the client joined a mesh it was expected not to reach: update README.md and this test");
    }
    return fails;
  }

  /// Runs until every check can be judged or the timeout; returns the failures.
  std::vector<std::string> run() {
    const auto start = std::chrono::steady_clock::now();
    auto next_write = start;
    bool complete = false;
    while (!complete && !g_stop.load() &&
           std::chrono::steady_clock::now() - start < std::chrono::duration<double>(o_.timeout_s)) {
      take_participants();
      take_publications();
      take_samples();
      if (std::chrono::steady_clock::now() >= next_write) {
        write_preferred();
        next_write += std::chrono::milliseconds(50);  // 20 Hz on the client's own clock
      }
      complete = all_seen();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::printf("ros2 client: %s after %.1f s\n", complete ? "all seen" : g_stop.load() ? "stopped" : "timed out",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return judge();
  }

 private:
  dds_entity_t topic_for(const std::string& name, const dds_topic_descriptor_t* desc) {
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    const dds_entity_t t = dds_create_topic(participant_, desc, name.c_str(), nullptr, nullptr);
    check_dds(t, ("topic " + name).c_str());
    topics_.emplace(name, t);
    return t;
  }

  bool own(const dds_guid_t& participant_key) const {
    return std::memcmp(participant_key.v, own_guid_.v, sizeof own_guid_.v) == 0;
  }

  void take_participants() {
    void* ptrs[16] = {nullptr};
    dds_sample_info_t infos[16];
    const int n = dds_take(participants_reader_, ptrs, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(ptrs[i]);
      if (own(p->key)) continue;
      char* name = nullptr;
      participant_names_[guid_text(p->key)] = dds_qget_entity_name(p->qos, &name) && name ? name : "?";
      dds_free(name);
    }
    if (n > 0) dds_return_loan(participants_reader_, ptrs, n);
  }

  void take_publications() {
    void* ptrs[16] = {nullptr};
    dds_sample_info_t infos[16];
    const int n = dds_take(publications_reader_, ptrs, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(ptrs[i]);
      if (own(e->participant_key) || std::strncmp(e->topic_name, "rt/", 3) != 0) continue;
      on_publication(e->topic_name, guid_text(e->key), e->type_name, qos_view(e->qos));
    }
    if (n > 0) dds_return_loan(publications_reader_, ptrs, n);
  }

  void on_publication(const std::string& topic, const std::string& writer, const std::string& type,
                      const QosView& offered) {
    TopicResult& r = results_[topic];
    r.topic = topic;
    if (!writers_[topic].insert(writer).second) return;  // already judged
    r.writers = static_cast<std::uint32_t>(writers_[topic].size());
    r.offered = offered;
    if (r.spec == nullptr) r.spec = find_spec(topic, r.ns);
    if (r.spec == nullptr) return;
    if (type != r.spec->type_name) r.errors.push_back("type " + type + ", a ROS 2 node expects " + std::string(r.spec->type_name));
    if (!same(offered, r.spec->offered)) {
      r.errors.push_back("offers " + to_string(offered) + ", documented " + to_string(r.spec->offered));
    }
    if (readers_.count(topic) == 0) {
      dds_qos_t* q = make_qos(r.spec->profile);
      const dds_entity_t reader = dds_create_reader(participant_, topic_for(topic, r.spec->descriptor), q, nullptr);
      dds_delete_qos(q);
      check_dds(reader, ("reader of " + topic).c_str());
      readers_.emplace(topic, reader);
    }
  }

  void take_samples() {
    for (const auto& [topic, reader] : readers_) {
      TopicResult& r = results_[topic];
      void* ptrs[32] = {nullptr};
      dds_sample_info_t infos[32];
      const int n = dds_take(reader, ptrs, infos, 32, 32);
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        record_sample(r, ptrs[i], infos[i].publication_handle, o_.expect);
        if (r.ns == o_.pilot_drone && r.spec->relative == "avoidance/status") {
          pilot_.on_status(*static_cast<const orcamesh_msgs_msg_dds__AvoidanceStatus_*>(ptrs[i]));
        } else if (r.ns == o_.pilot_drone && r.spec->relative == "cmd_velocity") {
          pilot_.on_command(*static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(ptrs[i]));
        }
      }
      if (n > 0) dds_return_loan(reader, ptrs, n);
    }
  }

  void write_preferred() {
    if (pilot_.done()) return;  // the teleop node is gone
    geometry_msgs_msg_dds__TwistStamped_ m{};
    const double now = wall_now_s();
    m.header.stamp.sec = static_cast<std::int32_t>(std::floor(now));
    m.header.stamp.nanosec = std::min<std::uint32_t>(static_cast<std::uint32_t>((now - std::floor(now)) * 1e9), 999999999u);
    char world[] = "world";
    m.header.frame_id = world;
    const auto& p = pilot_.now();
    m.twist.linear = {p.x, p.y, p.z};
    if (dds_write(writer_, &m) < 0) ++write_failures_;
  }

  std::set<std::string> pilot_reader_names() const {
    std::set<std::string> names;
    dds_instance_handle_t handles[64];
    const dds_return_t n = dds_get_matched_subscriptions(writer_, handles, 64);
    for (dds_return_t i = 0; i < n; ++i) {
      dds_builtintopic_endpoint_t* e = dds_get_matched_subscription_data(writer_, handles[i]);
      if (e == nullptr) continue;
      const auto it = participant_names_.find(guid_text(e->participant_key));
      names.insert(it == participant_names_.end() ? "?" : it->second);
      dds_builtintopic_free_endpoint(e);
    }
    return names;
  }

  bool all_seen() const {
    for (const auto& t : required_) {
      const auto it = results_.find(t);
      if (it == results_.end() || it->second.samples < o_.min_samples) return false;
    }
    std::set<std::string> names;
    for (const auto& [guid, name] : participant_names_) names.insert(name);
    for (const auto& p : o_.participants) {
      if (names.count(p) == 0) return false;
    }
    const auto readers = pilot_reader_names();
    for (const auto& p : o_.pilot_readers) {
      if (readers.count(p) == 0) return false;
    }
    return pilot_.done() && pilot_.phases.back().commands > 0 && pilot_.hovers_after_stop > 0;
  }

  std::vector<std::string> judge() {
    for (auto& [topic, r] : results_) {
      const auto it = readers_.find(topic);
      if (it == readers_.end()) continue;
      dds_subscription_matched_status_t m{};
      dds_requested_incompatible_qos_status_t q{};
      dds_get_subscription_matched_status(it->second, &m);
      dds_get_requested_incompatible_qos_status(it->second, &q);
      r.matched = m.current_count;
      r.incompatible = q.total_count;
    }
    print_topics(results_);
    auto fails = judge_topics(results_, required_, o_.min_samples, o_.stamp_window_s);

    std::set<std::string> names;
    for (const auto& [guid, name] : participant_names_) names.insert(name);
    std::string listed;
    for (const auto& n : names) listed += " " + n;
    std::printf("participants %zu:%s\n", names.size(), listed.c_str());
    for (const auto& p : o_.participants) {
      if (names.count(p) == 0) fails.push_back("participant " + p + " not discovered");
    }

    dds_offered_incompatible_qos_status_t wq{};
    dds_get_offered_incompatible_qos_status(writer_, &wq);
    const auto readers = pilot_reader_names();
    std::string heard;
    for (const auto& n : readers) heard += " " + n;
    std::printf("pilot %s qos %s heard_by%s incompatible_readers %u write_failures %llu\n", pilot_topic_name_.c_str(),
                o_.writer_qos.c_str(), heard.c_str(), wq.total_count, static_cast<unsigned long long>(write_failures_));
    if (wq.total_count > 0) fails.push_back(pilot_topic_name_ + ": " + std::to_string(wq.total_count) + " readers refused the ROS 2 writer's QoS");
    for (const auto& p : o_.pilot_readers) {
      if (readers.count(p) == 0) fails.push_back(pilot_topic_name_ + ": " + p + " does not read it");
    }
    std::printf("pilot stopped writing: avoidance hover_no_preferred statuses after it %llu\n",
                static_cast<unsigned long long>(pilot_.hovers_after_stop));
    if (pilot_.hovers_after_stop == 0) {
      fails.push_back(o_.pilot_drone + "'s avoidance did not hover (hover_no_preferred) after the ROS 2 writer stopped");
    }
    for (std::size_t i = 0; i < pilot_.phases.size(); ++i) {
      const auto& p = pilot_.phases[i];
      std::printf("pilot phase %zu v_pref (%.2f, %.2f, %.2f): avoidance statuses %llu commands %llu\n", i, p.x, p.y, p.z,
                  static_cast<unsigned long long>(p.statuses), static_cast<unsigned long long>(p.commands));
      if (p.statuses < Pilot::kStatusesPerPhase) {
        fails.push_back(o_.pilot_drone + "'s avoidance reported phase " + std::to_string(i) + "'s preferred velocity " +
                        std::to_string(p.statuses) + " times, expected >= " + std::to_string(Pilot::kStatusesPerPhase));
      }
      if (p.commands == 0) {
        fails.push_back(o_.pilot_drone + "'s cmd_velocity never came within 0.02 m/s of phase " + std::to_string(i) +
                        "'s preferred velocity");
      }
    }
    return fails;
  }

  Options o_;
  dds_entity_t participant_ = 0, participants_reader_ = 0, publications_reader_ = 0, writer_ = 0;
  dds_guid_t own_guid_{};
  std::string pilot_topic_name_;
  std::vector<std::string> required_;
  std::map<std::string, dds_entity_t> topics_, readers_;
  std::map<std::string, TopicResult> results_;
  std::map<std::string, std::set<std::string>> writers_;  ///< topic -> GUIDs of its discovered writers
  std::map<std::string, std::string> participant_names_;  ///< GUID -> name
  Pilot pilot_;
  std::uint64_t write_failures_ = 0;
};

}  // namespace
}  // namespace orcamesh::ros2_client

int main(int argc, char** argv) {
  using namespace orcamesh::ros2_client;
  Options o;
  CLI::App app{"A ROS 2 user's client of an orcamesh flight over Cyclone DDS: reads and checks every rt/ topic, "
               "flies --pilot-drone's preferred velocity"};
  app.add_option("--domain", o.domain, "DDS domain id")->required();
  app.add_option("--drones", o.expect.drones, "every drone of the flight")->required()->delimiter(',');
  app.add_option("--peer", o.cyclone.peers, "discovery peer ADDR or ADDR:PORT (repeatable)")->capture_default_str();
  app.add_option("--cyclone-trace", o.cyclone.trace_file, "write Cyclone's finest trace to this file");
  app.add_option("--pilot-drone", o.pilot_drone, "the drone whose preferred velocity this client writes")->capture_default_str();
  app.add_option("--writer-qos", o.writer_qos, "mesh (deadline 100 ms, manual-by-topic lease 500 ms) | ros2_default")
      ->capture_default_str();
  app.add_option("--image-width", o.expect.image_width_px, "the scenario's camera width, px")->required();
  app.add_option("--image-height", o.expect.image_height_px, "the scenario's camera height, px")->required();
  app.add_option("--hfov-deg", o.expect.hfov_deg, "the scenario's camera horizontal field of view, deg")->required();
  app.add_option("--max-speed", o.expect.max_speed_mps, "the vehicle's speed limit, m/s")->required();
  app.add_option("--participant", o.participants, "a participant name that must be discovered (repeatable)");
  app.add_option("--pilot-reader", o.pilot_readers, "a participant that must read the preferred velocity (repeatable)");
  app.add_option("--timeout", o.timeout_s, "give up after this long, s")->capture_default_str();
  app.add_option("--min-samples", o.min_samples, "samples each topic must deliver")->capture_default_str();
  app.add_option("--expect-alone", o.expect_alone_s,
                 "only listen, until SIGINT/SIGTERM or this long, s, and pass when nothing of the mesh was discovered");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    Client client(o);
    const auto fails = o.expect_alone_s > 0 ? client.run_alone() : client.run();
    for (const auto& f : fails) std::printf("FAIL %s\n", f.c_str());
    std::printf("%s\n", fails.empty() ? "PASS" : "FAIL");
    return fails.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orcamesh_ros2_client: %s\n", e.what());
    return 2;
  }
}
