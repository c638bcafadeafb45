#include "orcamesh/observe/writer_liveness.hpp"

#include <cmath>
#include <stdexcept>

namespace orcamesh::observe {

WriterLiveness::WriterLiveness(double lease_s) : lease_s_(lease_s) {
  if (!std::isfinite(lease_s) || lease_s <= 0.0) throw std::invalid_argument("WriterLiveness: lease_s must be finite and > 0");
}

void WriterLiveness::on_sample(const WriterId& writer, double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, fresh] = newest_s_.try_emplace(writer, now_s);
  if (fresh) return;
  if (now_s - it->second > lease_s_) ++closed_gaps_;
  if (now_s > it->second) it->second = now_s;
}

WriterLiveness::Counts WriterLiveness::counts(double now_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Counts c;
  c.lost = closed_gaps_;
  for (const auto& [writer, newest_s] : newest_s_) {
    if (now_s - newest_s <= lease_s_) {
      ++c.alive;
    } else {
      ++c.lost;  // an open gap: ended by its next sample, it is counted once, in closed_gaps_
    }
  }
  return c;
}

}  // namespace orcamesh::observe
