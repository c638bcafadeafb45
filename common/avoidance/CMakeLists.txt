orcamesh_library(avoidance SOURCES src/avoidance.cpp src/keep_right.cpp src/gaze.cpp DEPS orcamesh::orca orcamesh::geometry Eigen3::Eigen)
orcamesh_test(avoidance_test SOURCES test/avoidance_test.cpp test/keep_right_test.cpp test/gaze_test.cpp DEPS orcamesh::avoidance LABELS core)
