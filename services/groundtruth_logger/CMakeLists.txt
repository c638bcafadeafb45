# orcamesh::logger_recording: what the logger records (recording.hpp, DDS-free) and its readers
# (recorder.hpp), on orcamesh::scoring_db's LogWriter.
# Its ROS 2 bag (bag_topics.hpp) and the database back from the bag (bag_replay.hpp) too.
orcamesh_library(logger_recording
  SOURCES src/recording.cpp src/rows.cpp src/recorder.cpp src/bag_topics.cpp src/bag_replay.cpp
  DEPS orcamesh::scoring_db orcamesh::mesh orcamesh::bag
  PRIVATE_DEPS orcamesh::world_scenario orcamesh::node orcamesh::msg_definitions)
orcamesh_test(logger_recording_test SOURCES test/recording_test.cpp DEPS orcamesh::logger_recording orcamesh::node
              LABELS scoring)
# Its ROS 2 bag without DDS: samples into a bag and back give the database the live logger writes.
orcamesh_test(logger_bag_replay_test SOURCES test/bag_replay_test.cpp DEPS orcamesh::logger_recording SQLite::SQLite3
              LABELS scoring)
if(TARGET logger_recording_test)
  target_compile_definitions(logger_recording_test PRIVATE
    ORCAMESH_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml"
    ORCAMESH_RIG_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/test/rig.yaml")
endif()

# orcamesh_groundtruth_logger: records a mesh run into one SQLite database (a shell over
# groundtruth_logger::Recorder). Observer only: it writes no topic.
add_executable(groundtruth_logger groundtruth_logger_main.cpp)
set_target_properties(groundtruth_logger PROPERTIES OUTPUT_NAME orcamesh_groundtruth_logger)
target_link_libraries(groundtruth_logger PRIVATE orcamesh::logger_recording orcamesh::mesh CLI11::CLI11 spdlog::spdlog)
orcamesh_warnings(groundtruth_logger)
install(TARGETS groundtruth_logger RUNTIME DESTINATION bin)

# orcamesh_bag_to_log: the logger's database from its ROS 2 bag (then orcamesh_score_log).
# Not an offline tool: every flight test, the sanitized one included, replays its bag with it.
add_executable(orcamesh_bag_to_log tools/orcamesh_bag_to_log.cpp)
target_link_libraries(orcamesh_bag_to_log PRIVATE orcamesh::logger_recording CLI11::CLI11)
orcamesh_warnings(orcamesh_bag_to_log)
install(TARGETS orcamesh_bag_to_log RUNTIME DESTINATION bin)

if(ORCAMESH_BUILD_TESTS AND TARGET orcamesh_sim AND TARGET orcamesh_pilot)
  add_test(NAME groundtruth_logger.records_mocap_and_preferred_velocity_over_dds_drops_nothing_refuses_overwrite_restarts_into_a_new_file
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/logger_dds_test.sh
                   $<TARGET_FILE:groundtruth_logger> $<TARGET_FILE:orcamesh_sim> $<TARGET_FILE:orcamesh_pilot>
                   $<TARGET_FILE:orcamesh_score_log> ${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml)
  set_tests_properties(groundtruth_logger.records_mocap_and_preferred_velocity_over_dds_drops_nothing_refuses_overwrite_restarts_into_a_new_file
                       PROPERTIES LABELS "mesh" TIMEOUT 60 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
endif()

# The logger against a peer that plays the world and drone1's services, hostile samples included.
orcamesh_service_dds_test(logger_hostile_dds_test SOURCE test/logger_hostile_dds_test.cpp SERVICE groundtruth_logger
  SCENARIO ${PROJECT_SOURCE_DIR}/services/estimator/test/hover_pair.yaml DEPS SQLite::SQLite3)

# The logger with a camera rig (test/rig.yaml) against a peer that plays drone1's three cameras:
# every camera's topics in the bag under their own names, camera 0's type and QoS; replayed.
orcamesh_service_dds_test(logger_rig_dds_test SOURCE test/logger_rig_dds_test.cpp SERVICE groundtruth_logger
  SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/test/rig.yaml DEPS orcamesh::logger_recording)
