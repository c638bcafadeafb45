# Multi-host tests: every host a network namespace on a private bridge, every service started
# from deploy/compose/*.yaml through orcamesh_launch. Root needed; skipped (exit 77, reason
# printed) where namespaces cannot be made. Serial: they load both cores.
function(orcamesh_multihost_test name script timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${CMAKE_BINARY_DIR} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "multihost" TIMEOUT ${timeout} RUN_SERIAL TRUE
                                          SKIP_RETURN_CODE 77)
endfunction()

orcamesh_multihost_test(multihost.world_host_streams_reach_another_host_at_nominal_rates_without_multicast
                        world_over_bridge_test.sh 150)

# Whole flights (need every service of the world and of the drones).
orcamesh_multihost_test(multihost.two_drones_head_on_no_collision_isolated_topics_at_nominal_rates
                        flight_test.sh 180 head_on)
orcamesh_multihost_test(multihost.four_drones_crossing_no_collision_isolated_topics_at_nominal_rates
                        flight_test.sh 180 crossing_4)
orcamesh_multihost_test(multihost.four_drones_crossing_with_states_on_frames_commands_at_30_hz_no_collision
                        flight_test.sh 180 crossing_4_frames)
orcamesh_multihost_test(multihost.estimator_killed_mid_flight_failsafe_holds_restart_brings_it_back
                        flight_test.sh 180 kill_estimator)
orcamesh_multihost_test(multihost.ten_percent_loss_on_one_host_link_still_no_collision
                        flight_test.sh 180 loss)
