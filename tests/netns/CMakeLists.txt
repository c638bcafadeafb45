# Network-namespace test hosts (netns.sh) and orcamesh_launch --netns. Skipped (ctest SKIP,
# exit 77, reason printed) where namespaces cannot be made, e.g. without root.
add_test(NAME netns.hosts_on_a_private_bridge_reach_each_other_lose_packets_on_request_and_leave_nothing
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_selftest.sh $<TARGET_FILE:orcamesh_launch>)
set_tests_properties(netns.hosts_on_a_private_bridge_reach_each_other_lose_packets_on_request_and_leave_nothing
                     PROPERTIES LABELS "netns" TIMEOUT 90 SKIP_RETURN_CODE 77)
