# Whole-system tests: scenarios through real processes, checked against ground truth.
foreach(dir deploy experiments link netns multihost pipeline ros2 slurm liveview)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
