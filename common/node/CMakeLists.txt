# The DDS-free node of each on-board service (detector, estimator, avoidance): every decision
# about time, run by the services' shells and by the in-process trial runner alike.
orcamesh_library(node
  SOURCES src/timing.cpp src/detector_node.cpp src/estimator_node.cpp src/avoidance_node.cpp src/counters.cpp src/relative_states.cpp
  DEPS orcamesh::vision orcamesh::estimation orcamesh::avoidance)

orcamesh_test(node_test
  SOURCES test/timing_test.cpp test/detector_node_test.cpp test/estimator_node_test.cpp test/avoidance_node_test.cpp test/counters_test.cpp
  DEPS orcamesh::node LABELS core)
