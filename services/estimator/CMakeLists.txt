# orcamesh_estimator: one drone's relative-state estimator (a shell over node::EstimatorNode;
# parameters from the plain scenario file through orcamesh::drone's load_drone_setup).
add_executable(orcamesh_estimator estimator_main.cpp src/estimator_loop.cpp)
target_include_directories(orcamesh_estimator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(orcamesh_estimator PRIVATE orcamesh::node orcamesh::drone orcamesh::wire orcamesh::mesh spdlog::spdlog
                                                 CLI11::CLI11)
orcamesh_warnings(orcamesh_estimator)
install(TARGETS orcamesh_estimator RUNTIME DESTINATION bin)

if(ORCAMESH_BUILD_TESTS AND TARGET orcamesh_sim AND TARGET orcamesh_detector)
  # Detector and estimator over real DDS on loopback, fed by the real simulator.
  add_test(NAME estimator.detector_and_estimator_track_a_hovering_drone_over_dds_and_react_to_odometry_loss
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/control_path_dds_test.sh
                   $<TARGET_FILE:orcamesh_sim> $<TARGET_FILE:orcamesh_detector> $<TARGET_FILE:orcamesh_estimator>
                   ${CMAKE_CURRENT_SOURCE_DIR}/test/hover_pair.yaml)
  set_tests_properties(estimator.detector_and_estimator_track_a_hovering_drone_over_dds_and_react_to_odometry_loss
                       PROPERTIES LABELS "mesh" TIMEOUT 90 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
endif()

if(ORCAMESH_BUILD_TESTS)
  # One service against test peers, without DDS Security (ORCAMESH_INSECURE=1, as the peers):
  # security is what security_dds_test and every flight (pipeline, multihost) check.
  # Reactions to lost odometry and lost detections, against a peer over real DDS on loopback.
  add_executable(estimator_test_peer test/estimator_test_peer.cpp)
  target_link_libraries(estimator_test_peer PRIVATE orcamesh::test_peer CLI11::CLI11)
  orcamesh_warnings(estimator_test_peer)
  add_test(NAME estimator.withholds_states_without_odometry_and_coasts_then_drops_without_detections
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/estimator_reactions_dds_test.sh
                   $<TARGET_FILE:orcamesh_estimator> $<TARGET_FILE:estimator_test_peer>
                   ${CMAKE_CURRENT_SOURCE_DIR}/test/hover_pair.yaml)
  set_tests_properties(estimator.withholds_states_without_odometry_and_coasts_then_drops_without_detections
                       PROPERTIES LABELS "mesh" TIMEOUT 60 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
  add_test(NAME estimator.states_on_frames_publishes_per_frame_and_on_odometry_while_frames_are_missing
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/estimator_reactions_dds_test.sh
                   $<TARGET_FILE:orcamesh_estimator> $<TARGET_FILE:estimator_test_peer>
                   ${CMAKE_CURRENT_SOURCE_DIR}/test/hover_pair.yaml frames)
  set_tests_properties(estimator.states_on_frames_publishes_per_frame_and_on_odometry_while_frames_are_missing
                       PROPERTIES LABELS "mesh" TIMEOUT 60 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
endif()

# The service against a peer that plays its detector, flight controller and avoidance, hostile
# stamps included.
orcamesh_service_dds_test(estimator_dds_test SOURCE test/estimator_dds_test.cpp SERVICE orcamesh_estimator
  SCENARIO ${PROJECT_SOURCE_DIR}/services/estimator/test/hover_pair.yaml)
