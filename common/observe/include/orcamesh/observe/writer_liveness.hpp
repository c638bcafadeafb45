#pragma once
// The liveliness of a topic's writers as a monitor sees it, judged from their samples: a writer
// is alive while its newest sample is at most lease_s old; it is lost once for every gap longer
// than lease_s, whether between two of its samples or since its newest one.
//
// Why not the DDS reader's liveliness events: the mesh's writers are MANUAL_BY_TOPIC, so each
// sample is exactly a liveliness assertion, and a monitor creates its readers while the writers
// already stream. Fast DDS 2.9.1 then can drop the first "alive" event for good: the reader is
// paired with the writer and the writer's samples assert it before the reader is registered with
// the liveliness protocol, and the status's alive_count stays 0 while samples arrive (a loaded
// run showed a 50 Hz writer "not alive" with no loss). It also asserts every AUTOMATIC entry of
// a reader's manager on any one writer's sample, so it cannot show one dead writer among live
// ones. Samples say both right.
//
// Thread-safe: on_sample from DDS threads, counts from the report's.

#include <array>
#include <cstdint>
#include <map>
#include <mutex>

namespace orcamesh::observe {

class WriterLiveness {
 public:
  using WriterId = std::array<std::uint8_t, 16>;  ///< the writer's RTPS GUID bytes
  struct Counts {
    int alive = 0;           ///< writers whose newest sample is at most lease_s old
    std::uint64_t lost = 0;  ///< gaps longer than lease_s so far, the ones still open included
  };

  /// lease_s: finite and > 0 (std::invalid_argument otherwise).
  explicit WriterLiveness(double lease_s);
  /// A sample of `writer`, received at now_s (a monotonic clock, s). Times that go back are
  /// taken as now = the newest time seen.
  void on_sample(const WriterId& writer, double now_s);
  Counts counts(double now_s) const;
  double lease_s() const { return lease_s_; }

 private:
  double lease_s_;
  mutable std::mutex mutex_;
  std::map<WriterId, double> newest_s_;  // per writer: when its newest sample came
  std::uint64_t closed_gaps_ = 0;        // gaps longer than the lease that a sample ended
};

}  // namespace orcamesh::observe
