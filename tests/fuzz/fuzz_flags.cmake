# Compile flags of the fuzz build (ORCAMESH_FUZZ=ON), included by the top-level CMakeLists.txt
# before any target exists, so that every library the harnesses link is instrumented:
# libFuzzer's coverage (fuzzer-no-link; the harnesses alone link the fuzzer's main),
# AddressSanitizer and UndefinedBehaviorSanitizer with UB fatal, -O1 with line tables for
# readable stack traces, and assertions on (Eigen's and the cores' own), whatever the build type.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ORCAMESH_FUZZ needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(Debian: clang and libclang-rt-14-dev)")
endif()
if(ORCAMESH_CORES_ONLY)
  message(FATAL_ERROR "ORCAMESH_FUZZ needs the message types (Fast DDS): not with ORCAMESH_CORES_ONLY")
endif()
if(ORCAMESH_SANITIZE)
  message(FATAL_ERROR "ORCAMESH_FUZZ already builds with ASan and UBSan: leave ORCAMESH_SANITIZE off")
endif()
#
# ORCAMESH_FUZZ_UBSAN: the UBSan checks. "undefined" (default) is all of them, for long runs; the
# CI's short stage passes the cheap list below, which halves the build (alignment, null,
# object-size, pointer-overflow, vptr and function checks on every Eigen access are what cost;
# AddressSanitizer still catches null and out-of-bounds accesses).
set(ORCAMESH_FUZZ_UBSAN "undefined" CACHE STRING
    "UBSan checks of the fuzz build (e.g. signed-integer-overflow,shift,integer-divide-by-zero,float-cast-overflow,bool,enum,bounds,return,unreachable,vla-bound,builtin)")
add_compile_options(-fsanitize=fuzzer-no-link,address,${ORCAMESH_FUZZ_UBSAN} -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -O1 -gline-tables-only -UNDEBUG)
add_link_options(-fsanitize=address,${ORCAMESH_FUZZ_UBSAN})
