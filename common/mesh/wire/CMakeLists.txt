# Wire conversions: each message of idl/ and the core value it carries, encode and decode side
# by side (see include/orcamesh/wire/wire.hpp). No Fast DDS participant code: only the generated
# types (orcamesh::msgs) and the cores. Two targets, so that a drone service never links the
# simulated world:
#   orcamesh::wire        time stamps, bounds, image, camera info, odometry, velocities,
#                         detections, relative states, avoidance status (on-board cores only)
#   orcamesh::wire_world  motion capture and the simulator's odometry and camera (world core)
orcamesh_library(wire
  SOURCES
    src/time.cpp
    src/bounds.cpp
    src/image.cpp
    src/camera_info.cpp
    src/odometry.cpp
    src/twist.cpp
    src/detections.cpp
    src/relative_states.cpp
    src/avoidance_status.cpp
  DEPS orcamesh::msgs orcamesh::vision orcamesh::estimation orcamesh::avoidance orcamesh::geometry
       Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_imgproc)

orcamesh_library(wire_world
  SOURCES src/world.cpp
  DEPS orcamesh::wire orcamesh::world)

if(ORCAMESH_BUILD_TESTS)
  # Round trips and refusals of every conversion, with the mesh's validator (no DDS traffic).
  # The mesh tests' sample messages (../test) are checked to decode too.
  orcamesh_test(wire_test
    SOURCES test/wire_test.cpp test/wire_world_test.cpp test/wire_handover_test.cpp ../test/sample_messages.cpp
    DEPS orcamesh::wire orcamesh::wire_world orcamesh::mesh orcamesh::node LABELS mesh)
  target_include_directories(wire_test PRIVATE ../test)
endif()
