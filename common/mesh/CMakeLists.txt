# The mesh layer: the only code of the project that includes Fast DDS.
# Its wire conversions (generated types <-> core values, no participant code) are their own
# targets, orcamesh::wire and orcamesh::wire_world (wire/); the validator and the time stamps
# below use them, so each range and conversion is written once.
add_subdirectory(wire)

orcamesh_library(mesh
  SOURCES
    src/config.cpp
    src/discovery.cpp
    src/participant.cpp
    src/realtime.cpp
    src/reception.cpp
    src/ros_graph.cpp
    src/shutdown.cpp
    src/time.cpp
    src/topics.cpp
    src/validate.cpp
  DEPS orcamesh::config orcamesh::msgs orcamesh::wire fastrtps fastcdr CLI11::CLI11 spdlog::spdlog Threads::Threads)
# Last-resort place of deploy/qos/orcamesh_qos.xml (see find_qos_file in src/participant.cpp).
target_compile_definitions(orcamesh_mesh PRIVATE ORCAMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(ORCAMESH_BUILD_TESTS)
  # A small peer process the tests drive over real DDS (writes or reads every message type).
  add_executable(mesh_test_peer test/mesh_test_peer.cpp test/sample_messages.cpp)
  target_include_directories(mesh_test_peer PRIVATE test)
  target_link_libraries(mesh_test_peer PRIVATE orcamesh::mesh)
  orcamesh_warnings(mesh_test_peer)

  # Pure checks of the library's value code (no DDS traffic).
  orcamesh_test(mesh_unit_test
    SOURCES test/mesh_unit_test.cpp test/sample_messages.cpp
    DEPS orcamesh::mesh LABELS mesh)
  target_include_directories(mesh_unit_test PRIVATE test)
  # The hand-over queues (header only, no DDS) under ThreadSanitizer: a race fails the test.
  # Not in the ASan build (the two sanitizers do not mix), and only where a ThreadSanitizer
  # program runs at all (it refuses some kernels' address-space layouts): said at configure time.
  if(NOT ORCAMESH_SANITIZE AND NOT ORCAMESH_FUZZ AND NOT DEFINED ORCAMESH_TSAN_RUNS)
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS -fsanitize=thread)
    set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=thread)
    check_cxx_source_runs("#include <thread>\nint main() { int x = 0; std::thread t([&] { x = 1; }); t.join(); return x - 1; }"
                          ORCAMESH_TSAN_RUNS)
    unset(CMAKE_REQUIRED_FLAGS)
    unset(CMAKE_REQUIRED_LINK_OPTIONS)
    if(NOT ORCAMESH_TSAN_RUNS)
      message(WARNING "ThreadSanitizer programs do not run on this machine: handover_tsan_test is not built")
    endif()
  endif()
  if(NOT ORCAMESH_SANITIZE AND NOT ORCAMESH_FUZZ AND ORCAMESH_TSAN_RUNS)
    orcamesh_test(handover_tsan_test SOURCES test/handover_tsan_test.cpp LABELS "mesh;tsan")
    target_include_directories(handover_tsan_test PRIVATE include)
    target_compile_options(handover_tsan_test PRIVATE -fsanitize=thread -g)
    target_link_options(handover_tsan_test PRIVATE -fsanitize=thread)
    target_link_libraries(handover_tsan_test PRIVATE Threads::Threads)
  endif()
  # The ROS 2 graph announcement's layout and the CDR helpers (no DDS traffic).
  orcamesh_test(ros_graph_test SOURCES test/ros_graph_test.cpp DEPS orcamesh::mesh LABELS mesh)
  target_compile_definitions(mesh_unit_test PRIVATE ORCAMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # Real DDS between real processes.
  orcamesh_test(mesh_dds_test
    SOURCES test/mesh_dds_test.cpp test/sample_messages.cpp
    DEPS orcamesh::mesh LABELS mesh SERIAL TIMEOUT 120
    ENVIRONMENT ORCAMESH_INSECURE=1)  # the peers, like the library default (security: security_dds_test)
  target_include_directories(mesh_dds_test PRIVATE test)
  target_compile_definitions(mesh_dds_test PRIVATE
    MESH_TEST_PEER="$<TARGET_FILE:mesh_test_peer>")
  add_dependencies(mesh_dds_test mesh_test_peer)
  # DDS Security: certificates and permissions (deploy/security/make-pki.sh) decide who reads
  # and writes; participants of one process on loopback.
  orcamesh_test(security_dds_test
    SOURCES test/security_dds_test.cpp
    DEPS orcamesh::mesh orcamesh::wire CLI11::CLI11 LABELS mesh TIMEOUT 120
    ENVIRONMENT ORCAMESH_TEST_PKI=${CMAKE_CURRENT_BINARY_DIR}/security_test_pki
    FIXTURES_REQUIRED orcamesh_security_test_pki)
  add_test(NAME mesh.security_test_material
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/make_security_test_pki.sh
                   ${CMAKE_CURRENT_BINARY_DIR}/security_test_pki)
  set_tests_properties(mesh.security_test_material PROPERTIES LABELS "mesh" TIMEOUT 60
                       FIXTURES_SETUP orcamesh_security_test_pki)
endif()

if(ORCAMESH_BUILD_BENCHMARKS)
  # Two-process latency bench: the library vs a plain Fast DDS pair with the same QoS.
  add_executable(mesh_latency_bench bench/mesh_latency_bench.cpp)
  target_link_libraries(mesh_latency_bench PRIVATE orcamesh::mesh)
  orcamesh_warnings(mesh_latency_bench)
endif()
