#pragma once
// The monitor's report, without DDS: what it observed (a discovery Graph, each topic's meter
// snapshot and reader state, each topic's health from the participants' mesh stats) turned
// into one JSON document (orcamesh_monitor --json, deploy/flight_report.py reads it), and that
// document printed as the monitor's text (the tests grep it: `isolation: OK`, `NOTHING TO
// CHECK`, `VIOLATED`, `rate ok:` / `rate FAIL:`).
//
// JSON: {measured_s, observer, participants: [{name, host, namespace, addresses (UDPv4
// unicast of its locators), guid_prefix, locators}], topics: [{topic, type, writers, readers,
// and when measured samples, rate_hz, window_rate_hz, max_gap_ms, latency_ms {median, p99,
// max}, age_ms {...}, bad_stamps; when subscribed writers_alive, writers_lost, not_measured;
// from the mesh stats reader_deadline_misses, writer_deadline_misses, liveliness_losses,
// rejected, and when two of a participant's mesh stats span the measured time own_counters:
// [{participant, writer, rate_hz, window_s, samples_lost}] (each endpoint's own count of what
// it wrote or took, per second: what the drones did, whatever the monitor itself received),
// sent_hz (their writers' sum)}], isolation: {ok, control_participants, control_readers, matches_checked,
// violations: [{reader, reader_host, topic, writer, writer_host, reason, text}], warnings},
// rates: {tolerance, ok, machine_stalls, checks: [{pattern, topic, expected_hz, measured_hz,
// stalled_s, outside_stalls_hz, ok, why}]}}. Times in ms, rates in Hz; null when not known.

#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "orcamesh/observe/graph.hpp"
#include "orcamesh/observe/meter.hpp"
#include "orcamesh/observe/stalls.hpp"

namespace orcamesh::observe {

/// The monitor's own reader of one topic.
struct TopicReaderState {
  int writers_alive = 0;            ///< live writers, from the reader's liveliness
  std::uint64_t writers_lost = 0;   ///< writers lost so far
  std::string subscribe_error;      ///< why the topic is not measured; empty when it is
  std::optional<int> matched;       ///< writers the monitor's reader matched (none: no reader)
};

/// One topic's health, summed over the mesh stats of every participant.
struct TopicHealth {
  std::uint64_t reader_deadline_misses = 0, writer_deadline_misses = 0, liveliness_losses = 0, rejected = 0;
};

/// One endpoint's own counter over the measured time, from two of its participant's mesh stats:
/// samples written (writer) or taken from DDS (reader) per second.
struct EndpointRate {
  std::string participant;
  bool writer = false;
  double rate_hz = 0.0;
  double window_s = 0.0;              ///< between the two mesh stats, s
  std::uint64_t samples_lost = 0;     ///< reader: lost in the window, as DDS reports them
};

/// The rates of every endpoint that is in both `first` and `last` (mesh stats of one
/// participant, keyed by topic and role), per topic. Nothing when the two are less than 0.5 s
/// apart, and no endpoint whose counter went back (the participant restarted).
struct CounterSample {
  double stamp_s = 0.0;
  std::map<std::pair<std::string, bool>, std::pair<std::uint64_t, std::uint64_t>> counts;  ///< (topic, writer) -> (sent or received, lost)
};
void add_counter_rates(const std::string& participant, const CounterSample& first, const CounterSample& last,
                       std::map<std::string, std::vector<EndpointRate>>& out);

struct ReportInputs {
  double measured_s = 0.0;   ///< how long the meters counted, s
  std::string observer;      ///< the monitor's participant name
  Graph graph;
  std::vector<std::pair<std::string, MeterSnapshot>> snapshots;  ///< per measured topic
  std::map<std::string, TopicReaderState> readers;               ///< per topic the monitor subscribed to
  std::map<std::string, TopicHealth> health;                     ///< per topic named in mesh stats
  std::map<std::string, std::vector<EndpointRate>> counter_rates;  ///< per topic: the endpoints' own rates
};

struct ReportChecks {
  IsolationParams isolation;
  std::vector<RateExpectation> expectations;
  double tolerance = 0.1;       ///< relative, of the expectations
  std::vector<Stall> stalls;    ///< the machine's own stalls (check_rates)
};

/// The report document (the layout above).
nlohmann::json make_report(const ReportInputs& in, const ReportChecks& checks);

/// "sensor_msgs::msg::dds_::Image_" -> "sensor_msgs/Image"; other names unchanged.
std::string short_type(const std::string& type);

/// Participants and the topic table, with the legend line.
void print_report(const nlohmann::json& report, std::ostream& os);
/// The isolation verdict: OK, NOTHING TO CHECK or VIOLATED with every pair, and warnings.
void print_isolation(const nlohmann::json& isolation, std::ostream& os);
/// One `rate ok:` / `rate FAIL:` line per check of report["rates"] (tolerance from it).
void print_rate_checks(const nlohmann::json& report, std::ostream& os);

}  // namespace orcamesh::observe
