# orcamesh_liveview: the flight live in a browser (HTTP + WebSocket from civetweb,
# libcivetweb-dev). The page's files (assets/) are compiled into the binary: nothing is served
# from disk and nothing is loaded from elsewhere.
find_package(civetweb CONFIG REQUIRED)

set(liveview_assets
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/liveview.css
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/liveview.js)
set(liveview_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/liveview_assets.cpp)
add_custom_command(OUTPUT ${liveview_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${liveview_assets_cpp} "-DFILES=${liveview_assets}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${liveview_assets} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "liveview: embedding the page's files"
  VERBATIM)

# orcamesh::liveview_service: the web server, the scene's readers and the loop (the shell's parts).
orcamesh_library(liveview_service
  SOURCES src/http_server.cpp src/assets.cpp ${liveview_assets_cpp} src/live_readers.cpp src/liveview_loop.cpp
  DEPS orcamesh::observe_live orcamesh::monitor_mesh orcamesh::mesh orcamesh::wire orcamesh::wire_world orcamesh::node
  PRIVATE_DEPS civetweb::civetweb)

add_executable(orcamesh_liveview liveview_main.cpp)
target_link_libraries(orcamesh_liveview PRIVATE orcamesh::liveview_service orcamesh::world_scenario CLI11::CLI11 spdlog::spdlog)
orcamesh_warnings(orcamesh_liveview)
install(TARGETS orcamesh_liveview RUNTIME DESTINATION bin)

# The live view against a peer that plays the world and drone1's estimator and avoidance,
# hostile samples included (label mesh, without DDS Security like its peer).
orcamesh_service_dds_test(liveview_hostile_dds_test SOURCE test/liveview_hostile_dds_test.cpp SERVICE orcamesh_liveview
  SCENARIO ${PROJECT_SOURCE_DIR}/deploy/scenarios/head_on.yaml DEPS nlohmann_json::nlohmann_json)
