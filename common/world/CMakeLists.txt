# The scenario description alone: the Scenario (world, drones, pilots) with its file reader and
# writer, and the camera / tag-cube geometry (camera_geometry.hpp). No renderer, no dynamics, no
# OpenCV or AprilTag: what the on-board setup (common/drone) reads.
orcamesh_library(world_scenario
  SOURCES src/scenario.cpp src/camera_geometry.cpp src/rig.cpp src/yaw.cpp
  DEPS orcamesh::geometry orcamesh::config Eigen3::Eigen)

# The simulated world: quadrotor dynamics, cameras with real AprilTags, odometry, motion
# capture, collisions and pilots, on the scenario description. No DDS.
orcamesh_library(world
  SOURCES src/renderer.cpp src/world.cpp src/pilot.cpp src/pilot_node.cpp src/pacing.cpp src/sim_run.cpp
  DEPS orcamesh::world_scenario orcamesh::geometry orcamesh::config Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_imgproc apriltag::apriltag)

orcamesh_test(world_test
  SOURCES test/dynamics_test.cpp test/actuation_test.cpp test/render_test.cpp test/world_test.cpp test/scenario_test.cpp test/rig_test.cpp
          test/pilot_test.cpp test/pilot_node_test.cpp test/pacing_test.cpp test/sim_run_test.cpp
  DEPS orcamesh::world apriltag::apriltag opencv_imgproc
  LABELS core)
target_compile_definitions(world_test PRIVATE
  ORCAMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

orcamesh_benchmark(world_bench SOURCES bench/world_bench.cpp DEPS orcamesh::world apriltag::apriltag)

add_executable(world_snapshot tools/world_snapshot.cpp)
target_link_libraries(world_snapshot PRIVATE orcamesh::world CLI11::CLI11 opencv_imgcodecs)
orcamesh_warnings(world_snapshot)
orcamesh_offline_tool(world_snapshot)

# The gamepad pilot: the only SDL2 user, kept out of the world core.
if(TARGET SDL2::SDL2)
  add_subdirectory(gamepad)
endif()
