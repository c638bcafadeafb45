orcamesh_library(estimation SOURCES src/relative_estimator.cpp
  DEPS orcamesh::geometry orcamesh::vision Eigen3::Eigen)
orcamesh_test(estimation_test SOURCES test/relative_estimator_test.cpp test/rig_estimator_test.cpp
  test/tag_normal_estimator_test.cpp
  DEPS orcamesh::estimation LABELS core)
