#include "orcamesh/observe/report.hpp"

#include <iomanip>
#include <optional>
#include <set>
#include <sstream>

namespace orcamesh::observe {

using json = nlohmann::json;

namespace {

// Host names are shared by network namespaces of one machine: the unicast addresses tell the
// hosts apart.
std::vector<std::string> unicast_addresses(const std::vector<std::string>& locators) {
  std::set<std::string> addresses;
  for (const std::string& l : locators) {
    const auto open = l.find('[');
    const auto close = l.find(']');
    if (l.rfind("UDPv4", 0) == 0 && open != std::string::npos && close > open) {
      const std::string a = l.substr(open + 1, close - open - 1);
      if (a != "0.0.0.0" && a.rfind("239.", 0) != 0) addresses.insert(a);
    }
  }
  return {addresses.begin(), addresses.end()};
}

json ms(const std::optional<double>& v) { return v ? json(*v * 1e3) : json(nullptr); }
json or_null(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json topic_entry(const TopicLinks& l, const ReportInputs& in,
                 const std::map<std::string, MeterSnapshot>& snap_by_topic) {
  json t = {{"topic", l.topic}, {"type", l.type}, {"writers", l.writers}, {"readers", l.readers}};
  if (const auto it = snap_by_topic.find(l.topic); it != snap_by_topic.end()) {
    const MeterSnapshot& s = it->second;
    t["samples"] = s.samples;
    t["rate_hz"] = or_null(s.mean_rate_hz);
    t["window_rate_hz"] = s.window_rate_hz;
    t["max_gap_ms"] = ms(s.max_gap_s);
    t["latency_ms"] = {{"median", ms(s.latency_median_s)}, {"p99", ms(s.latency_p99_s)}, {"max", ms(s.latency_max_s)}};
    t["age_ms"] = {{"median", ms(s.age_median_s)}, {"p99", ms(s.age_p99_s)}, {"max", ms(s.age_max_s)}};
    t["bad_stamps"] = s.bad_stamps;
  }
  if (const auto st = in.readers.find(l.topic); st != in.readers.end()) {
    t["writers_alive"] = st->second.writers_alive;
    t["writers_lost"] = st->second.writers_lost;
    if (!st->second.subscribe_error.empty()) t["not_measured"] = st->second.subscribe_error;
    if (st->second.matched) t["reader_matched"] = *st->second.matched;
  }
  if (const auto h = in.health.find(l.topic); h != in.health.end()) {
    t["reader_deadline_misses"] = h->second.reader_deadline_misses;
    t["writer_deadline_misses"] = h->second.writer_deadline_misses;
    t["liveliness_losses"] = h->second.liveliness_losses;
    t["rejected"] = h->second.rejected;
  }
  if (const auto c = in.counter_rates.find(l.topic); c != in.counter_rates.end()) {
    json own = json::array();
    double sent = 0.0;
    bool any_writer = false;
    for (const EndpointRate& e : c->second) {
      own.push_back({{"participant", e.participant}, {"writer", e.writer}, {"rate_hz", e.rate_hz},
                     {"window_s", e.window_s}, {"samples_lost", e.samples_lost}});
      if (e.writer) {
        sent += e.rate_hz;
        any_writer = true;
      }
    }
    t["own_counters"] = own;
    t["sent_hz"] = any_writer ? json(sent) : json(nullptr);
  }
  return t;
}

std::string fmt(const json& v, int precision = 1) {
  if (v.is_null()) return "-";
  if (v.is_number_float()) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(precision) << v.get<double>();
    return os.str();
  }
  return v.dump();
}

}  // namespace

void add_counter_rates(const std::string& participant, const CounterSample& first, const CounterSample& last,
                       std::map<std::string, std::vector<EndpointRate>>& out) {
  const double window_s = last.stamp_s - first.stamp_s;
  if (!(window_s >= 0.5)) return;
  for (const auto& [key, now] : last.counts) {
    const auto then = first.counts.find(key);
    if (then == first.counts.end() || now.first < then->second.first || now.second < then->second.second) continue;
    EndpointRate r;
    r.participant = participant;
    r.writer = key.second;
    r.window_s = window_s;
    r.rate_hz = static_cast<double>(now.first - then->second.first) / window_s;
    r.samples_lost = now.second - then->second.second;
    out[key.first].push_back(r);
  }
}

json make_report(const ReportInputs& in, const ReportChecks& checks) {
  json j;
  j["measured_s"] = in.measured_s;
  j["observer"] = in.observer;
  for (const auto& p : in.graph.participants) {
    if (p.local) continue;
    j["participants"].push_back({{"name", p.name}, {"host", p.host}, {"namespace", p.drone}, {"identity", p.identity},
                                 {"addresses", unicast_addresses(p.locators)},
                                 {"guid_prefix", p.guid_prefix}, {"locators", p.locators}});
  }
  if (!j.contains("participants")) j["participants"] = json::array();
  const std::map<std::string, MeterSnapshot> snap_by_topic(in.snapshots.begin(), in.snapshots.end());
  j["topics"] = json::array();
  for (const TopicLinks& l : topic_links(in.graph)) j["topics"].push_back(topic_entry(l, in, snap_by_topic));

  const IsolationResult r = check_isolation(in.graph, checks.isolation);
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
  for (const auto& x : check_rates(in.snapshots, checks.expectations, checks.tolerance, checks.stalls)) {
    rates.push_back({{"pattern", x.pattern}, {"topic", x.topic}, {"expected_hz", x.expected_hz},
                     {"measured_hz", or_null(x.measured_hz)}, {"stalled_s", x.stalled_s},
                     {"outside_stalls_hz", or_null(x.outside_stalls_hz)}, {"ok", x.ok}, {"why", x.why}});
    rates_ok = rates_ok && x.ok;
  }
  j["rates"] = {{"tolerance", checks.tolerance}, {"ok", rates_ok}, {"machine_stalls", checks.stalls.size()},
                {"checks", rates}};
  return j;
}

std::string short_type(const std::string& type) {
  const auto first = type.find("::");
  const auto last = type.rfind("::");
  if (first == std::string::npos || last == first) return type;
  std::string t = type.substr(last + 2);
  if (!t.empty() && t.back() == '_') t.pop_back();
  return type.substr(0, first) + "/" + t;
}

void print_report(const json& j, std::ostream& os) {
  os << "participants: " << j["participants"].size() << "   (measured " << fmt(j["measured_s"]) << " s)\n";
  for (const auto& p : j["participants"]) {
    std::string addresses;
    for (const auto& a : p["addresses"]) {
      if (!addresses.empty()) addresses += ',';
      addresses += a.get<std::string>();
    }
    os << "  " << std::left << std::setw(28) << p["name"].get<std::string>() << " host " << std::setw(12)
       << p["host"].get<std::string>() << " ns " << std::setw(8) << p["namespace"].get<std::string>() << " at "
       << addresses << "\n";
  }
  os << "topics: " << j["topics"].size() << "\n";
  os << "  " << std::left << std::setw(32) << "topic" << std::setw(28) << "type" << std::right << std::setw(8)
     << "rate" << std::setw(8) << "win" << std::setw(8) << "sent" << std::setw(9) << "lat50" << std::setw(9) << "lat99" << std::setw(9) << "age50"
     << std::setw(9) << "gap" << std::setw(7) << "dlmiss" << std::setw(6) << "live" << "\n";
  for (const auto& t : j["topics"]) {
    const json none;
    auto get = [&](const char* k) -> const json& { return t.contains(k) ? t[k] : none; };
    auto sub = [&](const char* k, const char* s) -> const json& {
      return t.contains(k) && t[k].contains(s) ? t[k][s] : none;
    };
    std::string live = t.contains("writers_alive") ? std::to_string(t["writers_alive"].get<int>()) : "-";
    if (t.contains("writers_lost") && t["writers_lost"].get<std::uint64_t>() > 0) {
      live += '!';
      live += std::to_string(t["writers_lost"].get<std::uint64_t>());
    }
    os << "  " << std::left << std::setw(32) << t["topic"].get<std::string>() << std::setw(28)
       << short_type(t["type"].get<std::string>()) << std::right << std::setw(8) << fmt(get("rate_hz"))
       << std::setw(8) << fmt(get("window_rate_hz")) << std::setw(8) << fmt(get("sent_hz")) << std::setw(9) << fmt(sub("latency_ms", "median"), 2)
       << std::setw(9) << fmt(sub("latency_ms", "p99"), 2) << std::setw(9) << fmt(sub("age_ms", "median"), 1)
       << std::setw(9) << fmt(get("max_gap_ms"), 0) << std::setw(7) << fmt(get("reader_deadline_misses"))
       << std::setw(6) << live << "\n";
    std::string links = "      ";
    for (const auto& w : t["writers"]) {
      links += w.get<std::string>();
      links += ' ';
    }
    links += "->";
    for (const auto& r : t["readers"]) {
      links += ' ';
      links += r.get<std::string>();
    }
    os << links << "\n";
  }
  // The monitor's readers that are short of their topic's writers (its rates are then short too).
  for (const auto& t : j["topics"]) {
    const int writers = static_cast<int>(t["writers"].size());
    if (!t.contains("reader_matched") || t["reader_matched"].get<int>() >= writers) continue;
    os << "  reader of " << t["topic"].get<std::string>() << ": matches " << t["reader_matched"].get<int>() << " of its "
       << writers << " writer" << (writers == 1 ? "" : "s") << "\n";
  }
  os << "(rate: mean Hz since start; win: last 2 s; sent: Hz the writers' own counters wrote; lat: reception - source stamp, ms; age: reception - header"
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

void print_rate_checks(const json& j, std::ostream& os) {
  const double tolerance = j["rates"]["tolerance"].get<double>();
  for (const auto& c : j["rates"]["checks"]) {
    os << (c["ok"].get<bool>() ? "rate ok:   " : "rate FAIL: ")
       << (c["topic"].get<std::string>().empty() ? c["pattern"].get<std::string>() : c["topic"].get<std::string>())
       << " " << fmt(c["measured_hz"]) << " Hz";
    if (c["stalled_s"].get<double>() > 0.0)
      os << " (" << fmt(c["outside_stalls_hz"]) << " Hz outside " << fmt(c["stalled_s"], 2) << " s of machine stalls)";
    os << ", expected " << fmt(c["expected_hz"]) << " Hz +-" << tolerance * 100 << " %";
    if (!c["ok"].get<bool>()) os << ": " << c["why"].get<std::string>();
    os << "\n";
  }
}

}  // namespace orcamesh::observe
