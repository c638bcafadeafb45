#pragma once
// When an observer makes one of its readers again: the rule, without DDS (the monitor applies it
// to each topic it reads, services/monitor/src/monitor.cpp).
//
// A reader is short of writers while it has matched fewer of them than discovery shows on its
// topic. Short for first_wait_s, it is made again (a new reader: a new key exchange with every
// writer); still short after twice that wait, again, and so on, the wait doubling `doublings`
// times (3, 6, 12, 24, then every 48 s by default). The wait is counted from the moment it
// became short, not from the reader's creation, so a writer that appears late (a restarted
// service) gets its whole first wait to match; a reader that has matched every writer again
// starts over at the first wait.
//
// Why: with DDS Security, Fast DDS 2.9 can lose the key material of a reader-writer pair when a
// participant joins a busy secured mesh, and such a pair never matches. A reader whose QoS the
// writer cannot meet never matches either; it is tried again only every 48 s.
//
// Not thread-safe: one caller (the observer's update loop).

#include <cstdint>
#include <optional>

namespace orcamesh::observe {

struct ReaderRetryParams {
  double first_wait_s = 3.0;  ///< > 0, finite
  unsigned doublings = 4;     ///< the wait doubles this many times at most (<= 16)
};

class ReaderRetry {
 public:
  /// Throws std::invalid_argument for a wait that is not finite and > 0, or doublings > 16.
  explicit ReaderRetry(ReaderRetryParams p = {});

  /// At now_s (a monotonic clock, s) the reader had matched `matched` of the `writers` that
  /// discovery shows on its topic. True: make the reader again now (counted in remakes()).
  bool update(double now_s, int matched, int writers);
  /// At the last update(), fewer writers matched than shown.
  bool short_of_writers() const { return short_since_s_.has_value(); }
  /// Times update() said to make the reader again.
  std::uint64_t remakes() const { return remakes_; }
  /// How long the reader, short of writers, is given before the next remake.
  double wait_s() const;

 private:
  ReaderRetryParams p_;
  std::optional<double> short_since_s_;
  std::uint64_t remakes_ = 0;
  unsigned level_ = 0;  ///< remakes since the reader last matched every writer
};

}  // namespace orcamesh::observe
