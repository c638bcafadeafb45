# The local launcher: runs docker-compose files' services as processes (no DDS).
orcamesh_library(launcher SOURCES src/compose.cpp src/restart.cpp src/supervisor.cpp
                 DEPS orcamesh::config yaml-cpp)

add_executable(orcamesh_launch tools/orcamesh_launch.cpp)
target_link_libraries(orcamesh_launch PRIVATE orcamesh::launcher CLI11::CLI11)
orcamesh_warnings(orcamesh_launch)
install(TARGETS orcamesh_launch RUNTIME DESTINATION bin)

orcamesh_test(launch_compose_test SOURCES test/compose_test.cpp DEPS orcamesh::launcher LABELS core)
orcamesh_test(launch_restart_test SOURCES test/restart_test.cpp DEPS orcamesh::launcher LABELS core)
orcamesh_test(launch_supervisor_test SOURCES test/supervisor_test.cpp DEPS orcamesh::launcher LABELS core
              TIMEOUT 60)
