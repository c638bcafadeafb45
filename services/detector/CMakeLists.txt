# orcamesh_detector: one drone's AprilTag detector (a shell over node::DetectorNode; parameters
# from the plain scenario file through orcamesh::drone's load_drone_setup).
add_executable(orcamesh_detector detector_main.cpp src/detector_loop.cpp)
target_include_directories(orcamesh_detector PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(orcamesh_detector PRIVATE orcamesh::node orcamesh::drone orcamesh::wire orcamesh::mesh CLI11::CLI11 spdlog::spdlog
                                                opencv_imgproc)
orcamesh_warnings(orcamesh_detector)
install(TARGETS orcamesh_detector RUNTIME DESTINATION bin)

if(ORCAMESH_BUILD_BENCHMARKS)
  # Service-path per-frame time vs bare AprilTag (run with bench/run_service_bench.sh).
  add_executable(detector_service_bench bench/detector_service_bench.cpp)
  target_link_libraries(detector_service_bench PRIVATE orcamesh::mesh CLI11::CLI11 apriltag::apriltag)
  orcamesh_warnings(detector_service_bench)
endif()

if(ORCAMESH_BUILD_TESTS)
  # One service against test peers, without DDS Security (ORCAMESH_INSECURE=1, as the peers):
  # security is what security_dds_test and every flight (pipeline, multihost) check.
  # The VideoCapture path: a generated video file instead of the camera topic.
  add_executable(detector_make_test_video test/make_test_video.cpp)
  target_link_libraries(detector_make_test_video PRIVATE orcamesh::vision opencv_imgproc opencv_videoio)
  orcamesh_warnings(detector_make_test_video)
  add_test(NAME detector.file_source_publishes_every_frame_also_empty_ones_and_finds_the_tags
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/detector_file_source_test.sh
                   $<TARGET_FILE:orcamesh_detector> $<TARGET_FILE:detector_make_test_video>
                   ${CMAKE_CURRENT_SOURCE_DIR}/test/file_source.yaml)
  set_tests_properties(detector.file_source_publishes_every_frame_also_empty_ones_and_finds_the_tags
                       PROPERTIES LABELS "mesh" TIMEOUT 60 RUN_SERIAL TRUE ENVIRONMENT "ORCAMESH_INSECURE=1")
endif()

# The service against a peer that plays its camera, hostile images and stamps included.
orcamesh_service_dds_test(detector_dds_test SOURCE test/detector_dds_test.cpp SERVICE orcamesh_detector
  SCENARIO ${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml)

# With a camera rig: a node per camera, each camera's own topic, frames naming their camera.
orcamesh_service_dds_test(detector_rig_dds_test SOURCE test/detector_rig_dds_test.cpp SERVICE orcamesh_detector
  SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/test/rig.yaml)
