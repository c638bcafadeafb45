#include "orcamesh/sim/start_gate.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "orcamesh/mesh/mesh.hpp"

namespace orcamesh::sim {

namespace {

struct Needed {
  std::string who;  // "drone1/detector"
  bool writer = false;
  std::string topic;  // "rt/drone1/camera/image"
  std::string text() const { return who + (writer ? " writing " : " reading ") + topic; }
};

std::vector<Needed> needed(const world::Scenario& sc, const StartGateNeeds& needs) {
  std::vector<Needed> out;
  const std::string mocap = mesh::topics::name(mesh::topics::world, mesh::topics::mocap);
  for (const world::DroneSpec& d : sc.drones) {
    if (needs.drones && d.cooperative) {
      out.push_back({d.name + "/detector", false, mesh::topics::name(d.name, mesh::topics::camera_image)});
      out.push_back({d.name + "/estimator", false, mesh::topics::name(d.name, mesh::topics::odometry)});
      out.push_back({d.name + "/avoidance", true, mesh::topics::name(d.name, mesh::topics::cmd_velocity)});
    }
    if (needs.pilots) out.push_back({d.name + "/pilot", false, mocap});
  }
  if (needs.logger) out.push_back({std::string(mesh::topics::world) + "/groundtruth_logger", false, mocap});
  return out;
}

// Who a participant is: its certified identity ("drone1.detector" -> "drone1/detector") when it
// has one, else the name it gives.
std::string who(const mesh::DiscoveredParticipant& p) {
  if (p.identity.empty()) return p.name;
  std::string s = p.identity;
  if (const auto dot = s.find('.'); dot != std::string::npos) s[dot] = '/';
  return s;
}

}  // namespace

StartGateNeeds parse_start_gate_needs(std::string_view list) {
  StartGateNeeds n;
  if (list.empty() || list == "none") return n;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string_view item = list.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (item == "drones") {
      n.drones = true;
    } else if (item == "pilots") {
      n.pilots = true;
    } else if (item == "logger") {
      n.logger = true;
    } else {
      throw std::invalid_argument("--start-gate: unknown item '" + std::string(item) +
                                  "' (a list of drones, pilots, logger; or none)");
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return n;
}

std::vector<std::string> missing_for_start(const world::Scenario& scenario, const StartGateNeeds& needs,
                                           const mesh::DiscoveryGraph& graph) {
  std::vector<std::string> missing;
  for (const Needed& n : needed(scenario, needs)) {
    bool found = false;
    for (const mesh::DiscoveredParticipant& p : graph.participants) {
      if (p.local || who(p) != n.who) continue;
      for (const mesh::DiscoveredEndpoint& e : graph.endpoints) {
        if (e.participant_guid_prefix == p.guid_prefix && e.is_writer == n.writer && e.topic == n.topic) found = true;
      }
    }
    if (!found) missing.push_back(n.text());
  }
  return missing;
}

double wait_for_start(mesh::Participant& participant, const world::Scenario& scenario, const StartGateNeeds& needs,
                      double timeout_s, const mesh::ShutdownSignal& stop) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto waited = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  if (!needs.any()) return 0.0;
  std::vector<std::string> missing = missing_for_start(scenario, needs, participant.discovery().snapshot());
  if (!missing.empty()) {
    spdlog::info("orcamesh_sim: the world waits (at most {:.0f} s) for {} endpoints, e.g. {}", timeout_s,
                 missing.size(), missing.front());
  }
  while (!missing.empty() && !stop.requested() && waited() < timeout_s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    missing = missing_for_start(scenario, needs, participant.discovery().snapshot());
  }
  if (!missing.empty()) {
    if (!stop.requested()) {
      std::string list;
      for (const std::string& m : missing) list += (list.empty() ? "" : "; ") + m;
      spdlog::warn("orcamesh_sim: start gate: {:.1f} s passed and {} are missing ({}): the world starts anyway",
                   waited(), missing.size(), list);
    }
    return waited();
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(kSettle_s));
  spdlog::info("orcamesh_sim: every needed participant joined; the world starts after {:.2f} s", waited());
  return waited();
}

}  // namespace orcamesh::sim
