# Whole-system tests: scenarios through real processes, checked against ground truth.
# The sanitized build (ORCAMESH_SANITIZE, deploy/run-tests.sh) runs the mesh's and the services'
# own tests and one whole flight (pipeline/): the rest needs what that build does not make (the
# ROS 2 client, the corpus replays) or judges rates that the sanitizers' slowdown moves.
set(orcamesh_system_tests deploy experiments link netns multihost pipeline ros2 slurm liveview)
if(ORCAMESH_SANITIZE)
  set(orcamesh_system_tests pipeline)
endif()
foreach(dir IN LISTS orcamesh_system_tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
