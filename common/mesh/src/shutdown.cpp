#include "orcamesh/mesh/shutdown.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <system_error>

namespace orcamesh::mesh {
namespace {
ShutdownSignal* g_instance = nullptr;
}

ShutdownSignal::ShutdownSignal() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) {
    throw std::system_error(errno, std::generic_category(), "ShutdownSignal: pipe2");
  }
  pipe_read_ = fds[0];
  pipe_write_ = fds[1];
}

ShutdownSignal& ShutdownSignal::install() {
  // Function-local static: constructed once, thread-safe; never destroyed before exit.
  static ShutdownSignal* instance = [] {
    auto* s = new ShutdownSignal();
    g_instance = s;
    struct sigaction sa {};
    sa.sa_handler = &ShutdownSignal::handle;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    if (::sigaction(SIGINT, &sa, nullptr) != 0 || ::sigaction(SIGTERM, &sa, nullptr) != 0) {
      throw std::system_error(errno, std::generic_category(), "ShutdownSignal: sigaction");
    }
    return s;
  }();
  return *instance;
}

void ShutdownSignal::handle(int signo) {
  ShutdownSignal* s = g_instance;
  if (s == nullptr) return;
  const int saved = errno;
  s->signal_.store(signo);
  s->flag_.store(true, std::memory_order_release);
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(s->pipe_write_, &byte, 1);
  errno = saved;
}

void ShutdownSignal::request() {
  flag_.store(true, std::memory_order_release);
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(pipe_write_, &byte, 1);
}

bool ShutdownSignal::wait_for(std::chrono::milliseconds timeout) const {
  if (requested()) return true;
  pollfd pfd{pipe_read_, POLLIN, 0};
  // The pipe is never drained, so once written every later wait returns at once.
  const int ms = timeout.count() > 0x7fffffff ? 0x7fffffff : static_cast<int>(timeout.count());
  (void)::poll(&pfd, 1, ms);
  return requested();
}

}  // namespace orcamesh::mesh
