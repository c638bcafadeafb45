// orcamesh_ros2_client: a ROS 2 user's view of a running orcamesh flight, through Eclipse Cyclone
// DDS (the vendor behind rmw_cyclonedds_cpp) and IDL in rosidl's form, independent of the
// project's Fast DDS code and idl/. It
//   - discovers the mesh's participants (their names) and every rt/ publication, and checks each
//     one's ROS 2 type name and offered QoS against topic_table.cpp;
//   - reads every rt/ topic with the rclcpp profile a ROS 2 node would use (SensorDataQoS for
//     images and odometry, QoS(10) for the control path, transient local for latched status) and
//     checks every payload (payload_checks.cpp), the stamps per writer and against motion capture;
//   - reads ros_discovery_info as ROS 2 tools do (ros_graph_check.hpp) and checks that every
//     --participant is announced as node /<ns>/<name> with exactly its discovered endpoints;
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
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "client_report.hpp"
#include "cyclone_config.hpp"
#include "payload_checks.hpp"
#include "rmw_dds_common/msg/dds_/ParticipantEntitiesInfo_.h"
#include "ros_graph_check.hpp"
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
    subscriptions_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
    check_dds(subscriptions_reader_, "reader of DCPSSubscription");
    // As rmw reads it: reliable, transient local, keep all (one keyless instance for every writer).
    dds_qos_t* gq = dds_create_qos();
    dds_qset_reliability(gq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(gq, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(gq, DDS_HISTORY_KEEP_ALL, 0);
    graph_reader_ = dds_create_reader(
        participant_, topic_for(kGraphTopic, &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc), gq, nullptr);
    dds_delete_qos(gq);
    check_dds(graph_reader_, "reader of ros_discovery_info");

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
      take_subscriptions();
      take_graph();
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

  // Takes what `reader` holds (16 at a time) and calls fn(sample, info) for each.
  template <class Fn>
  static void take_each(dds_entity_t reader, Fn fn) {
    void* ptrs[16] = {nullptr};
    dds_sample_info_t infos[16];
    const int n = dds_take(reader, ptrs, infos, 16, 16);
    for (int i = 0; i < n; ++i) fn(ptrs[i], infos[i]);
    if (n > 0) dds_return_loan(reader, ptrs, n);
  }

  void take_participants() {
    take_each(participants_reader_, [this](const void* sample, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(sample);
      if (own(p->key)) return;
      char* name = nullptr;
      const std::string guid = guid_text(p->key);
      participant_names_[guid] = dds_qget_entity_name(p->qos, &name) && name ? name : "?";
      dds_free(name);
      void* user_data = nullptr;
      std::size_t size = 0;
      Discovered& d = discovered_[guid];
      d.name = participant_names_[guid];
      if (dds_qget_userdata(p->qos, &user_data, &size) && user_data != nullptr) {
        d.user_data.assign(static_cast<const char*>(user_data), size);
      }
      dds_free(user_data);
    });
  }

  void take_publications() { take_endpoints(publications_reader_, true); }
  void take_subscriptions() { take_endpoints(subscriptions_reader_, false); }

  // Every endpoint of every participant (for the graph check), and each rt/ publication's checks.
  void take_endpoints(dds_entity_t builtin_reader, bool writers) {
    take_each(builtin_reader, [this, writers](const void* sample, const dds_sample_info_t& info) {
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(sample);
      const bool alive = info.instance_state == DDS_IST_ALIVE;
      if (!alive) {  // a deleted endpoint: only its key is valid
        for (auto& [guid, d] : discovered_) (writers ? d.writers : d.readers).erase(guid_text(e->key));
      }
      if (!info.valid_data || !alive || own(e->participant_key)) return;
      if (std::strcmp(e->topic_name, kGraphTopic) != 0) {
        auto& d = discovered_[guid_text(e->participant_key)];
        (writers ? d.writers : d.readers).insert(guid_text(e->key));
      }
      if (!writers || std::strncmp(e->topic_name, "rt/", 3) != 0) return;
      on_publication(e->topic_name, guid_text(e->key), e->type_name, qos_view(e->qos));
    });
  }

  static std::string gid_text(const rmw_dds_common_msg_dds__Gid_& g) {
    dds_guid_t guid;
    std::memcpy(guid.v, g.data, sizeof guid.v);
    return guid_text(guid);
  }
  static std::set<std::string> gid_set(const dds_sequence_rmw_dds_common_msg_dds__Gid_& seq) {
    std::set<std::string> out;
    for (std::uint32_t i = 0; i < seq._length; ++i) out.insert(gid_text(seq._buffer[i]));
    return out;
  }
  void take_graph() {
    take_each(graph_reader_, [this](const void* sample, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      const auto* m = static_cast<const rmw_dds_common_msg_dds__ParticipantEntitiesInfo_*>(sample);
      Announced& a = announced_[gid_text(m->gid)];
      a.gid = gid_text(m->gid);
      a.nodes.clear();
      ++a.samples;
      for (std::uint32_t k = 0; k < m->node_entities_info_seq._length; ++k) {
        const auto& node = m->node_entities_info_seq._buffer[k];
        a.nodes.push_back({node.node_namespace, node.node_name, gid_set(node.reader_gid_seq), gid_set(node.writer_gid_seq)});
      }
    });
  }

  // Graph errors of every --participant, by name (its discovered endpoints against its announcement).
  std::vector<std::string> graph_fails() const {
    std::vector<std::string> fails;
    for (const auto& name : o_.participants) {
      bool found = false;
      for (const auto& [guid, d] : discovered_) {
        if (d.name != name) continue;
        found = true;
        const auto it = announced_.find(guid);
        for (auto& e : graph_errors(d, it == announced_.end() ? nullptr : &it->second)) fails.push_back(std::move(e));
      }
      if (!found) fails.push_back(name + ": not discovered (no graph to check)");
    }
    return fails;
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
    if (graph_fails().empty()) graph_consistent_ = true;  // every announcement matched discovery at once
    return graph_consistent_ && pilot_.done() && pilot_.phases.back().commands > 0 && pilot_.hovers_after_stop > 0;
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
    for (const auto& [guid, d] : discovered_) {
      if (std::find(o_.participants.begin(), o_.participants.end(), d.name) == o_.participants.end()) continue;
      const auto it = announced_.find(guid);
      std::printf("ros2 graph: participant %s gid %s node %s; discovered readers %zu writers %zu\n", d.name.c_str(),
                  guid.c_str(), describe(it == announced_.end() ? nullptr : &it->second).c_str(), d.readers.size(),
                  d.writers.size());
    }
    const auto graph_now = graph_fails();
    std::printf("ros2 graph: every participant's announcement matched its discovered endpoints: %s (now: %zu differences)\n",
                graph_consistent_ ? "yes" : "never", graph_now.size());
    if (!graph_consistent_) {
      for (const auto& f : graph_now) fails.push_back("ros_discovery_info: " + f);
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

  static constexpr const char* kGraphTopic = "ros_discovery_info";  // no rt/: rmw's own topic
  Options o_;
  dds_entity_t participant_ = 0, participants_reader_ = 0, publications_reader_ = 0, subscriptions_reader_ = 0,
               graph_reader_ = 0, writer_ = 0;
  std::map<std::string, Discovered> discovered_;  ///< participant GUID -> what discovery shows
  std::map<std::string, Announced> announced_;    ///< participant GID -> its ros_discovery_info
  mutable bool graph_consistent_ = false;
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
  std::string security_dir, identity;
  app.add_option("--security-dir", security_dir,
                 "DDS Security: deploy/security/make-pki.sh's folder (its CA, governance, identities); default none");
  app.add_option("--identity", identity, "DDS Security: the identity under --security-dir/identities/ to use");
  CLI11_PARSE(app, argc, argv);
  if (security_dir.empty() != identity.empty()) {
    std::fprintf(stderr, "orcamesh_ros2_client: --security-dir and --identity go together\n");
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (!security_dir.empty()) o.cyclone.security = security_from_pki(ORCAMESH_CYCLONE_SECURITY_PLUGINS, security_dir, identity);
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
