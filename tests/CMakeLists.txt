# Whole-system tests: scenarios through real processes, checked against ground truth.
foreach(dir deploy link netns multihost pipeline ros2)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
