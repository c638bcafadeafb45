#pragma once
// The subset of OMG IDL 4.2 that idl/ is written in (modules, structs, members, constants;
// primitive, string, nested, array, bounded and unbounded sequence types; annotations skipped;
// preprocessor lines other than #include ignored), parsed into ROS 2's type model: what
// rosidl_parser makes of the same file, as far as a REP 2011 type description needs it.
// Build-time only (orcamesh_msg_describe) and its tests; nothing at run time parses IDL.

#include <cstdint>
#include <string>
#include <vector>

namespace orcamesh::idl {

enum class Container { kNone, kArray, kBoundedSequence, kUnboundedSequence };

struct FieldType {
  /// rosidl's name of a basic type: "boolean", "octet", "char", "wchar", "float", "double",
  /// "long double", "int8" ... "uint64" (IDL "long" is "int32", "unsigned short" "uint16", ...);
  /// "string" or "wstring"; "" for a nested type.
  std::string basic;
  std::uint64_t string_capacity = 0;  ///< bound of a bounded (w)string, 0 = unbounded
  std::string nested_type;            ///< ROS 2 resource name of a nested type, "geometry_msgs/msg/Vector3"
  Container container = Container::kNone;
  std::uint64_t capacity = 0;         ///< array size or sequence bound (0 for an unbounded sequence)
};

struct Field {
  std::string name;
  FieldType type;
};

struct Struct {
  std::string type_name;  ///< ROS 2 resource name, "geometry_msgs/msg/TwistStamped"
  std::vector<Field> fields;
};

struct IdlFile {
  std::vector<std::string> includes;  ///< "pkg/msg/Dep" per #include "pkg/msg/Dep.idl", in file order
  std::vector<Struct> structs;        ///< in file order
};

/// Parses IDL text. `where` names it in errors. Throws std::runtime_error "<where>:<line>: ..."
/// for anything outside the subset (an unknown type keyword, an undefined constant, a missing
/// ';', an unterminated module).
IdlFile parse_idl(const std::string& where, const std::string& text);

/// The text without its preprocessor lines other than #include (the include guards idl/ needs
/// for fastddsgen): what a ros2idl message definition holds, which Foxglove's IDL grammar reads.
std::string without_include_guards(const std::string& text);

}  // namespace orcamesh::idl
