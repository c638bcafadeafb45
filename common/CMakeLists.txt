# DDS-free cores first, in dependency order; the mesh layer (the only Fast DDS user) last.
set(orcamesh_cores config geometry orca world vision estimation avoidance node drone scoring bag trial launcher observe)
foreach(core IN LISTS orcamesh_cores)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${core}/CMakeLists.txt)
    add_subdirectory(${core})
  endif()
endforeach()
if(NOT ORCAMESH_CORES_ONLY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesh/CMakeLists.txt)
  if(ORCAMESH_SANITIZE)
    add_compile_options(-O0)  # as idl/ and services/ (CMakeLists.txt); the cores above stay -O1
  endif()
  add_subdirectory(mesh)
endif()
