#include "orcamesh/observe/live.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "orcamesh/observe/report.hpp"

namespace orcamesh::observe {

using json = nlohmann::json;
using geometry::Vec3;

namespace {

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json position_covariance(const estimation::Mat6& c) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(json::array({c(r, 0), c(r, 1), c(r, 2)}));
  return rows;
}

json estimates_json(const estimation::Snapshot& s, double now_s) {
  json out = json::array();
  for (const estimation::RelativeState& t : s.tracks) {
    out.push_back({{"other", t.drone},
                   {"p_rel", vec(t.p_rel_world_m)},
                   {"cov_p", position_covariance(t.covariance)},
                   {"tracked", t.status == estimation::TrackStatus::kTracked},
                   {"age_s", now_s - s.stamp_s + t.age_s}});
  }
  return out;
}

bool is_hover(avoidance::Mode m) { return m != avoidance::Mode::kAvoiding; }

json decision_json(const avoidance::Decision& d, double now_s) {
  json corrections = json::array();
  for (const avoidance::NeighborStatus& n : d.neighbors)
    corrections.push_back({{"other", n.drone}, {"u", vec(n.constraint.u_mps)}, {"active", n.constraint.active}});
  return {{"mode", avoidance::to_string(d.mode)},
          {"hover", is_hover(d.mode)},
          {"v_pref", vec(d.preferred_velocity_mps)},
          {"v_cmd", vec(d.cmd_velocity_mps)},
          {"feasible", d.feasible},
          {"age_s", now_s - d.stamp_s},
          {"corrections", corrections}};
}

json value_or_null(const json& j, const char* key) { return j.contains(key) ? j[key] : json(nullptr); }

}  // namespace

void LiveParams::validate() const {
  contact.validate();
  if (!(std::isfinite(stale_after_s) && stale_after_s > 0.0))
    throw std::invalid_argument("LiveParams.stale_after_s must be finite and > 0");
  if (alarm_log_size < 1) throw std::invalid_argument("LiveParams.alarm_log_size must be >= 1");
}

LiveScene::LiveScene(LiveParams params) : params_(std::move(params)) { params_.validate(); }

double LiveScene::flight_time(double stamp_s) const { return first_stamp_s_ ? stamp_s - *first_stamp_s_ : 0.0; }

bool LiveScene::alarm_open(const std::string& kind, const std::string& who) const {
  return std::any_of(active_.begin(), active_.end(), [&](const Alarm& a) { return a.kind == kind && a.who == who; });
}

void LiveScene::open_alarm(const std::string& kind, const std::string& who, const std::string& reason, double t_s) {
  for (Alarm& a : active_) {
    if (a.kind == kind && a.who == who) {
      a.reason = reason;  // the same alarm goes on, for a reason that may change (hover modes)
      return;
    }
  }
  active_.push_back(Alarm{kind, who, reason, t_s, std::nullopt});
  (kind == "collision" ? collisions_ : hovers_) += 1;
}

void LiveScene::close_alarm(const std::string& kind, const std::string& who, double t_s) {
  const auto it =
      std::find_if(active_.begin(), active_.end(), [&](const Alarm& a) { return a.kind == kind && a.who == who; });
  if (it == active_.end()) return;
  Alarm ended = *it;
  ended.end_s = t_s;
  active_.erase(it);
  log_.push_back(ended);
  while (log_.size() > params_.alarm_log_size) log_.pop_front();
}

void LiveScene::on_mocap(double stamp_s, const std::vector<LiveBody>& bodies) {
  if (first_stamp_s_ && stamp_s <= newest_stamp_s_) {
    ++ignored_;
    return;
  }
  if (!first_stamp_s_) first_stamp_s_ = stamp_s;
  newest_stamp_s_ = stamp_s;
  ++mocap_frames_;
  for (const LiveBody& b : bodies) {
    Drone& d = drones_[b.name];
    d.truth = b;
    d.truth_stamp_s = stamp_s;
  }
  const double t = flight_time(stamp_s);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      const auto& [a, b] = std::minmax(bodies[i].name, bodies[j].name);
      const std::string who = a + "-" + b;
      if (geometry::overlaps(bodies[i].p_world_m, params_.contact, bodies[j].p_world_m, params_.contact))
        open_alarm("collision", who, "contact ellipsoids overlap", t);
      else
        close_alarm("collision", who, t);
    }
  }
}

void LiveScene::on_estimates(const std::string& observer, const estimation::Snapshot& s) {
  drones_[observer].estimates = s;
  ++estimate_sets_;
}

void LiveScene::on_command(const std::string& drone, double stamp_s, const Vec3& v_world_mps) {
  drones_[drone].command = Command{stamp_s, v_world_mps};
  ++commands_;
}

void LiveScene::on_decision(const std::string& drone, const avoidance::Decision& d) {
  drones_[drone].decision = d;
  ++decisions_;
  // Alarm times on the flight's clock: the decision's stamp against the first mocap frame.
  const double t = flight_time(d.stamp_s);
  if (is_hover(d.mode))
    open_alarm("hover", drone, avoidance::to_string(d.mode), t);
  else
    close_alarm("hover", drone, t);
}

std::vector<std::string> LiveScene::drones() const {
  std::vector<std::string> names;
  for (const auto& [name, d] : drones_) names.push_back(name);
  return names;
}

json LiveScene::snapshot(double now_s) const {
  json drones = json::array();
  for (const auto& [name, d] : drones_) {
    json j = {{"name", name}, {"p", nullptr}, {"v", nullptr}, {"yaw_rad", nullptr}, {"age_s", nullptr},
              {"stale", true}};
    if (d.truth) {
      j["p"] = vec(d.truth->p_world_m);
      j["v"] = vec(d.truth->v_world_mps);
      j["yaw_rad"] = d.truth->yaw_rad;
      j["age_s"] = now_s - d.truth_stamp_s;
      j["stale"] = now_s - d.truth_stamp_s > params_.stale_after_s;
    }
    j["estimates"] = d.estimates ? estimates_json(*d.estimates, now_s) : json::array();
    j["command"] = d.command ? json{{"v", vec(d.command->v_world_mps)}, {"age_s", now_s - d.command->stamp_s}}
                             : json(nullptr);
    j["decision"] = d.decision ? decision_json(*d.decision, now_s) : json(nullptr);
    drones.push_back(j);
  }
  const auto alarm_json = [](const Alarm& a) {
    return json{{"kind", a.kind}, {"who", a.who}, {"reason", a.reason}, {"start_s", a.start_s},
                {"end_s", a.end_s ? json(*a.end_s) : json(nullptr)}};
  };
  json active = json::array(), log = json::array();
  for (const Alarm& a : active_) active.push_back(alarm_json(a));
  for (const Alarm& a : log_) log.push_back(alarm_json(a));
  return {{"kind", "scene"},
          {"t_s", flight_time(newest_stamp_s_)},
          {"stamp_s", newest_stamp_s_},
          {"drones", drones},
          {"alarms", {{"active", active}, {"log", log}}},
          {"counts",
           {{"mocap_frames", mocap_frames_}, {"estimate_sets", estimate_sets_}, {"commands", commands_},
            {"decisions", decisions_}, {"hovers", hovers_}, {"collisions", collisions_}}}};
}

json mesh_summary(const json& report) {
  json topics = json::array();
  for (const json& t : report.value("topics", json::array())) {
    json deadline = nullptr;
    if (t.contains("reader_deadline_misses"))
      deadline = t["reader_deadline_misses"].get<std::uint64_t>() + t["writer_deadline_misses"].get<std::uint64_t>();
    topics.push_back({{"topic", t.value("topic", "")},
                      {"type", short_type(t.value("type", ""))},
                      {"writers", t.value("writers", json::array()).size()},
                      {"readers", t.value("readers", json::array()).size()},
                      {"rate_hz", value_or_null(t, "window_rate_hz")},
                      {"max_gap_ms", value_or_null(t, "max_gap_ms")},
                      {"deadline_misses", deadline},
                      {"liveliness_losses", value_or_null(t, "liveliness_losses")},
                      {"rejected", value_or_null(t, "rejected")},
                      {"writers_lost", value_or_null(t, "writers_lost")}});
  }
  const json iso = report.value("isolation", json::object());
  json violations = json::array();
  for (const json& v : iso.value("violations", json::array())) violations.push_back(v.value("text", ""));
  return {{"kind", "mesh"},
          {"measured_s", report.value("measured_s", 0.0)},
          {"participants", report.value("participants", json::array()).size()},
          {"isolation",
           {{"ok", iso.value("ok", false)},
            {"control_participants", iso.value("control_participants", 0)},
            {"violations", violations}}},
          {"topics", topics}};
}

std::string ListenAddress::text() const { return host + ":" + std::to_string(port); }

ListenAddress parse_listen_address(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) throw std::invalid_argument("'" + text + "' is not HOST:PORT");
  ListenAddress a;
  a.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  int octets = 0;
  std::size_t pos = 0;
  while (pos <= a.host.size()) {
    const auto dot = std::min(a.host.find('.', pos), a.host.size());
    const std::string part = a.host.substr(pos, dot - pos);
    if (part.empty() || part.size() > 3 || !std::all_of(part.begin(), part.end(), ::isdigit) || std::stoi(part) > 255)
      throw std::invalid_argument("'" + a.host + "' is not a dotted IPv4 address");
    ++octets;
    pos = dot + 1;
  }
  if (octets != 4) throw std::invalid_argument("'" + a.host + "' is not a dotted IPv4 address");
  if (port.empty() || port.size() > 5 || !std::all_of(port.begin(), port.end(), ::isdigit) || std::stoi(port) < 1 ||
      std::stoi(port) > 65535)
    throw std::invalid_argument("port '" + port + "' is not in 1..65535");
  a.port = std::stoi(port);
  return a;
}

}  // namespace orcamesh::observe
