#pragma once
// A DDS domain of one test process, as tests/lib/dds_domain.sh takes one for a shell test: the
// first domain of a range whose lock file (/tmp/orcamesh-dds-domain-D.lock, flock) is free,
// held while the object lives. Tests that run side by side (ctest -j2, another build folder)
// never share a domain, nor, through it, their shared-memory segments. Who uses which range:
// tests/lib/dds_domain.sh.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <deque>
#include <stdexcept>
#include <string>

namespace orcamesh::testing {

/// The range the services' gtest DDS tests share (test_peer::TestBed).
inline constexpr int kServiceTestFirstDomain = 20;
inline constexpr int kServiceTestLastDomain = 59;
/// The range the mesh library's own DDS tests share.
inline constexpr int kMeshTestFirstDomain = 100;
inline constexpr int kMeshTestLastDomain = 179;

class DomainLock {
 public:
  /// Throws std::runtime_error when every domain of [first, last] is held.
  DomainLock(int first = kServiceTestFirstDomain, int last = kServiceTestLastDomain) {
    for (int d = first; d <= last; ++d) {
      const std::string path = "/tmp/orcamesh-dds-domain-" + std::to_string(d) + ".lock";
      int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0644);
      if (fd < 0) fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);  // another user's file
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        id_ = d;
        fd_ = fd;
        return;
      }
      ::close(fd);
    }
    throw std::runtime_error("DomainLock: no free DDS domain in " + std::to_string(first) + ".." +
                             std::to_string(last) + " (locks /tmp/orcamesh-dds-domain-*.lock)");
  }
  ~DomainLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the flock
  }
  DomainLock(const DomainLock&) = delete;
  DomainLock& operator=(const DomainLock&) = delete;
  int id() const { return id_; }

 private:
  int id_ = -1;
  int fd_ = -1;
};

/// One more domain of [first, last], held until the process ends (a gtest case is a process of
/// its own under gtest_discover_tests).
inline int hold_domain_for_the_process(int first = kMeshTestFirstDomain, int last = kMeshTestLastDomain) {
  static std::deque<DomainLock> held;
  return held.emplace_back(first, last).id();
}

}  // namespace orcamesh::testing
