# orcamesh::sim_mesh: the world on the mesh (sim::MeshWorld: endpoints, physics and sensor
# threads), over orcamesh::world's World, Pacer and SimReport.
orcamesh_library(sim_mesh SOURCES src/mesh_world.cpp
  DEPS orcamesh::world orcamesh::mesh PRIVATE_DEPS orcamesh::wire_world spdlog::spdlog)

# orcamesh::sim_start_gate: the world waits for the participants a flight needs (start_gate.hpp).
orcamesh_library(sim_start_gate SOURCES src/start_gate.cpp
  DEPS orcamesh::world_scenario orcamesh::mesh PRIVATE_DEPS spdlog::spdlog)
orcamesh_test(start_gate_test SOURCES test/start_gate_test.cpp DEPS orcamesh::sim_start_gate LABELS mesh)

# orcamesh_sim: the simulated world on the mesh (a shell over sim::MeshWorld).
add_executable(orcamesh_sim sim_main.cpp)
target_link_libraries(orcamesh_sim PRIVATE orcamesh::sim_mesh orcamesh::sim_start_gate orcamesh::world orcamesh::vision orcamesh::mesh
                                           CLI11::CLI11 spdlog::spdlog)
orcamesh_warnings(orcamesh_sim)
install(TARGETS orcamesh_sim RUNTIME DESTINATION bin)

if(ORCAMESH_BUILD_TESTS)
  # One service against test peers, without DDS Security (ORCAMESH_INSECURE=1, as the peers):
  # security is what security_dds_test and every flight (pipeline, multihost) check.
  # The sim against a drone-side peer over real DDS on loopback.
  add_executable(sim_test_peer test/sim_test_peer.cpp)
  target_link_libraries(sim_test_peer PRIVATE orcamesh::mesh CLI11::CLI11)
  orcamesh_warnings(sim_test_peer)
  add_test(NAME sim.peer_gets_images_odometry_mocap_at_their_rates_commands_move_the_drone_pilot_publishes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sim_dds_test.sh
                   $<TARGET_FILE:orcamesh_sim> $<TARGET_FILE:sim_test_peer>
                   ${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml $<TARGET_FILE:orcamesh_pilot>)
  set_tests_properties(sim.peer_gets_images_odometry_mocap_at_their_rates_commands_move_the_drone_pilot_publishes
                       PROPERTIES LABELS "mesh" TIMEOUT 60 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
  # Regression: the sim ends by itself every time while commands flood in (teardown hang).
  add_executable(sim_flood_peer test/sim_flood_peer.cpp)
  target_link_libraries(sim_flood_peer PRIVATE orcamesh::mesh CLI11::CLI11)
  orcamesh_warnings(sim_flood_peer)
  add_test(NAME sim.ends_by_itself_with_final_line_in_every_run_while_commands_flood_in
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sim_teardown_test.sh
                   $<TARGET_FILE:orcamesh_sim> $<TARGET_FILE:sim_flood_peer>
                   ${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml 12)
  set_tests_properties(sim.ends_by_itself_with_final_line_in_every_run_while_commands_flood_in
                       PROPERTIES LABELS "mesh" TIMEOUT 400 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
endif()

# The sim against a peer that plays drone1's avoidance, hostile commands included.
orcamesh_service_dds_test(sim_hostile_dds_test SOURCE test/sim_hostile_dds_test.cpp SERVICE orcamesh_sim
  SCENARIO ${PROJECT_SOURCE_DIR}/services/estimator/test/hover_pair.yaml)
