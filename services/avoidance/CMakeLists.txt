# orcamesh_avoidance: one drone's ORCA avoidance on the mesh (a shell over node::AvoidanceNode).
# The target is avoidance_service (orcamesh_avoidance is the core library's target name).
add_executable(avoidance_service avoidance_main.cpp src/avoidance_loop.cpp)
set_target_properties(avoidance_service PROPERTIES OUTPUT_NAME orcamesh_avoidance)
target_include_directories(avoidance_service PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(avoidance_service PRIVATE orcamesh::node orcamesh::drone orcamesh::wire orcamesh::mesh CLI11::CLI11
                                                spdlog::spdlog)
orcamesh_warnings(avoidance_service)
install(TARGETS avoidance_service RUNTIME DESTINATION bin)

orcamesh_service_dds_test(avoidance_dds_test SOURCE test/avoidance_dds_test.cpp SERVICE avoidance_service
  SCENARIO ${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml)
