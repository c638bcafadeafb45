#pragma once
// The samples a test peer received, by their data stamps, and a peer's periodic publisher.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace orcamesh::test_peer {

/// Values with their data stamps, added from a reader's DDS thread, read by the test.
template <class T>
class Received {
 public:
  void add(double stamp_s, T value) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.emplace_back(stamp_s, std::move(value));
  }
  /// Every value stamped after t0_s, in arrival order.
  std::vector<std::pair<double, T>> since(double t0_s) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::pair<double, T>> out;
    for (const auto& item : items_)
      if (item.first > t0_s) out.push_back(item);
    return out;
  }
  /// since(t0_s) once it holds n values, or after max_wait_s (then with fewer).
  std::vector<std::pair<double, T>> wait_since(double t0_s, std::size_t n, double max_wait_s = 10.0) const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_wait_s);
    for (;;) {
      auto got = since(t0_s);
      if (got.size() >= n || std::chrono::steady_clock::now() >= until) return got;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  /// The stamp of the first value that satisfies `pred`, once one has arrived; nullopt after
  /// max_wait_s without one.
  template <class Pred>
  std::optional<double> wait_first(Pred pred, double max_wait_s = 10.0) const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_wait_s);
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& item : items_)
          if (pred(item.second)) return item.first;
      }
      if (std::chrono::steady_clock::now() >= until) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::pair<double, T>> items_;
};

/// A request of the test to a peer's publishing thread, done once: the test asks and waits;
/// the thread takes it at its next tick, does it and says when it was done (wall time, s).
class OneShot {
 public:
  void request() { requested_ = true; }
  /// True once per request (on the publishing thread).
  bool take() { return requested_.exchange(false); }
  void done(double t_s) { done_s_ = t_s; }
  /// The wall time it was done at, once it is.
  double wait_done() const {
    while (done_s_ == 0.0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return done_s_;
  }

 private:
  std::atomic<bool> requested_{false};
  std::atomic<double> done_s_{0.0};
};

/// Calls tick() every period_s on its own thread until destroyed, as a sensor would: on a
/// steady schedule, and after a tick that took longer than a period (the test held it) the
/// next one a period later, not a catch-up burst.
class Ticker {
 public:
  Ticker(double period_s, std::function<void()> tick)
      : thread_([this, period_s, tick = std::move(tick)] {
          const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(period_s));
          auto next = std::chrono::steady_clock::now();
          while (running_) {
            tick();
            next = std::max(next + period, std::chrono::steady_clock::now());
            std::this_thread::sleep_until(next);
          }
        }) {}
  ~Ticker() {
    running_ = false;
    thread_.join();
  }
  Ticker(const Ticker&) = delete;
  Ticker& operator=(const Ticker&) = delete;

 private:
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace orcamesh::test_peer
