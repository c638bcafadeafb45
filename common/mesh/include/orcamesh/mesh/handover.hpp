#pragma once
// Hand-over from DDS callbacks to a service's worker thread. A reader's on_sample only puts
// the sample here; the worker waits for it. No Fast DDS in here.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>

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

}  // namespace orcamesh::mesh
