#include "orcamesh/observe/graph.hpp"

#include <algorithm>
#include <map>
#include <tuple>

namespace orcamesh::observe {

const ParticipantInfo* Graph::owner(const EndpointInfo& e) const {
  for (const ParticipantInfo& p : participants)
    if (p.guid_prefix == e.participant_guid_prefix) return &p;
  return nullptr;
}

bool split_topic(const std::string& dds_topic, std::string& ns, std::string& rest) {
  if (dds_topic.rfind("rt/", 0) != 0) return false;
  const auto slash = dds_topic.find('/', 3);
  if (slash == std::string::npos || slash == 3 || slash + 1 >= dds_topic.size()) return false;
  ns = dds_topic.substr(3, slash - 3);
  rest = dds_topic.substr(slash + 1);
  return true;
}

std::vector<TopicLinks> topic_links(const Graph& graph, bool include_local) {
  std::map<std::pair<std::string, std::string>, std::pair<std::set<std::string>, std::set<std::string>>> by_topic;
  for (const EndpointInfo& e : graph.endpoints) {
    const ParticipantInfo* p = graph.owner(e);
    if (p && p->local && !include_local) continue;
    const std::string who = p ? (p->name.empty() ? p->guid_prefix : p->name) : "?" + e.participant_guid_prefix;
    auto& entry = by_topic[{e.topic, e.type}];
    (e.is_writer ? entry.first : entry.second).insert(who);
  }
  std::vector<TopicLinks> out;
  for (const auto& [key, ends] : by_topic) {
    TopicLinks l;
    l.topic = key.first;
    l.type = key.second;
    l.writers.assign(ends.first.begin(), ends.first.end());
    l.readers.assign(ends.second.begin(), ends.second.end());
    out.push_back(l);
  }
  return out;
}

std::string Violation::describe() const {
  auto host = [](const std::string& h) { return h.empty() ? std::string() : " (host " + h + ")"; };
  return reader_participant + host(reader_host) + " reads " + topic + " from " + writer_participant +
         host(writer_host) + ": " + reason;
}

IsolationResult check_isolation(const Graph& graph_in, const IsolationParams& params) {
  IsolationResult result;
  // A certified identity replaces what the participant announces about itself.
  Graph graph = graph_in;
  for (ParticipantInfo& p : graph.participants) {
    if (p.identity.empty()) continue;
    const auto dot = p.identity.find('.');
    const std::string ns = p.identity.substr(0, dot);
    const std::string certified = dot == std::string::npos ? p.identity : ns + "/" + p.identity.substr(dot + 1);
    if (certified != p.name || (!p.drone.empty() && p.drone != ns)) {
      result.warnings.push_back("participant " + p.name + " (namespace " + p.drone + ") is certified as " +
                                p.identity + "; checked as " + certified);
    }
    p.name = certified;
    p.drone = ns;
  }
  std::set<std::string> control;  // guid prefixes of control-path participants
  for (const ParticipantInfo& p : graph.participants) {
    const auto slash = p.name.find('/');
    if (slash == std::string::npos) continue;
    const std::string prefix = p.name.substr(0, slash);
    const std::string service = p.name.substr(slash + 1);
    if (!params.control_services.count(service)) continue;
    const std::string drone = p.drone.empty() ? prefix : p.drone;
    if (params.stand_in_namespaces.count(drone)) continue;
    if (!p.drone.empty() && p.drone != prefix)
      result.warnings.push_back("participant " + p.name + " announces namespace " + p.drone +
                                "; checked as " + p.drone);
    control.insert(p.guid_prefix);
    ++result.control_participants;
  }
  for (const EndpointInfo& r : graph.endpoints) {
    if (r.is_writer || !control.count(r.participant_guid_prefix)) continue;
    const ParticipantInfo* rp = graph.owner(r);
    const std::string drone = rp->drone.empty() ? rp->name.substr(0, rp->name.find('/')) : rp->drone;
    ++result.control_readers;
    std::string ns, rest;
    const bool own_topic = split_topic(r.topic, ns, rest) && ns == drone;
    bool matched = false;
    for (const EndpointInfo& w : graph.endpoints) {
      if (!w.is_writer || w.topic != r.topic || w.type != r.type) continue;
      matched = true;
      ++result.matches_checked;
      const ParticipantInfo* wp = graph.owner(w);
      std::string writer_drone = wp ? wp->drone : "";
      if (wp && writer_drone.empty()) writer_drone = wp->name.substr(0, wp->name.find('/'));
      std::string reason;
      if (!own_topic) {
        reason = ns == "world" ? "a drone's control path reads ground truth"
                               : "topic outside the drone's own namespace " + drone;
      } else if (!wp) {
        reason = "writer of unknown participant";
      } else if (writer_drone != drone && !params.stand_in_namespaces.count(writer_drone)) {
        reason = "writer belongs to " + (writer_drone.empty() ? std::string("an unnamed participant") : writer_drone);
      }
      if (reason.empty()) continue;
      Violation v;
      v.reader_participant = rp->name;
      v.reader_drone = drone;
      v.reader_host = rp->host;
      v.topic = r.topic;
      v.writer_participant = wp ? wp->name : "?" + w.participant_guid_prefix;
      v.writer_drone = writer_drone;
      v.writer_host = wp ? wp->host : "";
      v.reason = reason;
      result.violations.push_back(v);
    }
    if (!matched && !own_topic)
      result.warnings.push_back(rp->name + " has a reader on " + r.topic + " outside namespace " + drone +
                                " (no writer yet)");
  }
  return result;
}

}  // namespace orcamesh::observe
