# orcamesh_pilot: one drone's operator on the mesh (a shell over world::PilotNode; gamepad pilots too).
add_executable(orcamesh_pilot pilot_main.cpp)
target_link_libraries(orcamesh_pilot PRIVATE orcamesh::world orcamesh::wire_world orcamesh::node orcamesh::mesh CLI11::CLI11
                                             spdlog::spdlog)
if(TARGET orcamesh_gamepad)
  target_link_libraries(orcamesh_pilot PRIVATE orcamesh::gamepad)
  target_compile_definitions(orcamesh_pilot PRIVATE ORCAMESH_HAVE_GAMEPAD=1)
endif()
orcamesh_warnings(orcamesh_pilot)
install(TARGETS orcamesh_pilot RUNTIME DESTINATION bin)

if(ORCAMESH_BUILD_TESTS)
  # One service against test peers, without DDS Security (ORCAMESH_INSECURE=1, as the peers):
  # security is what security_dds_test and every flight (pipeline, multihost) check.
  # The pilots' stamps on the world's (mocap) clock, with the sim at half real time.
  add_executable(pilot_clock_peer test/pilot_clock_peer.cpp)
  target_link_libraries(pilot_clock_peer PRIVATE orcamesh::mesh CLI11::CLI11)
  orcamesh_warnings(pilot_clock_peer)
  add_test(NAME pilot.stationary_and_scripted_pilots_stamp_on_the_mocap_clock_with_the_sim_at_half_real_time
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/pilot_clock_dds_test.sh
                   $<TARGET_FILE:orcamesh_sim> $<TARGET_FILE:orcamesh_pilot> $<TARGET_FILE:pilot_clock_peer>
                   ${PROJECT_SOURCE_DIR}/deploy/scenarios/noncooperative.yaml)
  set_tests_properties(pilot.stationary_and_scripted_pilots_stamp_on_the_mocap_clock_with_the_sim_at_half_real_time
                       PROPERTIES LABELS "mesh" TIMEOUT 60 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
endif()

# The pilot against a peer that plays the world's motion capture, hostile stamps included.
orcamesh_service_dds_test(pilot_hostile_dds_test SOURCE test/pilot_hostile_dds_test.cpp SERVICE orcamesh_pilot
  SCENARIO ${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml)
