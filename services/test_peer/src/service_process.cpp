#include "orcamesh/test_peer/service_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace orcamesh::test_peer {

ServiceProcess::ServiceProcess(std::vector<std::string> argv) {
  if (argv.empty()) throw std::runtime_error("ServiceProcess: no program");
  static std::atomic<int> counter{0};
  stdout_path_ = (std::filesystem::temp_directory_path() / ("orcamesh_service_test_" + std::to_string(::getpid()) + "_" +
                                                             std::to_string(counter++) + ".out"))
                     .string();
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, stdout_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("ServiceProcess: cannot start " + argv[0]);
  }
}

ServiceProcess::~ServiceProcess() {
  if (alive()) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  std::remove(stdout_path_.c_str());
}

bool ServiceProcess::alive() {
  if (pid_ <= 0 || exited_status_) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    exited_status_ = status;
    return false;
  }
  return true;
}

ServiceProcess::Stopped ServiceProcess::stop() {
  Stopped s;
  if (alive()) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    exited_status_ = status;
  }
  s.wait_status = exited_status_.value_or(-1);
  s.clean = exited_status_ && WIFEXITED(*exited_status_) && WEXITSTATUS(*exited_status_) == 0;
  std::ifstream in(stdout_path_);
  std::stringstream text;
  text << in.rdbuf();
  s.out = text.str();
  return s;
}

std::optional<node::CountersLine> counters_of(const std::string& out, std::string_view service) {
  std::optional<node::CountersLine> last;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (auto c = node::parse_counters_line(line); c && c->service == service) last = std::move(c);
  }
  return last;
}

std::optional<double> field_of(const std::string& out, std::string_view line_prefix, std::string_view key) {
  std::optional<std::string> last;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.compare(0, line_prefix.size(), line_prefix) == 0) last = line;
  }
  if (!last) return std::nullopt;
  const std::string needle = std::string(key) + "=";
  std::size_t at = last->find(needle);
  while (at != std::string::npos && at > 0 && (*last)[at - 1] != ' ') at = last->find(needle, at + 1);
  if (at == std::string::npos) return std::nullopt;
  try {
    return std::stod(last->substr(at + needle.size()));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace orcamesh::test_peer
