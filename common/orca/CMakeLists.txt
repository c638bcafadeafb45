orcamesh_library(orca
  SOURCES src/orca.cpp src/neighbors.cpp src/simulation.cpp src/conformance.cpp
  DEPS orcamesh::geometry Eigen3::Eigen)

# Tools: built with everything else; deploy/run-main.sh runs build/common/orca/orca_sphere.
foreach(tool orca_conformance orca_sphere)
  add_executable(${tool} tools/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE orcamesh::orca CLI11::CLI11)
  orcamesh_warnings(${tool})
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  orcamesh_offline_tool(${tool})
endforeach()

orcamesh_test(orca_test
  SOURCES test/orca_test.cpp test/neighbors_test.cpp test/conformance_test.cpp test/lp_optimality_test.cpp
  DEPS orcamesh::orca LABELS core
  OPTIMIZED)  # exact reference optima and brute-force neighbours: 2.7 s at -O1, 38 s at -O0 under ASan
if(TARGET orca_test)
  target_compile_definitions(orca_test PRIVATE
    ORCA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
endif()

orcamesh_benchmark(orca_bench SOURCES bench/orca_bench.cpp DEPS orcamesh::orca)
