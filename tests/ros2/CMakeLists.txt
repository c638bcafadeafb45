# A second DDS vendor in the tests: a ROS 2 style client built against Debian's Eclipse Cyclone
# DDS (cyclonedds-dev, idlc from cyclonedds-tools), with its own IDL in the form rosidl writes for
# a ROS 2 user (idl/<pkg>/msg/dds_/<Type>_.idl here; never the project's idl/), reading every rt/
# topic of a real mesh flight and flying a drone's preferred velocity (see README.md here).
#
# Cyclone DDS is required when the tests are on: a machine without it fails at configure time
# instead of skipping the ROS 2 compatibility tests. -DORCAMESH_ROS2_TESTS=OFF leaves them out
# explicitly.
if(NOT ORCAMESH_BUILD_TESTS)
  return()
endif()
option(ORCAMESH_ROS2_TESTS "Build and run the Cyclone DDS (ROS 2 compatibility) tests" ON)
if(NOT ORCAMESH_ROS2_TESTS)
  message(STATUS "orcamesh: ROS 2 compatibility tests (Cyclone DDS) left out: ORCAMESH_ROS2_TESTS=OFF")
  return()
endif()
find_package(CycloneDDS 0.10 QUIET)
if(NOT CycloneDDS_FOUND)
  message(FATAL_ERROR "orcamesh: Cyclone DDS not found: the ROS 2 compatibility tests need the Debian packages "
                      "cyclonedds-dev and cyclonedds-tools (deploy/install-deps.sh installs them), or "
                      "-DORCAMESH_ROS2_TESTS=OFF to leave these tests out")
endif()
enable_language(C)  # idlc writes C

set(ros2_idl_root ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(ros2_idl_files
  builtin_interfaces/msg/dds_/Time_.idl
  std_msgs/msg/dds_/Header_.idl
  geometry_msgs/msg/dds_/Vector3_.idl
  geometry_msgs/msg/dds_/Point_.idl
  geometry_msgs/msg/dds_/Quaternion_.idl
  geometry_msgs/msg/dds_/Pose_.idl
  geometry_msgs/msg/dds_/PoseWithCovariance_.idl
  geometry_msgs/msg/dds_/Twist_.idl
  geometry_msgs/msg/dds_/TwistWithCovariance_.idl
  geometry_msgs/msg/dds_/TwistStamped_.idl
  nav_msgs/msg/dds_/Odometry_.idl
  sensor_msgs/msg/dds_/Image_.idl
  sensor_msgs/msg/dds_/RegionOfInterest_.idl
  sensor_msgs/msg/dds_/CameraInfo_.idl
  orcamesh_msgs/msg/dds_/PixelPoint_.idl
  orcamesh_msgs/msg/dds_/TagDetection_.idl
  orcamesh_msgs/msg/dds_/Detections_.idl
  orcamesh_msgs/msg/dds_/RelativeState_.idl
  orcamesh_msgs/msg/dds_/RelativeStates_.idl
  orcamesh_msgs/msg/dds_/NeighbourConstraint_.idl
  orcamesh_msgs/msg/dds_/AvoidanceStatus_.idl
  orcamesh_msgs/msg/dds_/MocapBody_.idl
  orcamesh_msgs/msg/dds_/MocapFrame_.idl
  orcamesh_msgs/msg/dds_/EndpointStats_.idl
  orcamesh_msgs/msg/dds_/MeshStats_.idl
  rmw_dds_common/msg/dds_/Gid_.idl
  rmw_dds_common/msg/dds_/NodeEntitiesInfo_.idl
  rmw_dds_common/msg/dds_/ParticipantEntitiesInfo_.idl
)
list(TRANSFORM ros2_idl_files PREPEND ${ros2_idl_root}/)
# final (plain CDR, XCDR1) and no type information in discovery: what rmw_cyclonedds_cpp does.
idlc_generate(TARGET ros2_cyclone_types FILES ${ros2_idl_files} BASE_DIR ${ros2_idl_root}
              INCLUDES ${ros2_idl_root} DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)

# idlc's C, compiled once without the project's (C++) warning set.
add_library(ros2_cyclone_msgs STATIC)
target_link_libraries(ros2_cyclone_msgs PRIVATE ros2_cyclone_types PUBLIC CycloneDDS::ddsc)
target_include_directories(ros2_cyclone_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

add_executable(orcamesh_ros2_client
  ros2_client_main.cpp
  cyclone_config.cpp
  topic_table.cpp
  payload_checks.cpp
  client_report.cpp
  ros_graph_check.cpp
)
target_link_libraries(orcamesh_ros2_client PRIVATE ros2_cyclone_msgs CLI11::CLI11)
# Cyclone's DDS Security plugins: Debian's libddsc0debian ships them outside the linker's path.
find_path(cyclone_security_plugins libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
if(NOT cyclone_security_plugins)
  message(FATAL_ERROR "orcamesh: Cyclone DDS's security plugins (libdds_security_auth.so, in libddsc0debian) not found")
endif()
target_compile_definitions(orcamesh_ros2_client PRIVATE ORCAMESH_CYCLONE_SECURITY_PLUGINS="${cyclone_security_plugins}")
orcamesh_warnings(orcamesh_ros2_client)

# A real flight (deploy/compose/*.yaml through orcamesh_launch), serial like the other whole
# flights. Localhost discovery: drone1 piloted by the client, every topic read and checked.
# Discovery-server mode: Cyclone cannot join it (README.md here), and the test checks just that
# while the flight runs through the server.
set(ros2_test_script ${CMAKE_CURRENT_SOURCE_DIR}/ros2_client_test.sh)
add_test(NAME ros2.cyclone_client_localhost_reads_every_topic_with_ros2_types_and_qos_and_flies_drone1
         COMMAND bash ${ros2_test_script} ${CMAKE_BINARY_DIR} localhost)
add_test(NAME ros2.cyclone_client_cannot_join_discovery_server_mode_while_the_mesh_flies_through_it
         COMMAND bash ${ros2_test_script} ${CMAKE_BINARY_DIR} server)
set_tests_properties(ros2.cyclone_client_localhost_reads_every_topic_with_ros2_types_and_qos_and_flies_drone1
                     ros2.cyclone_client_cannot_join_discovery_server_mode_while_the_mesh_flies_through_it
                     PROPERTIES LABELS "ros2;mesh" TIMEOUT 90 RUN_SERIAL TRUE)

# DDS Security: a Cyclone participant with a make-pki.sh identity and a ROS 2 tool's permissions
# is created (its documents parse in Cyclone 0.10.2); no mesh.
add_test(NAME ros2.cyclone_client_takes_the_mesh_pki_identity_governance_and_permissions
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_pki_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ros2.cyclone_client_takes_the_mesh_pki_identity_governance_and_permissions
                     PROPERTIES LABELS "ros2" TIMEOUT 300)  # make-pki.sh: openssl keys, slow on a loaded machine
