#include "orcamesh/observe/reader_retry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orcamesh::observe {

ReaderRetry::ReaderRetry(ReaderRetryParams p) : p_(p) {
  if (!std::isfinite(p_.first_wait_s) || p_.first_wait_s <= 0.0)
    throw std::invalid_argument("ReaderRetry: first_wait_s must be finite and > 0");
  if (p_.doublings > 16) throw std::invalid_argument("ReaderRetry: doublings must be <= 16");
}

double ReaderRetry::wait_s() const { return std::ldexp(p_.first_wait_s, static_cast<int>(std::min(level_, p_.doublings))); }

bool ReaderRetry::update(double now_s, int matched, int writers) {
  if (writers <= 0 || matched >= writers) {
    short_since_s_.reset();
    level_ = 0;
    return false;
  }
  if (!short_since_s_) {
    short_since_s_ = now_s;
    return false;
  }
  if (now_s - *short_since_s_ < wait_s()) return false;
  ++remakes_;
  ++level_;
  short_since_s_ = now_s;  // the new reader is short from now on, until it matches
  return true;
}

}  // namespace orcamesh::observe
