# Message types, generated from the IDL at build time (never committed).
#
# Every .idl below is compiled by fastddsgen with ROS 2 naming (-typeros2: DDS type names like
# "sensor_msgs::msg::dds_::Image_") and case-sensitive member names (-cs). The generated C++ lives
# only in the build tree: ${CMAKE_CURRENT_BINARY_DIR}/gen/<package>/msg/<Type>{.h,.cxx,PubSubTypes.*}
# and is included as  #include "sensor_msgs/msg/ImagePubSubTypes.h".
# An IDL error makes fastddsgen exit non-zero, which fails the build.

find_program(FASTDDSGEN fastddsgen REQUIRED)

set(orcamesh_idl_files
  builtin_interfaces/msg/Time.idl
  std_msgs/msg/Header.idl
  geometry_msgs/msg/Vector3.idl
  geometry_msgs/msg/Point.idl
  geometry_msgs/msg/Quaternion.idl
  geometry_msgs/msg/Pose.idl
  geometry_msgs/msg/PoseWithCovariance.idl
  geometry_msgs/msg/Twist.idl
  geometry_msgs/msg/TwistWithCovariance.idl
  geometry_msgs/msg/TwistStamped.idl
  nav_msgs/msg/Odometry.idl
  sensor_msgs/msg/Image.idl
  sensor_msgs/msg/RegionOfInterest.idl
  sensor_msgs/msg/CameraInfo.idl
  orcamesh_msgs/msg/PixelPoint.idl
  orcamesh_msgs/msg/TagDetection.idl
  orcamesh_msgs/msg/Detections.idl
  orcamesh_msgs/msg/RelativeState.idl
  orcamesh_msgs/msg/RelativeStates.idl
  orcamesh_msgs/msg/NeighbourConstraint.idl
  orcamesh_msgs/msg/AvoidanceStatus.idl
  orcamesh_msgs/msg/MocapBody.idl
  orcamesh_msgs/msg/MocapFrame.idl
  orcamesh_msgs/msg/EndpointStats.idl
  orcamesh_msgs/msg/MeshStats.idl
  rmw_dds_common/msg/Gid.idl
  rmw_dds_common/msg/NodeEntitiesInfo.idl
  rmw_dds_common/msg/ParticipantEntitiesInfo.idl
)

set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(all_idl_abs "")
foreach(idl IN LISTS orcamesh_idl_files)
  list(APPEND all_idl_abs ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
endforeach()

# One fastddsgen run for every file: a run costs a JVM start and the template engine (about 8 s
# a run on this 2-core VM, one per file made 28 runs and ~240 CPU-s a build tree; all of them
# in one run take 11 s). fastddsgen writes every output flat into its -d folder (and regenerates
# included IDL beside them), so it runs in a scratch folder and each file's four outputs are
# copied to gen/<package>/msg/ (unchanged ones untouched); hence no two files may share a name.
set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set(generated_sources "")
set(all_outs "")
set(copy_commands "")
set(seen_types "")
foreach(idl IN LISTS orcamesh_idl_files)
  get_filename_component(rel_dir ${idl} DIRECTORY)
  get_filename_component(type ${idl} NAME_WE)
  if(type IN_LIST seen_types)
    message(FATAL_ERROR "idl/CMakeLists.txt: two IDL files define ${type}; fastddsgen's flat output needs unique names")
  endif()
  list(APPEND seen_types ${type})
  set(out_dir ${gen_root}/${rel_dir})
  list(APPEND all_outs ${out_dir}/${type}.h ${out_dir}/${type}.cxx
                       ${out_dir}/${type}PubSubTypes.h ${out_dir}/${type}PubSubTypes.cxx)
  list(APPEND copy_commands
       COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
       COMMAND ${CMAKE_COMMAND} -E copy_if_different
               ${scratch}/${type}.h ${scratch}/${type}.cxx
               ${scratch}/${type}PubSubTypes.h ${scratch}/${type}PubSubTypes.cxx ${out_dir})
  list(APPEND generated_sources ${out_dir}/${type}.cxx ${out_dir}/${type}PubSubTypes.cxx)
endforeach()
list(LENGTH orcamesh_idl_files idl_count)
add_custom_command(
  OUTPUT ${all_outs}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${scratch}  # nothing stale from an earlier run is copied
  COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch}
  COMMAND ${FASTDDSGEN} -typeros2 -cs -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${scratch} ${all_idl_abs}
  ${copy_commands}
  DEPENDS ${all_idl_abs}
  COMMENT "fastddsgen: the ${idl_count} IDL files of idl/"
  VERBATIM)

add_library(orcamesh_msgs ${generated_sources})
add_library(orcamesh::msgs ALIAS orcamesh_msgs)
# SYSTEM: the generated headers are not held to the project's warning set.
target_include_directories(orcamesh_msgs SYSTEM PUBLIC ${gen_root})
target_link_libraries(orcamesh_msgs PUBLIC fastrtps fastcdr)

# ROS 2 message definitions and type hashes of the same files (bags, ROS 2 tools).
add_subdirectory(describe)
