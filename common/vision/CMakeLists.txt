orcamesh_library(vision
  SOURCES src/camera.cpp src/tag_detector.cpp src/tag_render.cpp src/frame_source.cpp src/frame_memory.cpp
  DEPS Eigen3::Eigen opencv_core
  PRIVATE_DEPS apriltag::apriltag opencv_imgproc opencv_videoio opencv_calib3d)
orcamesh_test(vision_test SOURCES test/camera_test.cpp test/tag_detector_test.cpp
  test/frame_source_test.cpp test/frame_memory_test.cpp
  DEPS orcamesh::vision opencv_imgproc opencv_videoio LABELS core)
orcamesh_benchmark(vision_bench SOURCES bench/tag_detector_bench.cpp DEPS orcamesh::vision apriltag::apriltag)
# The same comparison on the simulator's rendered frames (common/world).
if(TARGET orcamesh::world)
  # Region-of-interest tracking, on synthetic and on the simulator's rendered frames.
  orcamesh_test(vision_tracking_test SOURCES test/tag_tracking_test.cpp
    DEPS orcamesh::vision orcamesh::world apriltag::apriltag LABELS core)
  orcamesh_benchmark(vision_sim_bench SOURCES bench/sim_frames_bench.cpp
    DEPS orcamesh::vision orcamesh::world apriltag::apriltag)
endif()
