#pragma once
// Per-topic counting for the monitor: rate, latency and gaps, cheap enough to run inside a
// DDS callback for every sample (no allocation after construction, one short lock, O(1)).
//
// Times are seconds on the wall clock of the observing host (reception) and of the writer
// (source stamps); on one host, or with synchronised clocks, their difference is the latency.
// Two latencies are kept per sample:
//   transport latency = reception - DDS source timestamp (the writer's clock at write()):
//                       what the mesh adds;
//   age               = reception - the sample's own header stamp (when its data was
//                       measured): what the whole path upstream of this topic adds.

#include <array>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/observe/stalls.hpp"

namespace orcamesh::observe {

/// Quantiles of a positive quantity from a fixed log-spaced histogram: 1 us .. 100 s, 40 bins
/// per decade (relative resolution 6 %). Values outside are clamped into the end bins;
/// non-finite or negative values are counted in `invalid` and not binned.
class LogHistogram {
 public:
  static constexpr double kMin = 1e-6;
  static constexpr double kMax = 100.0;
  static constexpr int kBinsPerDecade = 40;
  static constexpr int kBins = 8 * kBinsPerDecade;

  void add(double value);
  std::uint64_t count() const { return count_; }
  std::uint64_t invalid() const { return invalid_; }
  /// The q-quantile (q in [0, 1]) as a bin's geometric centre; nullopt when empty.
  std::optional<double> quantile(double q) const;
  std::optional<double> max() const { return count_ ? std::optional<double>(max_) : std::nullopt; }
  void clear();

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::uint64_t invalid_ = 0;
  double max_ = 0.0;
};

struct MeterParams {
  /// Sliding window for the live rate (s), (0, 3600].
  double window_s = 2.0;
  /// Capacity of the reception-time ring for the window, [16, 1e6]. Must exceed
  /// window_s * the highest rate expected (at 1000 Hz and 2 s: 2000).
  std::size_t window_capacity = 4096;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Snapshot of one topic's counters.
struct MeterSnapshot {
  std::uint64_t samples = 0;
  double first_s = 0.0;  ///< reception of the first sample
  double last_s = 0.0;   ///< reception of the latest sample
  /// (samples - 1) / (last - first): the mean rate since the first sample; nullopt below 2.
  std::optional<double> mean_rate_hz;
  /// Samples received in (now - window, now] divided by the window; 0 when none.
  double window_rate_hz = 0.0;
  /// Longest interval between consecutive samples (s); nullopt below 2 samples.
  std::optional<double> max_gap_s;
  std::optional<double> latency_median_s, latency_p99_s, latency_max_s;
  std::optional<double> age_median_s, age_p99_s, age_max_s;
  std::uint64_t bad_stamps = 0;  ///< non-finite or negative latencies (clock skew, garbage)
};

/// Thread-safe; add() may run on any thread.
class TopicMeter {
 public:
  explicit TopicMeter(MeterParams params = {});
  /// One sample: reception time, DDS source time, and the sample's header stamp (NaN when the
  /// type has none).
  void add(double reception_s, double source_s, double stamp_s);
  MeterSnapshot snapshot(double now_s) const;
  /// Forgets everything (e.g. after a warm-up).
  void reset();

 private:
  MeterParams params_;
  mutable std::mutex mutex_;
  std::vector<double> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t samples_ = 0;
  double first_s_ = 0.0, last_s_ = 0.0, max_gap_s_ = 0.0;
  LogHistogram latency_, age_;
};

/// An expected rate: topics whose name matches `pattern` should run at `rate_hz`.
/// Pattern: a full DDS name ("rt/drone1/odometry"), or a relative topic ("odometry",
/// "camera/image") that matches it in every namespace.
struct RateExpectation {
  std::string pattern;
  double rate_hz = 0.0;
};
/// Parses "PATTERN=HZ" (HZ > 0); throws std::invalid_argument otherwise.
RateExpectation parse_rate_expectation(const std::string& text);
bool matches(const RateExpectation& e, const std::string& dds_topic);

struct RateVerdict {
  std::string topic;
  std::string pattern;
  double expected_hz = 0.0;
  std::optional<double> measured_hz;  ///< mean rate; nullopt when fewer than 2 samples
  /// Seconds of machine stalls between the topic's first and latest sample.
  double stalled_s = 0.0;
  /// (samples - 1) / (time between first and latest sample outside machine stalls): the rate
  /// while the machine ran; equals measured_hz without stalls.
  std::optional<double> outside_stalls_hz;
  bool ok = false;
  std::string why;  ///< when not ok: what failed, in words
};

/// Stalls may cover at most this fraction of a topic's measured span for its rate to be judged.
inline constexpr double kMaxStalledFraction = 0.25;

/// For every expectation, a verdict for each topic it matches, or one failing verdict with topic
/// "" when it matches none: an expected topic that is absent is a failure, not a pass.
/// A topic passes when its rate is within tolerance * expected of expected. With machine
/// stalls in its span the rate is only known to lie between its mean rate (which counts
/// stalled time the source could not make up) and its rate outside the stalls (which also
/// drops the stalled time it made up with a burst afterwards): it passes when that range
/// meets the tolerance band. Without stalls both are the mean rate. A machine that stalled
/// for more than kMaxStalledFraction of the span fails the check: too little was measured.
std::vector<RateVerdict> check_rates(const std::vector<std::pair<std::string, MeterSnapshot>>& topics,
                                     const std::vector<RateExpectation>& expectations, double tolerance,
                                     const std::vector<Stall>& stalls = {});

}  // namespace orcamesh::observe
