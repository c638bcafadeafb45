#include "orcamesh/launcher/restart.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace orcamesh::launcher {

void BackoffParams::validate() const {
  if (!(initial_delay_s > 0.0) || !std::isfinite(initial_delay_s))
    throw std::invalid_argument("BackoffParams.initial_delay_s must be > 0");
  if (!(factor >= 1.0) || !std::isfinite(factor)) throw std::invalid_argument("BackoffParams.factor must be >= 1");
  if (!(max_delay_s >= initial_delay_s) || !std::isfinite(max_delay_s))
    throw std::invalid_argument("BackoffParams.max_delay_s must be >= initial_delay_s");
  if (!(reset_after_s > 0.0) || !std::isfinite(reset_after_s))
    throw std::invalid_argument("BackoffParams.reset_after_s must be > 0");
}

std::string ExitStatus::describe() const {
  if (!signaled) return "exit code " + std::to_string(code);
  const char* name = ::strsignal(code);
  return "signal " + std::to_string(code) + (name ? std::string(" (") + name + ")" : std::string());
}

RestartTracker::RestartTracker(RestartSpec spec, BackoffParams params) : spec_(spec), params_(params) {
  params_.validate();
  if (spec_.max_retries < 0) throw std::invalid_argument("RestartSpec.max_retries must be >= 0");
}

std::optional<double> RestartTracker::on_exit(const ExitStatus& status, double run_time_s, bool stopping) {
  if (stopping) return std::nullopt;
  switch (spec_.mode) {
    case RestartMode::kNo:
      return std::nullopt;
    case RestartMode::kOnFailure:
      if (!status.failed()) return std::nullopt;
      if (spec_.max_retries > 0 && failures_counted_ >= spec_.max_retries) return std::nullopt;
      ++failures_counted_;
      break;
    case RestartMode::kAlways:
    case RestartMode::kUnlessStopped:
      break;
  }
  if (run_time_s >= params_.reset_after_s) consecutive_ = 0;
  const double delay =
      std::min(params_.max_delay_s, params_.initial_delay_s * std::pow(params_.factor, static_cast<double>(consecutive_)));
  ++consecutive_;
  ++restarts_;
  return delay;
}

}  // namespace orcamesh::launcher
