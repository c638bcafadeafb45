# orcamesh::test_peer: what the services' DDS tests share (only with ORCAMESH_BUILD_TESTS): the
# service under test as a child process and its counters line, a DDS domain of the test (flock,
# as tests/lib/dds_domain.sh), hostile stamps and images, the genuine samples of a drone's peers,
# the samples a peer received by their stamps.
if(ORCAMESH_BUILD_TESTS)
  orcamesh_library(test_peer SOURCES src/service_process.cpp src/dds_domain.cpp src/hostile.cpp
    DEPS orcamesh::mesh orcamesh::node PRIVATE_DEPS orcamesh::vision orcamesh::wire)
endif()
