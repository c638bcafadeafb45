# orcamesh::msg_definitions: every type of idl/ as a ROS 2 tool describes it (its ros2idl
# message definition and RIHS01 type hash; include/orcamesh/msg_definitions/msg_definitions.hpp),
# generated at build time from the IDL files by orcamesh_msg_describe (never committed).
# Expects orcamesh_idl_files (idl/CMakeLists.txt) and is included from there.

add_library(orcamesh_idl_describe STATIC src/idl_model.cpp src/sha256.cpp src/describe.cpp)
target_include_directories(orcamesh_idl_describe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
orcamesh_warnings(orcamesh_idl_describe)

add_executable(orcamesh_msg_describe src/describe_main.cpp)
target_link_libraries(orcamesh_msg_describe PRIVATE orcamesh_idl_describe)
orcamesh_warnings(orcamesh_msg_describe)

set(table ${CMAKE_CURRENT_BINARY_DIR}/gen/msg_definitions_table.cpp)
set(idl_abs "")
foreach(idl IN LISTS orcamesh_idl_files)
  list(APPEND idl_abs ${PROJECT_SOURCE_DIR}/idl/${idl})
endforeach()
add_custom_command(
  OUTPUT ${table}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gen
  COMMAND orcamesh_msg_describe ${table} ${PROJECT_SOURCE_DIR}/idl ${orcamesh_idl_files}
  DEPENDS orcamesh_msg_describe ${idl_abs}
  COMMENT "orcamesh_msg_describe: ROS 2 message definitions and type hashes of idl/"
  VERBATIM)

orcamesh_library(msg_definitions SOURCES src/msg_definitions.cpp ${table})

orcamesh_test(msg_definitions_test SOURCES test/msg_definitions_test.cpp test/idl_model_test.cpp
  DEPS orcamesh::msg_definitions orcamesh_idl_describe LABELS core)
