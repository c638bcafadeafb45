# One thin executable per service; each lives in its own folder. test_peer: what their DDS tests share.
add_subdirectory(test_peer)
set(orcamesh_services sim pilot detector estimator avoidance groundtruth_logger monitor liveview)
foreach(service IN LISTS orcamesh_services)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${service}/CMakeLists.txt)
    add_subdirectory(${service})
  endif()
endforeach()
