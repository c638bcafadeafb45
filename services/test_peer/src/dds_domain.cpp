#include "orcamesh/test_peer/dds_domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace orcamesh::test_peer {

DomainLock::DomainLock(int first, int last) {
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
  throw std::runtime_error("DomainLock: no free DDS domain in " + std::to_string(first) + ".." + std::to_string(last) +
                           " (locks /tmp/orcamesh-dds-domain-*.lock)");
}

DomainLock::~DomainLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace orcamesh::test_peer
