# Shared CMake helpers for orcamesh targets.

# orcamesh_warnings(<target>): the project's warning set, as errors nowhere (Debian's
# headers are not always clean) but visible everywhere.
function(orcamesh_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wconversion -Wno-sign-conversion)
endfunction()

# orcamesh_offline_tool(<target> ...): command-line tools that no test of the sanitized build
# runs (batch runners, diagnostics, converters). With ORCAMESH_SANITIZE they stay out of the
# default target, so deploy/run-tests.sh's sanitizer stages compile only what they test (a
# sanitized tree's test that needs one fails on the missing file, it is not skipped).
function(orcamesh_offline_tool)
  if(ORCAMESH_SANITIZE)
    set_target_properties(${ARGN} PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endfunction()

# orcamesh_library(<name> SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# Creates orcamesh_<name> (alias orcamesh::<name>) with include/ as its public include dir.
function(orcamesh_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(orcamesh_${name} ${ARG_SOURCES})
  add_library(orcamesh::${name} ALIAS orcamesh_${name})
  target_include_directories(orcamesh_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(orcamesh_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  orcamesh_warnings(orcamesh_${name})
endfunction()

# orcamesh_test(<name> SOURCES ... [DEPS ...] [LABELS ...] [ENVIRONMENT VAR=VALUE ...]
#               [FIXTURES_REQUIRED fixture ...] [TIMEOUT s] [SERIAL] [OPTIMIZED])
# A GoogleTest executable registered with CTest, one CTest entry per test case. OPTIMIZED: the
# test code does heavy work itself (reference solvers, brute force), so the sanitized build
# keeps it at the build type's -O1 instead of -O0 (under idl/, services/ and common/mesh every
# target is at -O0 in that build anyway, CMakeLists.txt).
# Label `core` marks DDS-free tests that the sanitizer run repeats.
function(orcamesh_test name)
  if(NOT ORCAMESH_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "SERIAL;OPTIMIZED" "TIMEOUT" "SOURCES;DEPS;LABELS;ENVIRONMENT;FIXTURES_REQUIRED" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} orcamesh::testing GTest::gtest GTest::gtest_main GTest::gmock)
  orcamesh_warnings(${name})
  if(ORCAMESH_SANITIZE AND NOT ARG_OPTIMIZED)
    # The test code itself at -O0 (after the build type's -O1, so it wins): a quarter less
    # compile time (common/world/test/world_test.cpp: 7.7 -> 5.7 s); what it tests, the
    # libraries, stays at -O1.
    target_compile_options(${name} PRIVATE -O0)
  endif()
  set(props LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
  if(ARG_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  if(ARG_ENVIRONMENT)
    list(APPEND props ENVIRONMENT "${ARG_ENVIRONMENT}")
  endif()
  if(ARG_FIXTURES_REQUIRED)
    list(APPEND props FIXTURES_REQUIRED "${ARG_FIXTURES_REQUIRED}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()

# orcamesh_benchmark(<name> SOURCES ... [DEPS ...]): a Google Benchmark executable.
function(orcamesh_benchmark name)
  if(NOT ORCAMESH_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main)
  orcamesh_warnings(${name})
endfunction()
