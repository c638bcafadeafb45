#pragma once
// What a ROS 2 tool needs to know of a message type beyond its name, from idl/ (build time):
//
// - its REP 2011 type hash, RIHS01: "RIHS01_" + the SHA-256 of the JSON of its
//   type_description_interfaces/TypeDescription without default values, as rosidl's
//   rosidl_generator_type_description writes it: {"type_description": T,
//   "referenced_type_descriptions": [every type T needs, directly or not, sorted by name]},
//   each type {"type_name": "pkg/msg/T", "fields": [{"name": ..., "type": {"type_id": ...,
//   "capacity": ..., "string_capacity": ..., "nested_type_name": ...}}]}, separators ", " and
//   ": ", ASCII; type_id per FieldType (basic 1..22; +48 array, +96 bounded sequence, +144
//   unbounded sequence), capacity the array size or sequence bound, string_capacity a
//   string's bound.
// - its complete message definition in rosbag2's `ros2idl` encoding
//   (docs/message_definition_encoding.md of rosbag2): every IDL file, the type's first, each
//   after a line of 80 '=' and a line "IDL: pkg/msg/Type", dependencies in the order rosbag2
//   concatenates them (depth first from each file's #include lines, sorted, each once).
#include <map>
#include <string>

#include "idl_model.hpp"

namespace orcamesh::idl {

/// One IDL file of idl/, for the type it defines.
struct IdlSource {
  std::string text;  ///< the file as written
  IdlFile parsed;
};
/// Every file, by the ROS 2 name of the type it defines ("std_msgs/msg/Header").
using IdlLibrary = std::map<std::string, IdlSource>;

/// The struct a library defines under `type_name`. Throws std::runtime_error when none does.
const Struct& struct_of(const IdlLibrary& lib, const std::string& type_name);

/// REP 2011's hashed JSON of `type_name` and its hash "RIHS01_<64 hex>". Throws
/// std::runtime_error naming a referenced type the library lacks.
std::string type_description_json(const IdlLibrary& lib, const std::string& type_name);
std::string rihs01(const IdlLibrary& lib, const std::string& type_name);

/// The complete `ros2idl` message definition of `type_name` (include guards left out, see
/// without_include_guards). Throws std::runtime_error naming an #include the library lacks.
std::string ros2idl_definition(const IdlLibrary& lib, const std::string& type_name);

/// The "====...\nIDL: <type_name>\n" line pair before each file of a ros2idl definition.
std::string ros2idl_delimiter(const std::string& type_name);

}  // namespace orcamesh::idl
