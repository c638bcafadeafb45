orcamesh_library(avoidance SOURCES src/avoidance.cpp DEPS orcamesh::orca orcamesh::geometry Eigen3::Eigen)
orcamesh_test(avoidance_test SOURCES test/avoidance_test.cpp DEPS orcamesh::avoidance LABELS core)
