#pragma once
// The outcome of a decode: the core value, or the reason the sample could not be converted.
// Decoding runs on receive paths, on samples from other processes: it never throws (a sample
// that cannot be converted faithfully is refused with a reason, and the caller counts it).

#include <optional>
#include <string>
#include <utility>

namespace orcamesh::wire {

/// Why a sample is refused, or std::nullopt when it is fine (the mesh validator's type too).
using Rejection = std::optional<std::string>;

template <class T>
class Decoded {
 public:
  static Decoded ok(T value) { return Decoded(std::move(value), {}); }
  static Decoded refused(std::string reason) { return Decoded(std::nullopt, std::move(reason)); }

  /// True when the sample decoded.
  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  /// The value; only when ok().
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T& operator*() const& { return *value_; }
  const T* operator->() const { return &*value_; }
  /// Why it was refused; empty when ok().
  const std::string& reason() const { return reason_; }

 private:
  Decoded(std::optional<T> v, std::string r) : value_(std::move(v)), reason_(std::move(r)) {}
  std::optional<T> value_;
  std::string reason_;
};

}  // namespace orcamesh::wire
