orcamesh_library(geometry SOURCES src/geometry.cpp DEPS Eigen3::Eigen)
orcamesh_test(geometry_test SOURCES test/geometry_test.cpp DEPS orcamesh::geometry LABELS core)
