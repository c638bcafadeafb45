#include "describe.hpp"

#include <functional>
#include <set>
#include <stdexcept>

#include "sha256.hpp"

namespace orcamesh::idl {
namespace {

// type_description_interfaces/msg/FieldType's ids of the basic types; containers add an offset.
int basic_type_id(const FieldType& t) {
  static const std::map<std::string, int> ids = {
      {"int8", 2},   {"uint8", 3},   {"int16", 4},   {"uint16", 5},        {"int32", 6},   {"uint32", 7},
      {"int64", 8},  {"uint64", 9},  {"float", 10},  {"double", 11},       {"long double", 12},
      {"char", 13},  {"wchar", 14},  {"boolean", 15}, {"octet", 16}};
  if (!t.nested_type.empty()) return 1;
  if (t.basic == "string") return t.string_capacity > 0 ? 21 : 17;
  if (t.basic == "wstring") return t.string_capacity > 0 ? 22 : 18;
  const auto it = ids.find(t.basic);
  if (it == ids.end()) throw std::runtime_error("no FieldType id for basic type '" + t.basic + "'");
  return it->second;
}

int type_id(const FieldType& t) {
  switch (t.container) {
    case Container::kNone: return basic_type_id(t);
    case Container::kArray: return basic_type_id(t) + 48;
    case Container::kBoundedSequence: return basic_type_id(t) + 96;
    case Container::kUnboundedSequence: return basic_type_id(t) + 144;
  }
  throw std::logic_error("type_id: container");
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string individual_json(const Struct& s) {
  std::string out = "{\"type_name\": " + json_string(s.type_name) + ", \"fields\": [";
  for (std::size_t i = 0; i < s.fields.size(); ++i) {
    const Field& f = s.fields[i];
    if (i > 0) out += ", ";
    out += "{\"name\": " + json_string(f.name) + ", \"type\": {\"type_id\": " + std::to_string(type_id(f.type)) +
           ", \"capacity\": " + std::to_string(f.type.capacity) +
           ", \"string_capacity\": " + std::to_string(f.type.string_capacity) +
           ", \"nested_type_name\": " + json_string(f.type.nested_type) + "}}";
  }
  return out + "]}";
}

}  // namespace

const Struct& struct_of(const IdlLibrary& lib, const std::string& type_name) {
  const auto it = lib.find(type_name);
  if (it != lib.end()) {
    for (const Struct& s : it->second.parsed.structs) {
      if (s.type_name == type_name) return s;
    }
  }
  throw std::runtime_error("no IDL file in the library defines " + type_name);
}

std::string type_description_json(const IdlLibrary& lib, const std::string& type_name) {
  std::set<std::string> referenced;  // sorted by name, as REP 2011 orders them
  std::function<void(const Struct&)> visit = [&](const Struct& s) {
    for (const Field& f : s.fields) {
      if (!f.type.nested_type.empty() && referenced.insert(f.type.nested_type).second) {
        visit(struct_of(lib, f.type.nested_type));
      }
    }
  };
  const Struct& root = struct_of(lib, type_name);
  visit(root);
  std::string out = "{\"type_description\": " + individual_json(root) + ", \"referenced_type_descriptions\": [";
  bool first = true;
  for (const std::string& r : referenced) {
    out += (first ? "" : ", ") + individual_json(struct_of(lib, r));
    first = false;
  }
  return out + "]}";
}

std::string rihs01(const IdlLibrary& lib, const std::string& type_name) {
  return "RIHS01_" + sha256_hex(type_description_json(lib, type_name));
}

std::string ros2idl_delimiter(const std::string& type_name) {
  return std::string(80, '=') + "\nIDL: " + type_name + "\n";
}

std::string ros2idl_definition(const IdlLibrary& lib, const std::string& type_name) {
  std::set<std::string> seen;
  std::function<std::string(const std::string&)> append = [&](const std::string& name) {
    const auto it = lib.find(name);
    if (it == lib.end()) throw std::runtime_error("ros2idl definition of " + type_name + ": no IDL file for " + name);
    std::string out = without_include_guards(it->second.text);
    const std::set<std::string> deps(it->second.parsed.includes.begin(), it->second.parsed.includes.end());
    for (const std::string& dep : deps) {
      if (!seen.insert(dep).second) continue;
      out += '\n';
      out += ros2idl_delimiter(dep);
      out += append(dep);
    }
    return out;
  };
  return ros2idl_delimiter(type_name) + append(type_name);
}

}  // namespace orcamesh::idl
