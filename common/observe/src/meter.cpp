#include "orcamesh/observe/meter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace orcamesh::observe {

void LogHistogram::add(double value) {
  if (!std::isfinite(value) || value < 0.0) {
    ++invalid_;
    return;
  }
  const double v = std::clamp(value, kMin, kMax * 0.999999);
  const int bin = static_cast<int>(std::floor(std::log10(v / kMin) * kBinsPerDecade));
  ++bins_[static_cast<std::size_t>(std::clamp(bin, 0, kBins - 1))];
  if (count_ == 0 || value > max_) max_ = value;
  ++count_;
}

std::optional<double> LogHistogram::quantile(double q) const {
  if (count_ == 0) return std::nullopt;
  q = std::clamp(q, 0.0, 1.0);
  // The smallest bin whose cumulative count reaches ceil(q * n) (at least 1).
  const std::uint64_t rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins_[static_cast<std::size_t>(i)];
    if (seen >= rank) return kMin * std::pow(10.0, (i + 0.5) / kBinsPerDecade);
  }
  return max_;
}

void LogHistogram::clear() { *this = LogHistogram(); }

void MeterParams::validate() const {
  if (!(window_s > 0.0) || !(window_s <= 3600.0)) throw std::invalid_argument("MeterParams.window_s must be in (0, 3600]");
  if (window_capacity < 16 || window_capacity > 1000000)
    throw std::invalid_argument("MeterParams.window_capacity must be in [16, 1e6]");
}

TopicMeter::TopicMeter(MeterParams params) : params_(params) {
  params_.validate();
  ring_.assign(params_.window_capacity, 0.0);
}

void TopicMeter::add(double reception_s, double source_s, double stamp_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (samples_ > 0) max_gap_s_ = std::max(max_gap_s_, reception_s - last_s_);
  if (samples_ == 0) first_s_ = reception_s;
  last_s_ = reception_s;
  ++samples_;
  ring_[head_] = reception_s;
  head_ = (head_ + 1) % ring_.size();
  size_ = std::min(size_ + 1, ring_.size());
  latency_.add(reception_s - source_s);
  if (!std::isnan(stamp_s)) age_.add(reception_s - stamp_s);
}

MeterSnapshot TopicMeter::snapshot(double now_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  MeterSnapshot s;
  s.samples = samples_;
  s.first_s = first_s_;
  s.last_s = last_s_;
  if (samples_ >= 2 && last_s_ > first_s_) {
    s.mean_rate_hz = static_cast<double>(samples_ - 1) / (last_s_ - first_s_);
    s.max_gap_s = max_gap_s_;
  }
  std::size_t in_window = 0;
  for (std::size_t k = 0; k < size_; ++k) {
    const double t = ring_[(head_ + ring_.size() - 1 - k) % ring_.size()];
    if (t <= now_s - params_.window_s) break;
    if (t <= now_s) ++in_window;
  }
  s.window_rate_hz = static_cast<double>(in_window) / params_.window_s;
  s.latency_median_s = latency_.quantile(0.5);
  s.latency_p99_s = latency_.quantile(0.99);
  s.latency_max_s = latency_.max();
  s.age_median_s = age_.quantile(0.5);
  s.age_p99_s = age_.quantile(0.99);
  s.age_max_s = age_.max();
  s.bad_stamps = latency_.invalid() + age_.invalid();
  return s;
}

void TopicMeter::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  head_ = size_ = 0;
  samples_ = 0;
  first_s_ = last_s_ = max_gap_s_ = 0.0;
  latency_.clear();
  age_.clear();
}

RateExpectation parse_rate_expectation(const std::string& text) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("rate expectation must be PATTERN=HZ, got '" + text + "'");
  RateExpectation e;
  e.pattern = text.substr(0, eq);
  try {
    std::size_t used = 0;
    e.rate_hz = std::stod(text.substr(eq + 1), &used);
    if (used != text.size() - eq - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw std::invalid_argument("rate expectation '" + text + "': HZ is not a number");
  }
  if (!(e.rate_hz > 0.0) || !std::isfinite(e.rate_hz))
    throw std::invalid_argument("rate expectation '" + text + "': HZ must be > 0");
  return e;
}

bool matches(const RateExpectation& e, const std::string& dds_topic) {
  if (e.pattern.rfind("rt/", 0) == 0) return dds_topic == e.pattern;
  if (dds_topic.rfind("rt/", 0) != 0) return false;
  const auto slash = dds_topic.find('/', 3);
  return slash != std::string::npos && dds_topic.substr(slash + 1) == e.pattern;
}

std::vector<RateVerdict> check_rates(const std::vector<std::pair<std::string, MeterSnapshot>>& topics,
                                     const std::vector<RateExpectation>& expectations, double tolerance,
                                     const std::vector<Stall>& stalls) {
  std::vector<RateVerdict> out;
  for (const RateExpectation& e : expectations) {
    bool any = false;
    for (const auto& [topic, snap] : topics) {
      if (!matches(e, topic)) continue;
      any = true;
      RateVerdict v;
      v.topic = topic;
      v.pattern = e.pattern;
      v.expected_hz = e.rate_hz;
      v.measured_hz = snap.mean_rate_hz;
      if (!snap.mean_rate_hz) {
        v.why = "fewer than 2 samples";
        out.push_back(v);
        continue;
      }
      const double span_s = snap.last_s - snap.first_s;
      v.stalled_s = stalled_within(stalls, snap.first_s, snap.last_s);
      if (v.stalled_s > kMaxStalledFraction * span_s) {
        v.why = "the machine stalled for too much of the span to judge";
        out.push_back(v);
        continue;
      }
      // The true rate lies between the two: the mean counts stalled time the source could not
      // make up, the rate outside stalls also drops the time it did make up (a short stall
      // is followed by a burst of the samples it held back).
      v.outside_stalls_hz = static_cast<double>(snap.samples - 1) / (span_s - v.stalled_s);
      const bool too_slow = *v.outside_stalls_hz < (1.0 - tolerance) * e.rate_hz;
      const bool too_fast = *snap.mean_rate_hz > (1.0 + tolerance) * e.rate_hz;
      v.ok = !too_slow && !too_fast;
      if (too_slow) v.why = v.stalled_s > 0.0 ? "too slow, also outside the machine stalls" : "too slow";
      if (too_fast) v.why = "too fast";
      out.push_back(v);
    }
    if (!any) {
      RateVerdict v;
      v.pattern = e.pattern;
      v.expected_hz = e.rate_hz;
      v.why = "no such topic";
      out.push_back(v);
    }
  }
  return out;
}

}  // namespace orcamesh::observe
