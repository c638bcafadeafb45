if(ORCAMESH_SANITIZE)
  # The sanitized build's whole flight: the head-on through every service, each built with
  # ASan/UBSan, checked as the Release flight is, and that no process ended badly or reported
  # (head_on_test.sh, tests/lib/leftovers.sh). With DDS Security, and every process time-shared
  # (ORCAMESH_RT_PRIORITY=0, the simulator's too): under the sanitizers' 2-3x slowdown the
  # SCHED_FIFO control path took the CPU that the time-shared world participants (logger, pilots)
  # needed for their handshakes, and Fast DDS 2.9.1 left those pairs without key material for
  # good ("Cannot find remote reader ... encode_writer_submessage"; the logger recorded nothing):
  # secured with real-time priorities it failed 5 of 5, time-shared it passed 6 of 6
  # (deploy/security/README.md). What this test is for, memory errors and undefined behaviour
  # across the whole system, does not depend on the schedule.
  add_test(NAME pipeline.sanitized_two_drones_head_on_every_service_under_asan_ubsan_no_report_no_collision
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/head_on_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(pipeline.sanitized_two_drones_head_on_every_service_under_asan_ubsan_no_report_no_collision
                       PROPERTIES LABELS "mesh;sanitized" TIMEOUT 150 RUN_SERIAL TRUE
                       ENVIRONMENT "ORCAMESH_RT_PRIORITY=0;ORCAMESH_SIM_RT_PRIORITY=0;ORCAMESH_SIM_NICE=0")
  return()
endif()

# One drone pair's whole control path on this host: every service a separate process, started
# from deploy/compose/{world,drone}.yaml through orcamesh_launch by deploy/run-mesh.sh.
# Serial: the flight loads both cores and runs in real time.
add_executable(control_path_latency control_path_latency.cpp)
target_link_libraries(control_path_latency PRIVATE orcamesh::mesh orcamesh::observe CLI11::CLI11)
orcamesh_warnings(control_path_latency)
# When the machine itself stops (a real-time thread's late wake-ups), for the benchmarks.
add_executable(machine_stall_probe machine_stall_probe.cpp)
target_link_libraries(machine_stall_probe PRIVATE CLI11::CLI11 Threads::Threads)
orcamesh_warnings(machine_stall_probe)

add_test(NAME pipeline.two_drones_head_on_pass_without_collision_resume_pilot_velocity_topics_isolated
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/head_on_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(pipeline.two_drones_head_on_pass_without_collision_resume_pilot_velocity_topics_isolated
                     PROPERTIES LABELS "mesh" TIMEOUT 90 RUN_SERIAL TRUE)

# A small experiment batch through the mesh (deploy/run-experiment-mesh.sh, 2 trials of
# ci_head_on_small, ~25 s each in real time) scored by orcamesh_experiments --from-logs beside
# the same trials in process. Label "mesh" and "experiments" (not core): it needs the services.
add_test(NAME pipeline.experiment_batch_through_mesh_scores_every_trial_no_collision_table_sums_beside_in_process
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiment_mesh_test.sh ${CMAKE_BINARY_DIR} 2)
set_tests_properties(pipeline.experiment_batch_through_mesh_scores_every_trial_no_collision_table_sums_beside_in_process
                     PROPERTIES LABELS "mesh;experiments" TIMEOUT 240 RUN_SERIAL TRUE)

# A camera rig through the mesh: drone2 flies 2 m to drone1's left, where drone1's forward camera
# never sees it; its left camera does, and drone1's estimator and avoidance get drone2's estimate
# (side_camera_test.sh; 8 s of flight, counts and estimates only).
add_test(NAME pipeline.side_camera_sees_the_drone_the_forward_camera_cannot_and_the_avoidance_gets_its_estimate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/side_camera_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(pipeline.side_camera_sees_the_drone_the_forward_camera_cannot_and_the_avoidance_gets_its_estimate
                     PROPERTIES LABELS "mesh" TIMEOUT 90 RUN_SERIAL TRUE)
