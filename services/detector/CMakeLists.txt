# orcamesh_detector: one drone's AprilTag detector (thin shell over orcamesh::vision).
add_executable(orcamesh_detector detector_main.cpp)
target_link_libraries(orcamesh_detector PRIVATE orcamesh::vision orcamesh::mesh CLI11::CLI11 opencv_imgproc)
orcamesh_warnings(orcamesh_detector)
install(TARGETS orcamesh_detector RUNTIME DESTINATION bin)
