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
