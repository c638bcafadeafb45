# orcamesh::testing: header-only helpers every orcamesh_test links (scratch_dir.hpp, dds_domain.hpp).
add_library(orcamesh_testing INTERFACE)
add_library(orcamesh::testing ALIAS orcamesh_testing)
target_include_directories(orcamesh_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
