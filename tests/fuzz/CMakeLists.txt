# libFuzzer harnesses (ORCAMESH_FUZZ=ON with clang++; flags in fuzz_flags.cmake). Build the
# target orcamesh_fuzzers: it builds the harnesses and only the libraries they link.
# tests/fuzz/run-fuzzers.sh BUILD_DIR SECONDS runs each on a copy of corpus/<harness>/.
#
#   messages (bytes -> CDR deserialize -> mesh validator -> wire decode -> the service's node):
#     fuzz_image fuzz_camera_info fuzz_odometry fuzz_twist_stamped fuzz_detections
#     fuzz_relative_states fuzz_avoidance_status fuzz_mocap_frame fuzz_mesh_stats
#   files: fuzz_scenario fuzz_drone_setup fuzz_experiment fuzz_delivery fuzz_mesh_config
#          fuzz_compose fuzz_interpolate fuzz_env_file

# Without ORCAMESH_FUZZ (the normal build) each harness is linked with replay_main.cpp instead
# of libFuzzer, and CTest runs it on its committed corpus (label fuzz): every seed and every
# bug's reproducer, in every CI run, at the cost of compiling the harnesses alone.
set(orcamesh_fuzzers "")
function(orcamesh_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  if(ORCAMESH_FUZZ)
    add_executable(${name} ${name}.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${name}.cpp replay_main.cpp)
    add_test(NAME fuzz.${name}_replays_its_committed_corpus
             COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz.${name}_replays_its_committed_corpus PROPERTIES LABELS "fuzz" TIMEOUT 120)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  orcamesh_warnings(${name})
  set(orcamesh_fuzzers ${orcamesh_fuzzers} ${name} PARENT_SCOPE)
endfunction()

set(message_deps orcamesh::mesh orcamesh::wire orcamesh::drone orcamesh::node orcamesh::world_scenario)
foreach(h image camera_info odometry twist_stamped detections relative_states avoidance_status mesh_stats)
  orcamesh_fuzzer(fuzz_${h} DEPS ${message_deps})
endforeach()
orcamesh_fuzzer(fuzz_mocap_frame DEPS ${message_deps} orcamesh::wire_world)

orcamesh_fuzzer(fuzz_scenario DEPS orcamesh::world_scenario)
orcamesh_fuzzer(fuzz_drone_setup DEPS orcamesh::drone)
orcamesh_fuzzer(fuzz_experiment DEPS orcamesh::trial)
target_compile_definitions(fuzz_experiment PRIVATE
  ORCAMESH_EXPERIMENTS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios/experiments")
orcamesh_fuzzer(fuzz_delivery DEPS orcamesh::trial)
orcamesh_fuzzer(fuzz_mesh_config DEPS orcamesh::mesh)
orcamesh_fuzzer(fuzz_compose DEPS orcamesh::launcher)
target_compile_definitions(fuzz_compose PRIVATE ORCAMESH_COMPOSE_DIR="${PROJECT_SOURCE_DIR}/deploy/compose")
orcamesh_fuzzer(fuzz_interpolate DEPS orcamesh::launcher)
orcamesh_fuzzer(fuzz_env_file DEPS orcamesh::launcher)

# The message seeds' writer (tests/fuzz/make-seeds.sh; not a fuzzer), in every build, so the
# seeds can be rewritten from a plain one when a message changes.
add_executable(fuzz_make_wire_seeds make_wire_seeds.cpp ${PROJECT_SOURCE_DIR}/common/mesh/test/sample_messages.cpp)
target_include_directories(fuzz_make_wire_seeds PRIVATE ${PROJECT_SOURCE_DIR}/common/mesh/test)
target_link_libraries(fuzz_make_wire_seeds PRIVATE orcamesh::mesh orcamesh::wire orcamesh::wire_world)
orcamesh_warnings(fuzz_make_wire_seeds)

if(NOT ORCAMESH_FUZZ)
  return()
endif()

add_custom_target(orcamesh_fuzzers DEPENDS ${orcamesh_fuzzers} fuzz_make_wire_seeds)
