# orcamesh_detector: one drone's AprilTag detector (thin shell over orcamesh::vision).
add_executable(orcamesh_detector detector_main.cpp)
target_link_libraries(orcamesh_detector PRIVATE orcamesh::vision orcamesh::mesh CLI11::CLI11 opencv_imgproc)
orcamesh_warnings(orcamesh_detector)
install(TARGETS orcamesh_detector RUNTIME DESTINATION bin)

if(ORCAMESH_BUILD_BENCHMARKS)
  # Service-path per-frame time vs bare AprilTag (run with bench/run_service_bench.sh).
  add_executable(detector_service_bench bench/detector_service_bench.cpp)
  target_link_libraries(detector_service_bench PRIVATE orcamesh::mesh CLI11::CLI11 apriltag::apriltag)
  orcamesh_warnings(detector_service_bench)
endif()
