#include "client_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace orcamesh::ros2_client {

void record_sample(TopicResult& r, const void* sample, std::uint64_t writer, const Expect& e) {
  ++r.samples;
  const std::string why = r.spec->check(sample, r.ns, e);
  if (!why.empty()) {
    if (r.bad++ == 0) r.first_bad = why;
    return;
  }
  const double stamp = r.spec->stamp_s(sample);
  auto [it, first] = r.last_stamp_by_writer.emplace(writer, stamp);
  if (!first) {
    if (stamp < it->second) {
      const double back = it->second - stamp;
      ++(back <= r.spec->max_stamp_regression_s ? r.allowed_regressions : r.stamp_regressions);
      r.largest_regression_s = std::max(r.largest_regression_s, back);
    }
    it->second = stamp;
  }
  r.min_stamp_s = std::min(r.min_stamp_s, stamp);
  r.max_stamp_s = std::max(r.max_stamp_s, stamp);
}

std::vector<std::string> judge_topics(const std::map<std::string, TopicResult>& results,
                                      const std::vector<std::string>& required, std::uint64_t min_samples,
                                      double stamp_window_s) {
  std::vector<std::string> fails;
  for (const auto& [topic, r] : results) {
    if (r.spec == nullptr) {
      fails.push_back(topic + ": an rt/ topic of the mesh this client has no type for (add it to topic_table.cpp "
                              "and the README's QoS table)");
    }
    for (const auto& e : r.errors) fails.push_back(topic + ": " + e);
  }
  const auto mocap = results.find("rt/world/mocap");
  const bool have_clock = mocap != results.end() && mocap->second.samples > 0;
  if (!have_clock) fails.push_back("rt/world/mocap: no sample, no clock to judge the stamps by");
  for (const auto& topic : required) {
    const auto it = results.find(topic);
    if (it == results.end() || it->second.writers == 0) {
      fails.push_back(topic + ": never discovered");
      continue;
    }
    const TopicResult& r = it->second;
    if (r.matched == 0) fails.push_back(topic + ": the ROS 2 reader matched no writer");
    if (r.incompatible > 0) fails.push_back(topic + ": " + std::to_string(r.incompatible) + " writers with incompatible QoS");
    if (r.samples < min_samples) {
      fails.push_back(topic + ": " + std::to_string(r.samples) + " samples, expected >= " + std::to_string(min_samples));
    }
    if (r.bad > 0) fails.push_back(topic + ": " + std::to_string(r.bad) + " bad samples, first: " + r.first_bad);
    if (r.stamp_regressions > 0) fails.push_back(topic + ": " + std::to_string(r.stamp_regressions) + " stamps went back (by up to " +
                                                      std::to_string(r.largest_regression_s) + " s)");
    if (!have_clock || r.samples == r.bad) continue;
    const TopicResult& m = mocap->second;
    if (std::abs(r.max_stamp_s - m.max_stamp_s) > stamp_window_s) {
      fails.push_back(topic + ": newest stamp " + std::to_string(r.max_stamp_s - m.max_stamp_s) +
                      " s from the motion capture's newest");
    }
  }
  return fails;
}

void print_topics(const std::map<std::string, TopicResult>& results) {
  for (const auto& [topic, r] : results) {
    std::printf("topic %s type %s writers %u offered %s read_with %s matched %u samples %llu bad %llu "
                "stamps_back %llu+%llu (largest %.3f s)\n",
                topic.c_str(), r.spec ? std::string(r.spec->type_name).c_str() : "?", r.writers,
                to_string(r.offered).c_str(), r.spec ? std::string(to_string(r.spec->profile)).c_str() : "-",
                r.matched, static_cast<unsigned long long>(r.samples), static_cast<unsigned long long>(r.bad),
                static_cast<unsigned long long>(r.stamp_regressions),
                static_cast<unsigned long long>(r.allowed_regressions), r.largest_regression_s);
  }
}

}  // namespace orcamesh::ros2_client
