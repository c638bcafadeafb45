orcamesh_library(config SOURCES src/config.cpp DEPS yaml-cpp)
orcamesh_test(config_test SOURCES test/config_test.cpp DEPS orcamesh::config LABELS core)
