orcamesh_library(estimation SOURCES src/relative_estimator.cpp src/params_yaml.cpp
  DEPS orcamesh::geometry orcamesh::vision orcamesh::config Eigen3::Eigen)
orcamesh_test(estimation_test SOURCES test/relative_estimator_test.cpp test/params_yaml_test.cpp
  DEPS orcamesh::estimation LABELS core)
