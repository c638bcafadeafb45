# orcamesh::monitor_mesh: what the monitor reads and how its modes run (monitor::Monitor,
# run_once, run_live), over orcamesh::observe_report.
orcamesh_library(monitor_mesh SOURCES src/monitor.cpp DEPS orcamesh::mesh orcamesh::observe_report)

# orcamesh_monitor: the mesh's topic tool (a shell over monitor::Monitor).
add_executable(orcamesh_monitor monitor.cpp)
target_link_libraries(orcamesh_monitor PRIVATE orcamesh::monitor_mesh orcamesh::mesh CLI11::CLI11 spdlog::spdlog)
orcamesh_warnings(orcamesh_monitor)
install(TARGETS orcamesh_monitor RUNTIME DESTINATION bin)

if(ORCAMESH_BUILD_TESTS)
  # One service against test peers, without DDS Security (ORCAMESH_INSECURE=1, as the peers):
  # security is what security_dds_test and every flight (pipeline, multihost) check.
  # The isolation check and the counting over real DDS on loopback, against real processes.
  add_executable(monitor_test_peer test/monitor_test_peer.cpp)
  target_link_libraries(monitor_test_peer PRIVATE orcamesh::mesh CLI11::CLI11)
  orcamesh_warnings(monitor_test_peer)
  add_test(NAME monitor.isolation_check_names_a_cross_drone_pair_rates_hold_an_unmatched_reader_is_named
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/monitor_dds_test.sh
                   $<TARGET_FILE:orcamesh_monitor> $<TARGET_FILE:monitor_test_peer>)
  set_tests_properties(monitor.isolation_check_names_a_cross_drone_pair_rates_hold_an_unmatched_reader_is_named
                       PROPERTIES LABELS "mesh" TIMEOUT 120 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
  add_test(NAME mesh.a_peer_silent_past_its_lease_is_dropped_with_a_warning_that_names_it
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/lease_drop_test.sh $<TARGET_FILE:monitor_test_peer>)
  set_tests_properties(mesh.a_peer_silent_past_its_lease_is_dropped_with_a_warning_that_names_it
                       PROPERTIES LABELS "mesh" TIMEOUT 90 ENVIRONMENT "ORCAMESH_INSECURE=1")
endif()
