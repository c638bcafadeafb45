# orcamesh::test_peer: what the services' DDS tests share (only with ORCAMESH_BUILD_TESTS): the
# service under test as a child process and its counters line, a DDS domain of the test
# (orcamesh::testing::DomainLock), hostile stamps and images, the genuine samples of a drone's peers,
# the samples a peer received by their stamps.
if(ORCAMESH_BUILD_TESTS)
  orcamesh_library(test_peer SOURCES src/service_process.cpp src/hostile.cpp src/test_bed.cpp
    DEPS orcamesh::mesh orcamesh::node orcamesh::testing PRIVATE_DEPS orcamesh::vision orcamesh::wire)
endif()

# orcamesh_service_dds_test(<name> SOURCE <file> SERVICE <target> SCENARIO <file> [DEPS ...]): a gtest of one
# service against a peer (orcamesh::test_peer), label mesh, without DDS Security like its peer;
# the test gets ORCAMESH_SERVICE_EXE, ORCAMESH_SCENARIO and ORCAMESH_QOS_FILE.
function(orcamesh_service_dds_test name)
  cmake_parse_arguments(ARG "" "SOURCE;SERVICE;SCENARIO" "DEPS" ${ARGN})
  orcamesh_test(${name} SOURCES ${ARG_SOURCE} DEPS orcamesh::test_peer ${ARG_DEPS} LABELS mesh
                ENVIRONMENT ORCAMESH_INSECURE=1 TIMEOUT 120)
  if(TARGET ${name})
    add_dependencies(${name} ${ARG_SERVICE})
    target_compile_definitions(${name} PRIVATE
      ORCAMESH_SERVICE_EXE="$<TARGET_FILE:${ARG_SERVICE}>"
      ORCAMESH_SCENARIO="${ARG_SCENARIO}"
      ORCAMESH_QOS_FILE="${PROJECT_SOURCE_DIR}/deploy/qos/orcamesh_qos.xml")
  endif()
endfunction()
