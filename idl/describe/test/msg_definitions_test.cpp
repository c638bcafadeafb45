// The generated table of idl/'s types (orcamesh::msg_definitions): the RIHS01 hashes of the
// standard ROS 2 types equal the ones ROS 2 Jazzy installs (so idl/'s copies have ROS 2's exact
// layouts and the hash is REP 2011's), and every ros2idl definition is complete: its own type
// first, every type a field needs and every #include present exactly once, nothing a ROS 2
// reader's IDL grammar would refuse (no preprocessor line but #include).
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "idl_model.hpp"
#include "orcamesh/msg_definitions/msg_definitions.hpp"

namespace md = orcamesh::msg_definitions;
using namespace orcamesh::idl;

namespace {

// The files of a ros2idl definition, by type name, in order.
std::vector<std::pair<std::string, std::string>> sections(const std::string& text) {
  const std::string bar = std::string(80, '=') + "\nIDL: ";
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t at = text.find(bar);
  EXPECT_EQ(at, 0u) << "a ros2idl definition starts with its delimiter";
  while (at != std::string::npos) {
    const std::size_t name_end = text.find('\n', at + bar.size());
    const std::size_t next = text.find(bar, name_end);
    out.emplace_back(text.substr(at + bar.size(), name_end - at - bar.size()),
                     text.substr(name_end + 1, next == std::string::npos ? std::string::npos : next - name_end - 1));
    at = next;
  }
  return out;
}

}  // namespace

TEST(MessageDefinitions, GivenTheStandardRos2Types_WhenHashed_ThenEachIsTheRihs01Ros2JazzyPublishes) {
  // From the type description files of ROS 2 Jazzy (share/<pkg>/msg/<Type>.json).
  const std::map<std::string, std::string> published = {
      {"builtin_interfaces/msg/Time", "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197"},
      {"std_msgs/msg/Header", "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01"},
      {"geometry_msgs/msg/Vector3", "RIHS01_cc12fe83e4c02719f1ce8070bfd14aecd40f75a96696a67a2a1f37f7dbb0765d"},
      {"geometry_msgs/msg/Quaternion", "RIHS01_8a765f66778c8ff7c8ab94afcc590a2ed5325a1d9a076ffff38fbce36f458684"},
      {"geometry_msgs/msg/Point", "RIHS01_6963084842a9b04494d6b2941d11444708d892da2f4b09843b9c43f42a7f6881"},
      {"geometry_msgs/msg/Pose", "RIHS01_d501954e9476cea2996984e812054b68026ae0bfae789d9a10b23daf35cc90fa"},
      {"geometry_msgs/msg/Twist", "RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a"},
      {"sensor_msgs/msg/Image", "RIHS01_d31d41a9a4c4bc8eae9be757b0beed306564f7526c88ea6a4588fb9582527d47"},
      {"nav_msgs/msg/Odometry", "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0"},
  };
  for (const auto& [type, hash] : published) {
    const md::Definition* d = md::find(type);
    ASSERT_NE(d, nullptr) << type;
    EXPECT_EQ(d->type_hash, hash) << type;
  }
}

TEST(MessageDefinitions, GivenEveryTypeOfIdl_WhenItsDefinitionIsRead_ThenItIsCompleteAndEveryFileParses) {
  ASSERT_GE(md::all().size(), 28u);
  std::set<std::string> names;
  for (const md::Definition& d : md::all()) {
    names.insert(d.type);
    EXPECT_EQ(d.encoding, "ros2idl");
    EXPECT_EQ(d.type_hash.size(), 7u + 64u) << d.type;
    EXPECT_EQ(d.type_hash.rfind("RIHS01_", 0), 0u) << d.type;
    const auto files = sections(d.text);
    ASSERT_FALSE(files.empty()) << d.type;
    EXPECT_EQ(files.front().first, d.type) << "its own file first";
    std::set<std::string> present, needed;
    for (const auto& [name, text] : files) {
      EXPECT_TRUE(present.insert(name).second) << d.type << ": " << name << " twice";
      EXPECT_EQ(text.find("#ifndef"), std::string::npos) << d.type << ": " << name;
      EXPECT_EQ(text.find("#define"), std::string::npos) << d.type << ": " << name;
      const IdlFile f = parse_idl(d.type + " section " + name, text);
      bool defines_it = false;
      for (const Struct& s : f.structs) {
        defines_it |= s.type_name == name;
        for (const Field& field : s.fields) {
          if (!field.type.nested_type.empty()) needed.insert(field.type.nested_type);
        }
      }
      EXPECT_TRUE(defines_it) << d.type << ": section " << name << " does not define it";
      needed.insert(f.includes.begin(), f.includes.end());
    }
    for (const std::string& n : needed) EXPECT_TRUE(present.count(n)) << d.type << " needs " << n << ", not in its definition";
    // Nothing but what it needs.
    needed.insert(d.type);
    EXPECT_EQ(present, needed) << d.type;
  }
  for (const char* t : {"orcamesh_msgs/msg/MocapFrame", "orcamesh_msgs/msg/Detections", "orcamesh_msgs/msg/RelativeStates",
                        "orcamesh_msgs/msg/AvoidanceStatus", "orcamesh_msgs/msg/MeshStats", "geometry_msgs/msg/TwistStamped",
                        "sensor_msgs/msg/CameraInfo", "sensor_msgs/msg/Image", "nav_msgs/msg/Odometry"}) {
    EXPECT_TRUE(names.count(t)) << t;
  }
  EXPECT_EQ(md::find("std_msgs/msg/NotAType"), nullptr);
}
