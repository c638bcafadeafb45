#include "orcamesh/launcher/supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace orcamesh::launcher {
namespace {

// The one supervisor whose run() is active: signal handlers reach it through this.
std::atomic<Supervisor*> g_active{nullptr};
std::atomic<int> g_wake_fd{-1};

void wake() {
  const int fd = g_wake_fd.load();
  if (fd >= 0) {
    const char b = 1;
    [[maybe_unused]] const ssize_t n = ::write(fd, &b, 1);
  }
}

void on_sigchld(int) {
  const int saved = errno;
  wake();
  errno = saved;
}

void on_stop_signal(int) {
  const int saved = errno;
  if (Supervisor* s = g_active.load()) s->request_stop();
  errno = saved;
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}

// Child side after fork: only async-signal-safe calls until exec. Reports failures as
// (stage, errno) on `report_fd` and exits 127.
[[noreturn]] void exec_child(const ProcessSpec& spec, char* const* argv, char* const* envp, int log_fd, int report_fd,
                             pid_t parent) {
  auto fail = [&](int stage) {
    const int err[2] = {stage, errno};
    [[maybe_unused]] const ssize_t n = ::write(report_fd, err, sizeof err);
    ::_exit(127);
  };
  ::setpgid(0, 0);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  for (int sig : {SIGINT, SIGTERM, SIGCHLD, SIGPIPE, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2}) ::signal(sig, SIG_DFL);
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(127);
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, 0);
  ::dup2(log_fd, 1);
  ::dup2(log_fd, 2);
  if (!spec.netns.empty()) {
    char path[512];
    std::snprintf(path, sizeof path, "/var/run/netns/%s", spec.netns.c_str());
    const int ns = ::open(path, O_RDONLY | O_CLOEXEC);
    if (ns < 0) fail(1);
    if (::setns(ns, CLONE_NEWNET) != 0) fail(2);
  }
  if (!spec.working_dir.empty() && ::chdir(spec.working_dir.c_str()) != 0) fail(3);
  ::execvpe(argv[0], argv, envp);
  fail(4);
  ::_exit(127);
}

const char* stage_name(int stage) {
  switch (stage) {
    case 1: return "cannot open the network namespace";
    case 2: return "cannot enter the network namespace";
    case 3: return "cannot change to the working directory";
    default: return "cannot execute";
  }
}

}  // namespace

Supervisor::Supervisor(std::vector<ProcessSpec> specs, SupervisorOptions options)
    : specs_(std::move(specs)), options_(std::move(options)) {
  options_.backoff.validate();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ProcessSpec& s = specs_[i];
    if (s.argv.empty()) throw std::invalid_argument("service '" + s.name + "': empty command");
    if (s.log_path.empty()) throw std::invalid_argument("service '" + s.name + "': no log path");
    for (const Dependency& d : s.depends_on) {
      if (!index.count(d.service))
        throw std::invalid_argument("service '" + s.name + "' depends on '" + d.service +
                                    "', which is not started before it");
    }
    index[s.name] = i;
    ServiceRecord r;
    r.name = s.name;
    records_.push_back(r);
    children_.emplace_back(RestartTracker(s.restart, options_.backoff));
    children_.back().start_at_s = 0.0;
  }
  if (!options_.exit_code_from.empty() && !index.count(options_.exit_code_from))
    throw std::invalid_argument("--exit-code-from: no service '" + options_.exit_code_from + "'");
}

Supervisor::~Supervisor() {
  if (wake_pipe_[0] >= 0) ::close(wake_pipe_[0]);
  if (wake_pipe_[1] >= 0) ::close(wake_pipe_[1]);
}

double Supervisor::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void Supervisor::event(const std::string& what) const {
  if (!options_.verbose) return;
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(3);
  os << "orcamesh_launch";
  if (!options_.label.empty()) os << "[" << options_.label << "]";
  os << " " << now_s() << "s: " << what << "\n";
  std::cerr << os.str() << std::flush;
}

void Supervisor::request_stop() {
  stop_requested_.store(true);
  const int fd = wake_pipe_[1];
  if (fd >= 0) {
    const char b = 1;
    [[maybe_unused]] const ssize_t n = ::write(fd, &b, 1);
  }
}

void Supervisor::install_signal_handlers() {
  g_active.store(this);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
}

bool Supervisor::dependencies_ready(std::size_t index, bool* failed) const {
  *failed = false;
  for (const Dependency& d : specs_[index].depends_on) {
    std::size_t j = 0;
    while (specs_[j].name != d.service) ++j;
    const Child& c = children_[j];
    if (d.condition == DependsCondition::kStarted) {
      if (records_[j].starts == 0) {
        if (c.finished) *failed = true;
        return false;
      }
    } else {
      if (!c.finished) return false;
      if (!c.completed_ok) {
        *failed = true;
        return false;
      }
    }
  }
  return true;
}

void Supervisor::start(std::size_t i) {
  const ProcessSpec& spec = specs_[i];
  Child& c = children_[i];
  ServiceRecord& r = records_[i];
  c.start_at_s.reset();

  // Everything the child needs is built before fork.
  std::vector<std::string> env_strings;
  std::map<std::string, std::size_t> pos;
  for (char** e = environ; e && *e; ++e) {
    std::string kv(*e);
    const auto eq = kv.find('=');
    pos[kv.substr(0, eq)] = env_strings.size();
    env_strings.push_back(kv);
  }
  for (const auto& [k, v] : spec.environment) {
    const auto it = pos.find(k);
    if (it != pos.end()) {
      env_strings[it->second] = k + "=" + v;
    } else {
      pos[k] = env_strings.size();
      env_strings.push_back(k + "=" + v);
    }
  }
  std::vector<char*> envp;
  for (std::string& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = spec.argv;
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);

  const int log_fd = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    r.start_failed = true;
    r.last_error = "cannot open log file " + spec.log_path + ": " + std::strerror(errno);
    c.finished = true;
    event(spec.name + ": " + r.last_error);
    return;
  }
  {
    std::ostringstream header;
    header << "=== orcamesh_launch: start " << (r.starts + 1) << " of " << spec.name << ":";
    for (const std::string& a : spec.argv) header << " " << a;
    if (!spec.netns.empty()) header << " (netns " << spec.netns << ")";
    header << " ===\n";
    const std::string h = header.str();
    [[maybe_unused]] const ssize_t n = ::write(log_fd, h.data(), h.size());
  }
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    ::close(log_fd);
    throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    ::close(report[0]);
    ::close(report[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(report[0]);
    exec_child(spec, argv.data(), envp.data(), log_fd, report[1], parent);
  }
  ::setpgid(pid, pid);  // also in the child: whichever runs first
  ::close(log_fd);
  ::close(report[1]);
  int err[2] = {0, 0};
  ssize_t got;
  do {
    got = ::read(report[0], err, sizeof err);
  } while (got < 0 && errno == EINTR);
  ::close(report[0]);
  if (got == static_cast<ssize_t>(sizeof err)) {
    int st = 0;
    ::waitpid(pid, &st, 0);
    r.start_failed = true;
    r.last_error = std::string(stage_name(err[0])) + " for " + spec.argv[0] +
                   (spec.netns.empty() ? "" : " (netns " + spec.netns + ")") + ": " + std::strerror(err[1]);
    c.finished = true;
    event(spec.name + ": " + r.last_error);
    return;
  }
  c.pid = pid;
  c.started_at_s = now_s();
  ++r.starts;
  r.running = true;
  event(spec.name + ": started pid " + std::to_string(pid) + (r.starts > 1 ? " (start " + std::to_string(r.starts) + ")" : ""));
}

void Supervisor::reap() {
  for (;;) {
    int st = 0;
    struct rusage ru {};
    const pid_t pid = ::wait4(-1, &st, WNOHANG, &ru);
    if (pid <= 0) return;
    std::size_t i = 0;
    while (i < children_.size() && children_[i].pid != pid) ++i;
    if (i == children_.size()) continue;  // not ours
    Child& c = children_[i];
    ServiceRecord& r = records_[i];
    ExitStatus status;
    if (WIFSIGNALED(st)) {
      status.signaled = true;
      status.code = WTERMSIG(st);
    } else {
      status.code = WEXITSTATUS(st);
    }
    // Anything left in the service's process group goes with it.
    ::kill(-pid, SIGKILL);
    c.pid = -1;
    r.running = false;
    r.last_exit = status;
    const double ran = now_s() - c.started_at_s;
    r.cpu_s += static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
               static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
    r.wall_s += ran;
    r.max_rss_kib = std::max(r.max_rss_kib, static_cast<long>(ru.ru_maxrss));
    const std::optional<double> delay = c.tracker.on_exit(status, ran, stop_requested_.load() || stopping_);
    r.restarts = c.tracker.restarts();
    if (delay) {
      c.start_at_s = now_s() + *delay;
      std::ostringstream os;
      os.precision(3);
      os << specs_[i].name << ": " << status.describe() << " after " << ran << " s; restart "
         << c.tracker.restarts() << " (" << to_string(specs_[i].restart) << ") in " << *delay << " s";
      event(os.str());
    } else {
      c.finished = true;
      c.completed_ok = !status.failed();
      event(specs_[i].name + ": " + status.describe() + (stopping_ ? "" : ", not restarted (" + to_string(specs_[i].restart) + ")"));
    }
  }
}

void Supervisor::stop_all() {
  stopping_ = true;
  for (Child& c : children_) c.start_at_s.reset();
  const double t = now_s();
  for (std::size_t k = children_.size(); k-- > 0;) {
    Child& c = children_[k];
    if (c.pid <= 0) continue;
    event(specs_[k].name + ": stopping (signal " + std::to_string(specs_[k].stop_signal) + ")");
    ::kill(-c.pid, specs_[k].stop_signal);
    c.stop_deadline_s = t + specs_[k].stop_grace_period_s;
    c.kill_sent = false;
  }
  for (;;) {
    reap();
    bool any = false;
    double next = 0.05;
    for (std::size_t k = 0; k < children_.size(); ++k) {
      Child& c = children_[k];
      if (c.pid <= 0) continue;
      any = true;
      if (!c.kill_sent && now_s() >= c.stop_deadline_s) {
        event(specs_[k].name + ": still running after its grace period; SIGKILL");
        ::kill(-c.pid, SIGKILL);
        c.kill_sent = true;
      }
    }
    if (!any) return;
    pollfd p{wake_pipe_[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(next * 1000)) > 0) {
      char buf[64];
      while (::read(wake_pipe_[0], buf, sizeof buf) > 0) {
      }
    }
  }
}

int Supervisor::run() {
  t0_ = std::chrono::steady_clock::now();
  stopping_ = false;
  if (::pipe2(wake_pipe_, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("pipe2 failed");
  g_wake_fd.store(wake_pipe_[1]);
  if (g_active.load() == nullptr) g_active.store(this);
  struct sigaction sa {}, old {};
  sa.sa_handler = on_sigchld;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_NOCLDSTOP;
  ::sigaction(SIGCHLD, &sa, &old);
  if (stop_requested_.load()) {
    const char b = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_pipe_[1], &b, 1);
  }

  int result = 0;
  bool exit_from_done = false;
  for (;;) {
    reap();
    if (stop_requested_.load()) {
      event("stop requested");
      break;
    }
    if (options_.duration_s && now_s() >= *options_.duration_s) {
      event("duration reached");
      break;
    }
    bool fatal = false;
    for (std::size_t i = 0; i < children_.size(); ++i) {
      Child& c = children_[i];
      if (records_[i].start_failed) {
        fatal = true;
        continue;
      }
      if (c.pid > 0 || c.finished || !c.start_at_s || *c.start_at_s > now_s()) continue;
      bool dep_failed = false;
      if (dependencies_ready(i, &dep_failed)) {
        start(i);
        if (records_[i].start_failed) fatal = true;
      } else if (dep_failed) {
        records_[i].last_error = "a dependency failed; not started";
        event(specs_[i].name + ": " + records_[i].last_error);
        c.finished = true;
        c.start_at_s.reset();
        fatal = true;
      }
    }
    if (fatal) {
      result = 1;
      break;
    }
    if (!options_.exit_code_from.empty()) {
      for (std::size_t i = 0; i < specs_.size(); ++i) {
        if (specs_[i].name == options_.exit_code_from && children_[i].finished) {
          const auto& e = records_[i].last_exit;
          result = e ? (e->signaled ? 128 + e->code : e->code) : 1;
          exit_from_done = true;
        }
      }
      if (exit_from_done) {
        event(options_.exit_code_from + " ended; stopping everything");
        break;
      }
    }
    const bool anything_left = std::any_of(children_.begin(), children_.end(),
                                           [](const Child& c) { return c.pid > 0 || (!c.finished && c.start_at_s); });
    if (!anything_left) {
      event("every service has ended");
      // A service that failed for good is a failure of the run.
      for (const ServiceRecord& r : records_)
        if (r.last_exit && r.last_exit->failed()) result = 1;
      break;
    }
    double timeout_s = 1.0;
    for (const Child& c : children_)
      if (c.pid <= 0 && c.start_at_s) timeout_s = std::min(timeout_s, std::max(0.0, *c.start_at_s - now_s()));
    if (options_.duration_s) timeout_s = std::min(timeout_s, std::max(0.0, *options_.duration_s - now_s()));
    pollfd p{wake_pipe_[0], POLLIN, 0};
    const int ms = static_cast<int>(std::ceil(timeout_s * 1000.0));
    if (::poll(&p, 1, ms) > 0) {
      char buf[64];
      while (::read(wake_pipe_[0], buf, sizeof buf) > 0) {
      }
    }
  }
  stop_all();
  ::sigaction(SIGCHLD, &old, nullptr);
  g_wake_fd.store(-1);
  if (g_active.load() == this) g_active.store(nullptr);
  return result;
}

std::string Supervisor::records_json() const {
  std::ostringstream os;
  os << "{\"services\":[";
  for (std::size_t i = 0; i < records_.size(); ++i) {
    const ServiceRecord& r = records_[i];
    if (i) os << ",";
    os << "{\"name\":\"" << json_escape(r.name) << "\",\"starts\":" << r.starts << ",\"restarts\":" << r.restarts
       << ",\"running\":" << (r.running ? "true" : "false") << ",\"start_failed\":" << (r.start_failed ? "true" : "false");
    if (r.last_exit) {
      os << ",\"last_exit\":{\"signaled\":" << (r.last_exit->signaled ? "true" : "false")
         << ",\"code\":" << r.last_exit->code << "}";
    } else {
      os << ",\"last_exit\":null";
    }
    os << ",\"last_error\":\"" << json_escape(r.last_error) << "\",\"cpu_s\":" << r.cpu_s << ",\"wall_s\":" << r.wall_s
       << ",\"cpu_fraction\":" << (r.wall_s > 0 ? r.cpu_s / r.wall_s : 0.0) << ",\"max_rss_kib\":" << r.max_rss_kib << "}";
  }
  os << "]}";
  return os.str();
}

}  // namespace orcamesh::launcher
