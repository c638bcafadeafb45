#pragma once
// A service's final counters line: one struct per node, printed one way, read one way.
//
//   counters <service> <drone>: key=value key=value ...
//
// Keys are [a-z0-9_]+, in the order the service gives them; values are numbers written
// in the shortest form that reads back to the same double (integers as integers). The
// service prints the line on stdout as its last line at a clean stop; tests and tools read
// it with parse_counters_line (C++) or tests/lib/counters.py (the same grammar), never with
// a format string of their own.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "orcamesh/node/avoidance_node.hpp"
#include "orcamesh/node/detector_node.hpp"
#include "orcamesh/node/estimator_node.hpp"

namespace orcamesh::node {

struct CountersLine {
  std::string service;  ///< e.g. "avoidance"; [a-z0-9_]+
  std::string drone;    ///< e.g. "drone1"; [a-z0-9_]+
  std::vector<std::pair<std::string, double>> fields;

  /// The value of `key`; nullopt when absent.
  std::optional<double> get(std::string_view key) const;
  /// Appends key=value (throws std::invalid_argument for a malformed key or a non-finite value).
  CountersLine& add(std::string key, double value);
};

/// The line (no trailing newline). Throws std::invalid_argument for malformed names.
std::string format_counters_line(const CountersLine& line);
/// The line read back; nullopt when `text` is not a counters line (any malformed part).
std::optional<CountersLine> parse_counters_line(std::string_view text);

/// The counters of each node as fields, the names being those of the structs' members.
void add_fields(CountersLine& line, const DetectorNodeCounters& c);
void add_fields(CountersLine& line, const EstimatorNodeCounters& c);
void add_fields(CountersLine& line, const AvoidanceNodeCounters& c);

}  // namespace orcamesh::node
