#pragma once
// A DDS domain of one test process, as tests/lib/dds_domain.sh takes one for a shell test: the
// first domain of a range whose lock file (/tmp/orcamesh-dds-domain-D.lock, flock) is free,
// held while the object lives. Tests that run side by side (ctest -j2, another build folder)
// never share a domain, nor, through it, their shared-memory segments.

namespace orcamesh::test_peer {

/// The range the services' gtest DDS tests share (who uses the others: tests/lib/dds_domain.sh).
inline constexpr int kServiceTestFirstDomain = 20;
inline constexpr int kServiceTestLastDomain = 59;

class DomainLock {
 public:
  /// Throws std::runtime_error when every domain of [first, last] is held.
  DomainLock(int first = kServiceTestFirstDomain, int last = kServiceTestLastDomain);
  ~DomainLock();
  DomainLock(const DomainLock&) = delete;
  DomainLock& operator=(const DomainLock&) = delete;
  int id() const { return id_; }

 private:
  int id_ = -1;
  int fd_ = -1;
};

}  // namespace orcamesh::test_peer
