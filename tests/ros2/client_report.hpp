#pragma once
// What the client saw of each topic, and its verdict: one line per topic on stdout, then a
// FAIL line per unmet check and a final PASS/FAIL line.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "topic_table.hpp"

namespace orcamesh::ros2_client {

struct TopicResult {
  std::string topic;             ///< DDS name, rt/<ns>/<relative>
  std::string ns;
  const TopicSpec* spec = nullptr;
  std::vector<std::string> errors;  ///< discovery: wrong type name or offered QoS
  std::uint32_t writers = 0;     ///< discovered remote writers
  QosView offered;               ///< of the last discovered writer
  std::uint64_t samples = 0;     ///< valid samples taken
  std::uint64_t bad = 0;         ///< samples whose payload check failed
  std::string first_bad;
  std::uint64_t stamp_regressions = 0;  ///< a writer's stamp older than its previous one by more than allowed
  std::uint64_t allowed_regressions = 0;  ///< older, within TopicSpec::max_stamp_regression_s
  double largest_regression_s = 0;
  double min_stamp_s = kInfinite, max_stamp_s = -kInfinite;
  std::map<std::uint64_t, double> last_stamp_by_writer;  ///< publication handle -> stamp, s
  std::uint32_t matched = 0;     ///< the reader's matched writers at the end
  std::uint32_t incompatible = 0;///< the reader's requested-incompatible-QoS count at the end
};

/// Counts one valid sample of writer `writer` (payload check, stamps per writer).
void record_sample(TopicResult& r, const void* sample, std::uint64_t writer, const Expect& e);

/// Every check on the topics that must exist (`required`, by DDS name): discovered with the
/// spec's type and offered QoS, matched, no incompatible QoS, >= min_samples, no bad payload, no
/// stamp regression, and the newest stamp within stamp_window_s of the newest motion-capture
/// stamp (the sim's clock; services stamp before the world starts too, so the oldest is not
/// judged). One text per failure; empty when all passed.
std::vector<std::string> judge_topics(const std::map<std::string, TopicResult>& results,
                                      const std::vector<std::string>& required, std::uint64_t min_samples,
                                      double stamp_window_s);

/// "topic rt/drone1/odometry type ... offered ... read with SensorDataQoS samples N bad N ...".
void print_topics(const std::map<std::string, TopicResult>& results);

}  // namespace orcamesh::ros2_client
