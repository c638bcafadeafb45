// The build-time IDL reader and the REP 2011 hash against published values: SHA-256 per FIPS
// 180-4's examples, std_msgs/msg/String's RIHS01 as ROS 2 Jazzy installs it, and the errors of
// IDL outside the subset.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "describe.hpp"
#include "idl_model.hpp"
#include "sha256.hpp"

using namespace orcamesh::idl;

TEST(Sha256, GivenFipsExamples_WhenHashed_ThenTheDigestsAreThePublishedOnes) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 56 bytes: the padding needs a second block.
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(TypeHash, GivenStdMsgsString_WhenHashed_ThenItIsRos2sPublishedRihs01) {
  IdlLibrary lib;
  lib["std_msgs/msg/String"].parsed = parse_idl("String.idl", "module std_msgs { module msg { struct String { string data; }; }; };");
  EXPECT_EQ(type_description_json(lib, "std_msgs/msg/String"),
            "{\"type_description\": {\"type_name\": \"std_msgs/msg/String\", \"fields\": [{\"name\": \"data\", "
            "\"type\": {\"type_id\": 17, \"capacity\": 0, \"string_capacity\": 0, \"nested_type_name\": \"\"}}]}, "
            "\"referenced_type_descriptions\": []}");
  EXPECT_EQ(rihs01(lib, "std_msgs/msg/String"), "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18");
}

TEST(IdlModel, GivenContainersConstantsAndAnnotations_WhenParsed_ThenEachFieldHasRosidlsTypeAndBounds) {
  const IdlFile f = parse_idl("T.idl", R"(
#ifndef GUARD
#define GUARD
#include "geometry_msgs/msg/Vector3.idl"
module p { module msg {
  module T_Constants { const unsigned long MAX = 8; const octet MODE = 2; };
  struct T {
    @verbatim (language="comment", text="x") unsigned long long a;
    sequence<geometry_msgs::msg::Vector3, p::msg::T_Constants::MAX> b;
    double c[36];   /* a block
                       comment */
    string<16> d;
    sequence<uint8> e;
    long double g;
  };
}; };
#endif
)");
  ASSERT_EQ(f.includes, (std::vector<std::string>{"geometry_msgs/msg/Vector3"}));
  ASSERT_EQ(f.structs.size(), 1u);
  const Struct& s = f.structs[0];
  EXPECT_EQ(s.type_name, "p/msg/T");
  ASSERT_EQ(s.fields.size(), 6u);
  EXPECT_EQ(s.fields[0].type.basic, "uint64");
  EXPECT_EQ(s.fields[1].type.nested_type, "geometry_msgs/msg/Vector3");
  EXPECT_EQ(s.fields[1].type.container, Container::kBoundedSequence);
  EXPECT_EQ(s.fields[1].type.capacity, 8u);
  EXPECT_EQ(s.fields[2].type.container, Container::kArray);
  EXPECT_EQ(s.fields[2].type.capacity, 36u);
  EXPECT_EQ(s.fields[3].type.basic, "string");
  EXPECT_EQ(s.fields[3].type.string_capacity, 16u);
  EXPECT_EQ(s.fields[4].type.container, Container::kUnboundedSequence);
  EXPECT_EQ(s.fields[4].type.basic, "uint8");
  EXPECT_EQ(s.fields[5].type.basic, "long double");
}

TEST(IdlModel, GivenIdlOutsideTheSubset_WhenParsed_ThenTheErrorNamesTheFileAndLine) {
  const auto message = [](const std::string& text) {
    try {
      parse_idl("bad.idl", text);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("module p {\n struct T { unsigned float x; };\n};"), "bad.idl:2: unknown type 'unsigned' (at 'float')");
  EXPECT_NE(message("module p {\n\n struct T { sequence<double, NOPE> x; };\n};").find("bad.idl:3: constant NOPE is not defined"),
            std::string::npos);
  EXPECT_NE(message("module p { struct T { double x }; };").find("expected ';'"), std::string::npos);
  EXPECT_NE(message("module p { struct T { double x; };").find("module p is not closed"), std::string::npos);
  EXPECT_NE(message("module p { struct T { }; };").find("has no member"), std::string::npos);
}

TEST(Ros2idl, GivenTwoFilesIncludingACommonOne_WhenConcatenated_ThenEachFileIsThereOnceAfterRosbag2sDelimiter) {
  IdlLibrary lib;
  const auto add = [&](const std::string& type, const std::string& text) {
    lib[type].text = text;
    lib[type].parsed = parse_idl(type, text);
  };
  add("p/msg/C", "#ifndef C\n#define C\nmodule p { module msg { struct C { double x; }; }; };\n#endif\n");
  add("p/msg/B", "#include \"p/msg/C.idl\"\nmodule p { module msg { struct B { p::msg::C c; }; }; };\n");
  add("p/msg/A", "#include \"p/msg/C.idl\"\n#include \"p/msg/B.idl\"\nmodule p { module msg { struct A { p::msg::B b; p::msg::C c; }; }; };\n");
  const std::string bar(80, '=');
  EXPECT_EQ(ros2idl_definition(lib, "p/msg/A"),
            bar + "\nIDL: p/msg/A\n" + lib["p/msg/A"].text + "\n" +  //
                bar + "\nIDL: p/msg/B\n" + lib["p/msg/B"].text + "\n" +  // sorted: B before C; C first seen under B
                bar + "\nIDL: p/msg/C\nmodule p { module msg { struct C { double x; }; }; };\n");
}
