# The live view in headless Chromium during a head-on flight through the whole mesh
# (deploy/run-mesh.sh, DDS Security as deployed). Serial: the flight loads both cores and runs in
# real time. The screenshot stays in the build tree: Testing/liveview_head_on.png.
add_test(NAME liveview.browser_shows_every_drone_of_a_head_on_flight_updates_and_logs_no_console_error
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/liveview_browser_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(liveview.browser_shows_every_drone_of_a_head_on_flight_updates_and_logs_no_console_error
                     PROPERTIES LABELS "mesh;browser" TIMEOUT 150 RUN_SERIAL TRUE)
