#pragma once
// Hand-over from DDS callbacks to a service's worker thread. A reader's on_sample only puts
// the sample here; the worker waits for it. No Fast DDS in here.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace orcamesh::mesh {

/// Keeps only the newest value (latest-value semantics, e.g. camera images). Thread-safe.
template <class T>
class Latest {
 public:
  /// Stores `value`, replacing an unread one (counted in overwritten()). Never blocks long.
  void put(T value) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (value_) ++overwritten_;
      value_ = std::move(value);
    }
    cv_.notify_all();
  }
  /// put() without a copy, for large values (camera images) handed over on a DDS thread: the
  /// slot takes `v`'s contents, and `v` gets in exchange storage the caller may overwrite (a
  /// reader deserializes the next sample into it): the unread value this one replaces (counted
  /// in overwritten()), else the storage the worker gave back (give_back), else an empty T. With
  /// give_back after each taken value, images circulate between the reader, this slot and the
  /// worker with no copy and no allocation.
  void exchange(T& v) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (value_) {
        ++overwritten_;
        std::swap(*value_, v);
      } else {
        value_.emplace(std::move(v));
        v = spare_ ? std::move(*spare_) : T{};
        spare_.reset();
      }
    }
    cv_.notify_all();
  }
  /// A taken value's storage, kept for the next exchange() (the newest given back is kept).
  void give_back(T&& v) {
    std::lock_guard<std::mutex> lock(mutex_);
    spare_.emplace(std::move(v));
  }
  /// The value if one is unread (and marks it read), else std::nullopt.
  std::optional<T> try_take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return take_locked();
  }
  /// Waits up to `timeout` for an unread value; std::nullopt on timeout or after close().
  template <class Rep, class Period>
  std::optional<T> wait_take(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return value_.has_value() || closed_; });
    return take_locked();
  }
  /// Wakes every waiter; later waits return at once.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  std::size_t overwritten() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return overwritten_;
  }

 private:
  std::optional<T> take_locked() {
    std::optional<T> out;
    out.swap(value_);
    return out;
  }
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<T> value_;
  std::optional<T> spare_;  // storage given back (exchange)
  std::size_t overwritten_ = 0;
  bool closed_ = false;
};

/// A bounded FIFO; when full, put() drops the OLDEST element (counted in dropped()), so a
/// DDS callback never blocks. Thread-safe.
template <class T>
class BoundedQueue {
 public:
  /// Throws std::invalid_argument when capacity is 0.
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity) {
    if (capacity == 0) throw std::invalid_argument("BoundedQueue: capacity must be >= 1");
  }
  void put(T value) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.size() == capacity_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(value));
    }
    cv_.notify_one();
  }
  /// Oldest element, waiting up to `timeout`; std::nullopt on timeout or after close() when empty.
  template <class Rep, class Period>
  std::optional<T> wait_take(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return !queue_.empty() || closed_; });
    if (queue_.empty()) return std::nullopt;
    T out = std::move(queue_.front());
    queue_.pop_front();
    return out;
  }
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  std::size_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  std::size_t dropped_ = 0;
  bool closed_ = false;
};

/// The newest value of each of a fixed number of slots (e.g. one per camera), with one waiter
/// for all of them: put(k, v) replaces an unread value of slot k (counted in overwritten())
/// and never touches another slot, so a slow consumer loses old values, never other slots'.
/// Thread-safe.
template <class T>
class LatestPerSlot {
 public:
  /// Throws std::invalid_argument when slots is 0.
  explicit LatestPerSlot(std::size_t slots) : values_(slots), overwritten_(slots, 0) {
    if (slots == 0) throw std::invalid_argument("LatestPerSlot: slots must be >= 1");
  }
  std::size_t slots() const { return values_.size(); }
  /// Stores `value` in slot k (< slots(), else std::out_of_range).
  void put(std::size_t k, T value) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::optional<T>& slot = values_.at(k);
      if (slot) ++overwritten_[k];
      slot = std::move(value);
    }
    cv_.notify_all();
  }
  /// Waits up to `timeout` until a slot holds an unread value, then takes every unread one
  /// (in slot order). Empty on timeout, or after close() when nothing is unread.
  template <class Rep, class Period>
  std::vector<std::pair<std::size_t, T>> wait_take_all(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    auto any = [&] {
      for (const auto& v : values_) {
        if (v) return true;
      }
      return false;
    };
    cv_.wait_for(lock, timeout, [&] { return closed_ || any(); });
    std::vector<std::pair<std::size_t, T>> out;
    for (std::size_t k = 0; k < values_.size(); ++k) {
      if (values_[k]) {
        out.emplace_back(k, std::move(*values_[k]));
        values_[k].reset();
      }
    }
    return out;
  }
  /// Wakes the waiter; later waits return at once.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  bool closed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_;
  }
  /// Values replaced unread, in slots [first, last) (default: all).
  std::size_t overwritten(std::size_t first = 0, std::size_t last = static_cast<std::size_t>(-1)) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::size_t end = std::min(last, overwritten_.size());
    if (first >= end) return 0;
    const auto begin = overwritten_.begin();
    return std::accumulate(begin + static_cast<std::ptrdiff_t>(first), begin + static_cast<std::ptrdiff_t>(end),
                           std::size_t{0});
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::optional<T>> values_;
  std::vector<std::size_t> overwritten_;
  bool closed_ = false;
};

}  // namespace orcamesh::mesh
