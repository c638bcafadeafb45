# orcamesh_avoidance: one drone's ORCA avoidance on the mesh (a shell over node::AvoidanceNode).
# The target is avoidance_service (orcamesh_avoidance is the core library's target name).
add_executable(avoidance_service avoidance_main.cpp src/avoidance_loop.cpp)
set_target_properties(avoidance_service PROPERTIES OUTPUT_NAME orcamesh_avoidance)
target_include_directories(avoidance_service PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(avoidance_service PRIVATE orcamesh::node orcamesh::drone orcamesh::wire orcamesh::mesh CLI11::CLI11
                                                spdlog::spdlog)
orcamesh_warnings(avoidance_service)
install(TARGETS avoidance_service RUNTIME DESTINATION bin)

orcamesh_test(avoidance_dds_test
  SOURCES test/avoidance_dds_test.cpp
  DEPS orcamesh::test_peer
  LABELS mesh
  # The service under test runs without DDS Security, like the test's own participants
  # (security: security_dds_test, and every flight).
  ENVIRONMENT ORCAMESH_INSECURE=1
  TIMEOUT 120)
if(TARGET avoidance_dds_test)
  add_dependencies(avoidance_dds_test avoidance_service)
  target_compile_definitions(avoidance_dds_test PRIVATE
    ORCAMESH_AVOIDANCE_EXE="$<TARGET_FILE:avoidance_service>"
    ORCAMESH_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml"
    ORCAMESH_QOS_FILE="${PROJECT_SOURCE_DIR}/deploy/qos/orcamesh_qos.xml")
endif()
