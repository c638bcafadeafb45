# orcamesh_pilot: one drone's operator on the mesh (thin shell over world::Pilot / gamepad).
add_executable(orcamesh_pilot pilot_main.cpp)
target_link_libraries(orcamesh_pilot PRIVATE orcamesh::world orcamesh::trial orcamesh::mesh CLI11::CLI11)
if(TARGET orcamesh_gamepad)
  target_link_libraries(orcamesh_pilot PRIVATE orcamesh::gamepad)
  target_compile_definitions(orcamesh_pilot PRIVATE ORCAMESH_HAVE_GAMEPAD=1)
endif()
orcamesh_warnings(orcamesh_pilot)
install(TARGETS orcamesh_pilot RUNTIME DESTINATION bin)
