#include "orcamesh/trial/batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <ostream>
#include <stdexcept>
#include <thread>

namespace orcamesh::trial {

// ---------------------------------------------------------------------------------------------

struct ProgressBar::Impl {
  std::ostream* out = nullptr;
  std::size_t total = 0;
  std::string label;
  std::mutex mutex;
  std::size_t done = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_draw{};
  bool finished = false;

  static std::string clock(double s) {
    const long t = static_cast<long>(s + 0.5);
    char buf[32];
    if (t >= 60) {
      std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    } else {
      std::snprintf(buf, sizeof buf, "%lds", t);
    }
    return buf;
  }

  void draw(bool force) {
    if (out == nullptr) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_draw < std::chrono::milliseconds(200)) return;
    last_draw = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    constexpr int kWidth = 30;
    const int filled = total == 0 ? kWidth : static_cast<int>(kWidth * done / total);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::string eta;
    if (done > 0 && done < total) {
      eta = "  ~" + clock(elapsed / static_cast<double>(done) * static_cast<double>(total - done)) + " left";
    }
    *out << "\r" << label << " [" << bar << "] " << done << "/" << total << " trials  " << clock(elapsed)
         << " elapsed" << eta << "   " << std::flush;
  }
};

ProgressBar::ProgressBar(std::ostream* out, std::size_t total, std::string label) : impl_(std::make_shared<Impl>()) {
  impl_->out = out;
  impl_->total = total;
  impl_->label = std::move(label);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->draw(true);
}

void ProgressBar::advance() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  ++impl_->done;
  impl_->draw(impl_->done == impl_->total);
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->finished) return;
  impl_->finished = true;
  impl_->draw(true);
  if (impl_->out != nullptr) *impl_->out << "\n" << std::flush;
}

// ---------------------------------------------------------------------------------------------

const char* to_string(BatchMode m) { return m == BatchMode::Mesh ? "through the mesh" : "in process"; }

void tabulate_batch(BatchResult& out) {
  out.digests.assign(out.trials.size(), TrialDigest{});
  for (std::size_t i = 0; i < out.trials.size(); ++i) {
    if (out.trials[i].error.empty()) out.digests[i] = digest_trial(out.spec, out.trials[i]);
  }
  tabulate_digests(out);
}

void tabulate_digests(BatchResult& out) {
  if (out.digests.size() != out.trials.size()) {
    throw std::invalid_argument("tabulate_digests: " + std::to_string(out.digests.size()) + " digests for " +
                                std::to_string(out.trials.size()) + " trials");
  }
  out.pairs.clear();
  out.failed = 0;
  out.simulated_time_s = 0.0;
  out.error = scoring::EstimateErrorReport{};
  for (std::size_t i = 0; i < out.trials.size(); ++i) {
    const TrialResult& r = out.trials[i];
    if (!r.error.empty()) {
      ++out.failed;
      continue;
    }
    out.pairs.insert(out.pairs.end(), r.pairs.begin(), r.pairs.end());
    out.simulated_time_s += r.stats.simulated_s;
    const scoring::EstimateErrorReport& e = out.digests[i].error;
    out.error.samples.insert(out.error.samples.end(), e.samples.begin(), e.samples.end());
    out.error.used += e.used;
    out.error.outside_truth += e.outside_truth;
    out.error.beyond_bins += e.beyond_bins;
    out.error.coasting_skipped += e.coasting_skipped;
    out.error.non_finite += e.non_finite;
    out.error.unknown_target += e.unknown_target;
  }
  out.table = scoring::tabulate(out.pairs);
  scoring::bin_estimate_errors(out.error, out.spec.error_bins);
}

BatchResult run_batch(const ExperimentSpec& spec, const BatchOptions& options) {
  spec.validate();
  const auto t0 = std::chrono::steady_clock::now();
  BatchResult out;
  out.spec = spec;
  std::vector<std::size_t> indices = options.trial_indices;
  if (indices.empty()) {
    const std::size_t n = options.limit == 0 ? spec.trials : std::min(options.limit, spec.trials);
    for (std::size_t k = 0; k < n; ++k) indices.push_back(k);
  }
  for (std::size_t k : indices) {
    if (k >= spec.trials) {
      throw std::out_of_range("run_batch: trial " + std::to_string(k) + " of an experiment with " +
                              std::to_string(spec.trials) + " trials");
    }
  }
  const std::size_t n = indices.size();
  out.trials.resize(n);

  TrialOptions topt;
  topt.pipeline = spec.pipeline;
  topt.delivery = spec.delivery;
  topt.outcome = spec.outcome;
  topt.stop_after_pass_s = spec.stop_after_pass_s;
  topt.validate();

  std::size_t threads = options.threads;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, std::max<std::size_t>(n, 1));

  ProgressBar bar(options.progress, n, spec.name);
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      const std::size_t k = indices[i];
      TrialResult& r = out.trials[i];
      try {
        r = run_trial(trial_scenario(spec, k), topt);
      } catch (const std::exception& ex) {
        r = TrialResult{};
        r.error = ex.what();
      }
      r.index = k;
      r.seed = spec.first_seed + k;
      bar.advance();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  bar.finish();

  tabulate_batch(out);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace orcamesh::trial
