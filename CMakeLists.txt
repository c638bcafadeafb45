cmake_minimum_required(VERSION 3.22)
project(orcamesh VERSION 0.1.0 DESCRIPTION "3-D reciprocal collision avoidance for quadrotors with on-board sensing, as a Fast DDS mesh" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(ORCAMESH_BUILD_TESTS "Build the unit and integration tests" ON)
option(ORCAMESH_BUILD_BENCHMARKS "Build the benchmarks and bench tools" ON)
option(ORCAMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ORCAMESH_CORES_ONLY "Build only the DDS-free cores in common/ (used by the sanitizer run)" OFF)
option(ORCAMESH_FUZZ "libFuzzer harnesses of tests/fuzz (clang only; build the target orcamesh_fuzzers)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/common/cmake)
include(OrcameshHelpers)

if(ORCAMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # The sanitizers' default options and LSan's suppressions, linked into every program built
  # after this line (common/cmake/sanitizer_defaults.cpp).
  add_library(orcamesh_sanitizer_defaults OBJECT common/cmake/sanitizer_defaults.cpp)
  link_libraries(orcamesh_sanitizer_defaults)
endif()
if(ORCAMESH_FUZZ)
  include(tests/fuzz/fuzz_flags.cmake)  # coverage and sanitizers on every library
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(apriltag REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
if(NOT ORCAMESH_CORES_ONLY)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  find_package(SQLite3 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(SDL2 REQUIRED)
endif()

if(ORCAMESH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ORCAMESH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(common)
if(NOT ORCAMESH_CORES_ONLY)
  # With ORCAMESH_SANITIZE the DDS layer and the services build at -O0 (here idl/ and services/,
  # common/mesh in common/CMakeLists.txt): a third less compile time, and their hot paths run in
  # Fast DDS, OpenCV and the cores, which stay optimised.
  if(ORCAMESH_SANITIZE)
    add_compile_options(-O0)
  endif()
  add_subdirectory(idl)
  add_subdirectory(services)
  add_subdirectory(tests)  # with ORCAMESH_SANITIZE: the sanitized flight only (tests/CMakeLists.txt)
endif()
# The sanitized build leaves the corpus replays to the Release build and the clang fuzz build.
if(ORCAMESH_FUZZ OR (ORCAMESH_BUILD_TESTS AND NOT ORCAMESH_CORES_ONLY AND NOT ORCAMESH_SANITIZE))
  add_subdirectory(tests/fuzz)  # libFuzzer harnesses; in the normal build, corpus replays
endif()
