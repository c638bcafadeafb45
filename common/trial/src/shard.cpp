#include "orcamesh/trial/shard.hpp"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "orcamesh/avoidance/keep_right.hpp"
#include "orcamesh/trial/report.hpp"

namespace fs = std::filesystem;

namespace orcamesh::trial {
namespace {

constexpr const char* kMagic = "orcamesh_partial";
constexpr const char* kVersion = "1";

// Each record's fields in file order, listed once for writing and reading alike (T is the
// record, const when written): v(field) for every field.
template <class T, class V>
void trial_fields(T& t, V&& v) {
  v(t.index), v(t.seed), v(t.stats.frames), v(t.stats.detections), v(t.stats.commands), v(t.stats.physics_steps);
  v(t.stats.simulated_s), v(t.stats.wall_s), v(t.error);
}
template <class T, class V>
void world_collision_fields(T& c, V&& v) {
  v(c.a), v(c.b), v(c.start_s), v(c.end_s), v(c.max_depth_m), v(c.max_depth_time_s);
}
template <class T, class V>
void pair_fields(T& p, V&& v) {
  v(p.a), v(p.b), v(p.outcome), v(p.a_tracked_b), v(p.b_tracked_a), v(p.a_measured), v(p.b_measured), v(p.avoided);
  v(p.both_avoiding_s), v(p.same_side_s), v(p.longest_same_side_s), v(p.dance_start_s), v(p.min_u_dot);
  v(p.max_u_dot);
  auto& s = p.separation;
  v(s.collision), v(s.first_contact_s), v(s.max_depth_m), v(s.max_depth_s), v(s.contact_duration_s);
  v(s.min_center_distance_m), v(s.min_center_distance_s), v(s.min_normalized_distance);
  v(s.min_normalized_distance_s), v(s.samples);
}
template <class T, class V>
void error_count_fields(T& e, V&& v) {
  v(e.used), v(e.outside_truth), v(e.beyond_bins), v(e.coasting_skipped), v(e.non_finite), v(e.unknown_target);
}
template <class T, class V>
void error_sample_fields(T& e, V&& v) {
  v(e.observer), v(e.target), v(e.stamp_s), v(e.true_distance_m), v(e.los_error_m), v(e.error_m);
}
template <class T, class V>
void convergence_fit_fields(T& g, V&& v) {
  auto& f = g.convergence_fit;
  v(f.ok), v(f.used), v(f.t0_s), v(f.amplitude), v(f.halving_time_s), v(f.r2), v(g.control_period_s);
}
template <class T, class V>
void convergence_fields(T& c, V&& v) {
  v(c.t_s), v(c.u_norm_mps), v(c.in_velocity_obstacle), v(c.correction_norm_mps);
}

template <class T, class V>
void pilot_cost_fields(T& c, V&& v) {
  v(c.drone), v(c.detour_m), v(c.time_lost_s);
}

// Writes one line of partial.tsv: a tag, then tab-separated fields.
class LineWriter {
 public:
  explicit LineWriter(const char* tag) : text_(tag) {}
  void operator()(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    add(buf);
  }
  void operator()(std::uint64_t v) { add(std::to_string(v)); }
  void operator()(bool v) { add(v ? "1" : "0"); }
  void operator()(scoring::Outcome o) { add(std::to_string(static_cast<int>(o))); }
  void operator()(const scoring::Vec3& v) { (*this)(v.x()), (*this)(v.y()), (*this)(v.z()); }
  void operator()(const std::string& s) {
    std::string clean = s;
    for (char& c : clean) {
      if (c == '\t' || c == '\n' || c == '\r') c = ' ';
    }
    add(clean);
  }
  std::string text() const { return text_; }

 private:
  void add(const std::string& s) {
    text_ += '\t';
    text_ += s;
  }
  std::string text_;
};

// Reads the fields of one line of partial.tsv in order; every failure names the file and line.
class LineReader {
 public:
  LineReader(std::vector<std::string> f, std::string where) : f_(std::move(f)), where_(std::move(where)) {}
  const std::string& tag() const { return f_.front(); }
  /// Starts reading at field `first` (1: the first after the tag).
  LineReader& from(std::size_t first) {
    next_ = first;
    return *this;
  }
  void operator()(double& v) {
    const std::string& s = take();
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0') fail("field " + std::to_string(next_ - 1) + " '" + s + "' is not a number");
  }
  void operator()(std::uint64_t& v) {
    const std::string& s = take();
    char* end = nullptr;
    errno = 0;
    v = std::strtoull(s.c_str(), &end, 10);
    if (s.empty() || s[0] == '-' || *end != '\0' || errno == ERANGE) {
      fail("field " + std::to_string(next_ - 1) + " '" + s + "' is not a count");
    }
  }
  void operator()(bool& v) {
    std::uint64_t n = 0;
    (*this)(n);
    if (n > 1) fail("field " + std::to_string(next_ - 1) + " must be 0 or 1");
    v = n == 1;
  }
  void operator()(scoring::Outcome& o) {
    std::uint64_t n = 0;
    (*this)(n);
    if (n > static_cast<std::uint64_t>(scoring::Outcome::BothNonCooperative)) fail("unknown outcome " + std::to_string(n));
    o = static_cast<scoring::Outcome>(n);
  }
  void operator()(scoring::Vec3& v) { (*this)(v.x()), (*this)(v.y()), (*this)(v.z()); }
  void operator()(std::string& s) { s = take(); }
  /// Every field read, none left over.
  void done() const {
    if (next_ != f_.size()) fail(tag() + " has " + std::to_string(f_.size() - 1) + " fields, not " + std::to_string(next_ - 1));
  }
  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(where_ + ": " + why); }

 private:
  const std::string& take() {
    if (next_ >= f_.size()) fail(tag() + " has too few fields (" + std::to_string(f_.size() - 1) + ")");
    return f_[next_++];
  }
  std::vector<std::string> f_;
  std::string where_;
  std::size_t next_ = 1;
};

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t tab = line.find('\t', start);
    out.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) return out;
    start = tab + 1;
  }
}

// A line of a record that belongs to trial `index`: tag, index, the record's fields.
template <class R, class Fields>
std::string trial_line(const char* tag, std::uint64_t index, const R& record, Fields fields) {
  LineWriter w(tag);
  w(index);
  fields(record, w);
  return w.text();
}

void write_trial_lines(std::vector<std::string>& lines, const TrialResult& t, const TrialDigest& g) {
  const std::uint64_t k = t.index;
  LineWriter head("trial");
  trial_fields(t, head);
  lines.push_back(head.text());
  for (const world::CollisionEvent& c : t.world_collisions) {
    lines.push_back(trial_line("world_collision", k, c, [](const auto& r, auto& w) { world_collision_fields(r, w); }));
  }
  for (const scoring::PairOutcome& p : t.pairs) {
    lines.push_back(trial_line("pair", k, p, [](const auto& r, auto& w) { pair_fields(r, w); }));
  }
  lines.push_back(trial_line("error_counts", k, g.error, [](const auto& r, auto& w) { error_count_fields(r, w); }));
  for (const scoring::ErrorSample& s : g.error.samples) {
    lines.push_back(trial_line("error_sample", k, s, [](const auto& r, auto& w) { error_sample_fields(r, w); }));
  }
  lines.push_back(trial_line("convergence_fit", k, g, [](const auto& r, auto& w) { convergence_fit_fields(r, w); }));
  for (const ConvergenceRow& c : g.convergence) {
    lines.push_back(trial_line("convergence", k, c, [](const auto& r, auto& w) { convergence_fields(r, w); }));
  }
  for (const PilotCost& c : g.pilot_costs) {
    lines.push_back(trial_line("pilot_cost", k, c, [](const auto& r, auto& w) { pilot_cost_fields(r, w); }));
  }
}

// What one partial.tsv holds.
struct Partial {
  std::string dir;
  std::string name, fingerprint;
  Shard shard;
  std::uint64_t batch_trials = 0;
  double wall_s = 0.0;
  std::vector<TrialResult> trials;
  std::vector<TrialDigest> digests;
};

// A per-trial line: its trial must be the last "trial" line's. Reads the record's fields.
template <class R, class Fields>
void read_into(const Partial& p, LineReader& f, R& record, Fields fields) {
  std::uint64_t index = 0;
  f.from(1)(index);
  if (p.trials.empty() || p.trials.back().index != index) f.fail("a " + f.tag() + " line outside its trial");
  fields(record, f);
  f.done();
}

void read_trial_line(Partial& p, LineReader& f) {
  if (p.trials.empty()) f.fail("a " + f.tag() + " line before any trial line");
  TrialResult& t = p.trials.back();
  TrialDigest& g = p.digests.back();
  const std::string& tag = f.tag();
  if (tag == "world_collision") {
    read_into(p, f, t.world_collisions.emplace_back(), [](auto& r, auto& v) { world_collision_fields(r, v); });
  } else if (tag == "pair") {
    read_into(p, f, t.pairs.emplace_back(), [](auto& r, auto& v) { pair_fields(r, v); });
  } else if (tag == "error_counts") {
    read_into(p, f, g.error, [](auto& r, auto& v) { error_count_fields(r, v); });
  } else if (tag == "error_sample") {
    read_into(p, f, g.error.samples.emplace_back(), [](auto& r, auto& v) { error_sample_fields(r, v); });
  } else if (tag == "convergence_fit") {
    read_into(p, f, g, [](auto& r, auto& v) { convergence_fit_fields(r, v); });
  } else if (tag == "convergence") {
    read_into(p, f, g.convergence.emplace_back(), [](auto& r, auto& v) { convergence_fields(r, v); });
  } else if (tag == "pilot_cost") {
    read_into(p, f, g.pilot_costs.emplace_back(), [](auto& r, auto& v) { pilot_cost_fields(r, v); });
  } else {
    f.fail("unknown line '" + tag + "'");
  }
}

Partial read_partial(const fs::path& dir) {
  const fs::path path = dir / "partial.tsv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("merge: cannot read " + path.string());
  Partial p;
  p.dir = dir.string();
  std::size_t n = 0;
  bool ended = false;
  for (std::string line; std::getline(in, line); ++n) {
    LineReader f(split_tabs(line), path.string() + ":" + std::to_string(n + 1));
    if (ended) f.fail("lines after the end line");
    if (n == 0) {
      std::string version;
      f(version);
      if (f.tag() != kMagic || version != kVersion) f.fail("not an orcamesh partial of version 1");
    } else if (f.tag() == "experiment") {
      f(p.name), f(p.fingerprint);
    } else if (f.tag() == "shard") {
      std::uint64_t k = 0, count = 0;
      f(k), f(count), f(p.batch_trials);
      p.shard = {k, count};
    } else if (f.tag() == "wall_s") {
      f(p.wall_s);
    } else if (f.tag() == "trial") {
      trial_fields(p.trials.emplace_back(), f);
      p.digests.emplace_back();
    } else if (f.tag() == "end") {
      std::uint64_t lines = 0;
      f(lines);
      if (lines != n) f.fail("the end line counts " + std::to_string(lines) + " lines, the file has " + std::to_string(n));
      ended = true;
    } else {
      read_trial_line(p, f);
    }
    f.done();
  }
  if (!ended) throw std::runtime_error("merge: " + path.string() + " has no end line (cut short)");
  return p;
}

void check_partial(const Partial& p, const Partial& first, const ExperimentSpec& spec, const std::string& fingerprint) {
  auto bad = [&](const std::string& why) { throw std::runtime_error("merge: " + p.dir + ": " + why); };
  if (p.name != spec.name) bad("a shard of experiment '" + p.name + "', not '" + spec.name + "'");
  if (p.fingerprint != fingerprint) {
    bad("run from other experiment, scenario or sensing files or another --passing-rule (fingerprint " +
        p.fingerprint + ", these files " + fingerprint + ")");
  }
  if (p.shard.count != first.shard.count || p.batch_trials != first.batch_trials) {
    bad("shard " + std::to_string(p.shard.index) + "/" + std::to_string(p.shard.count) + " of " +
        std::to_string(p.batch_trials) + " trials beside shards of " + std::to_string(first.shard.count) + " of " +
        std::to_string(first.batch_trials));
  }
  if (p.batch_trials > spec.trials) {
    bad("a batch of " + std::to_string(p.batch_trials) + " trials, more than the experiment's " +
        std::to_string(spec.trials) + " (run with --trials N? the merge needs the same)");
  }
  std::vector<std::size_t> got;
  for (const TrialResult& t : p.trials) got.push_back(t.index);
  if (got != shard_trials(p.batch_trials, p.shard)) bad("its trials are not those of its shard");
  for (const TrialResult& t : p.trials) {
    if (t.seed != spec.first_seed + t.index) bad("trial " + std::to_string(t.index) + " has another seed");
  }
}

void copy_file(const fs::path& from, const fs::path& to, std::vector<std::string>& written) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error("write_merged_report: cannot copy " + from.string() + ": " + ec.message());
  written.push_back(to.string());
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  auto number = [&](const std::string& s) -> std::size_t {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) {
      throw std::invalid_argument("--shard: '" + text + "' is not K/N with whole numbers 1 <= K <= N <= 100000");
    }
    return static_cast<std::size_t>(std::stoul(s));
  };
  if (slash == std::string::npos) number("");
  const Shard s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.index < 1 || s.count < 1 || s.index > s.count || s.count > 100000) number("");
  return s;
}

std::vector<std::size_t> shard_trials(std::size_t n, const Shard& s) {
  if (s.index < 1 || s.index > s.count) throw std::invalid_argument("shard_trials: shard index must be in [1, count]");
  std::vector<std::size_t> out;
  for (std::size_t k = (s.index - 1) * n / s.count; k < s.index * n / s.count; ++k) out.push_back(k);
  return out;
}

std::string shard_dir(const std::string& out, const std::string& name, const Shard& s) {
  return (fs::path(out) / (name + ".shards") / (std::to_string(s.index) + "-of-" + std::to_string(s.count))).string();
}

std::string experiment_fingerprint(const std::string& experiment_file, const ExperimentSpec& spec) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const std::string& bytes) {
    for (const char c : bytes + '\0') {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
  };
  std::vector<std::string> paths{experiment_file, spec.scenario_path};
  if (!spec.sensing_path.empty()) paths.push_back(spec.sensing_path);
  for (const std::string& path : paths) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("experiment_fingerprint: cannot read " + path);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    mix(bytes.str());
  }
  // Options given on the command line (apply_sensing, apply_passing_rule) show in the name, and
  // the passing rule may differ from the file's: both are part of what was run.
  mix(spec.name);
  mix(avoidance::to_string(spec.pipeline.passing_rule));
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

void write_partial(const BatchResult& b, const Shard& shard, std::size_t batch_trials, const std::string& fingerprint,
                   const std::string& dir) {
  if (b.digests.size() != b.trials.size()) throw std::invalid_argument("write_partial: the batch is not tabulated");
  std::vector<std::string> lines;
  auto header = [&lines](const char* tag, auto... fields) {
    LineWriter w(tag);
    (w(fields), ...);
    lines.push_back(w.text());
  };
  header(kMagic, std::string(kVersion));
  header("experiment", b.spec.name, fingerprint);
  header("shard", std::uint64_t{shard.index}, std::uint64_t{shard.count}, std::uint64_t{batch_trials});
  header("wall_s", b.wall_time_s);
  for (std::size_t i = 0; i < b.trials.size(); ++i) write_trial_lines(lines, b.trials[i], b.digests[i]);
  header("end", std::uint64_t{lines.size()});

  fs::create_directories(dir);
  const fs::path tmp = fs::path(dir) / "partial.tsv.tmp", path = fs::path(dir) / "partial.tsv";
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const std::string& l : lines) out << l << '\n';
    out.close();
    if (!out) throw std::runtime_error("write_partial: cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("write_partial: cannot rename " + tmp.string() + ": " + ec.message());
}

MergedBatch merge_shards(const ExperimentSpec& spec, const std::string& fingerprint, const std::string& out) {
  const fs::path root = fs::path(out) / (spec.name + ".shards");
  std::vector<Partial> parts;
  if (fs::is_directory(root)) {
    for (const fs::directory_entry& e : fs::directory_iterator(root)) {
      if (e.is_directory() && e.path().filename().string().find("-of-") != std::string::npos) {
        parts.push_back(read_partial(e.path()));
      }
    }
  }
  if (parts.empty()) throw std::runtime_error("merge: no shard of " + spec.name + " in " + root.string());
  std::sort(parts.begin(), parts.end(), [](const Partial& a, const Partial& b) { return a.shard.index < b.shard.index; });
  std::map<std::size_t, std::string> seen;
  for (const Partial& p : parts) {
    check_partial(p, parts.front(), spec, fingerprint);
    const auto [it, fresh] = seen.emplace(p.shard.index, p.dir);
    if (!fresh) throw std::runtime_error("merge: shard " + std::to_string(p.shard.index) + " twice: " + it->second + ", " + p.dir);
  }
  const std::size_t n_shards = parts.front().shard.count;
  for (std::size_t k = 1; k <= n_shards; ++k) {
    if (!seen.count(k)) {
      throw std::runtime_error("merge: shard " + std::to_string(k) + " of " + std::to_string(n_shards) + " is missing (" +
                               shard_dir(out, spec.name, {k, n_shards}) + "/partial.tsv)");
    }
  }
  MergedBatch m;
  m.batch.spec = spec;
  m.batch.shards = n_shards;
  for (Partial& p : parts) {  // in shard order, so in trial order: the shards are contiguous blocks
    m.batch.wall_time_s += p.wall_s;
    for (std::size_t i = 0; i < p.trials.size(); ++i) {
      m.batch.trials.push_back(std::move(p.trials[i]));
      m.batch.digests.push_back(std::move(p.digests[i]));
      m.trial_dirs.push_back(p.dir);
    }
  }
  tabulate_digests(m.batch);
  return m;
}

std::vector<std::string> write_merged_report(const MergedBatch& m, const std::string& dir) {
  std::vector<std::string> written = write_report(m.batch, dir);
  if (m.batch.spec.kind != ExperimentKind::HeadOn) return written;
  const std::pair<scoring::Outcome, const char*> files[] = {{scoring::Outcome::ReciprocalDance, "trajectory_dance.csv"},
                                                            {scoring::Outcome::Smooth, "trajectory_smooth.csv"}};
  for (const auto& [outcome, file] : files) {
    const auto k = first_trial_with(m.batch, outcome);
    if (!k) continue;
    for (std::size_t i = 0; i < m.batch.trials.size(); ++i) {
      if (m.batch.trials[i].index == *k) copy_file(fs::path(m.trial_dirs[i]) / file, fs::path(dir) / file, written);
    }
  }
  return written;
}

}  // namespace orcamesh::trial
