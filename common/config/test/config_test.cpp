#include "orcamesh/config/config.hpp"

#include <gtest/gtest.h>

namespace orcamesh::config {
namespace {

TEST(Config, RequiredKeyMissingNamesTheFullKeyPath) {
  const Node root = Node::parse("camera:\n  width_px: 640\n", "cam.yaml");
  try {
    (void)root.child("camera").get<int>("height_px");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "camera.height_px");
    EXPECT_NE(std::string(e.what()).find("cam.yaml: camera.height_px"), std::string::npos);
  }
}

TEST(Config, OutOfRangeNumberIsRejectedWithItsValue) {
  const Node root = Node::parse("rate_hz: -3\n", "s.yaml");
  try {
    (void)root.number_in("rate_hz", 30.0, 1.0, 1000.0);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "rate_hz");
    EXPECT_NE(std::string(e.what()).find("got -3"), std::string::npos);
  }
}

TEST(Config, IntegerKey_FractionIsRejectedNamingTheKey_IntegerAndDefaultAccepted) {
  const Node root = Node::parse("a: 3.7\nb: 7\nc: 300\n", "i.yaml");
  try {
    (void)root.integer_in("a", 0, 0, 232);
    FAIL() << "3.7 accepted as an integer";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "a");
    EXPECT_NE(std::string(e.what()).find("3.7"), std::string::npos) << e.what();
  }
  EXPECT_EQ(root.integer_in("b", 0, 0, 232), 7);
  EXPECT_EQ(root.integer_in("absent", 5, 0, 232), 5);
  try {
    (void)root.integer_in("c", 0, 0, 232);
    FAIL() << "300 accepted in [0, 232]";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "c");
    EXPECT_NE(std::string(e.what()).find("got 300"), std::string::npos) << e.what();
  }
}

TEST(Config, DefaultIsUsedOnlyWhenKeyAbsent) {
  const Node root = Node::parse("a: 2.5\n");
  EXPECT_DOUBLE_EQ(root.get_or<double>("a", 1.0), 2.5);
  EXPECT_DOUBLE_EQ(root.get_or<double>("b", 1.0), 1.0);
}

TEST(Config, WrongTypeIsRejected) {
  const Node root = Node::parse("a: hello\n");
  EXPECT_THROW((void)root.get<double>("a"), ConfigError);
}

TEST(Config, UnknownKeyInSequenceElementIsNamed) {
  const Node root = Node::parse("drones:\n  - id: 1\n  - id: 2\n    colour: red\n");
  const Node drones = root.child("drones");
  for (std::size_t i = 0; i < drones.size(); ++i) (void)drones.at(i).get<int>("id");
  try {
    root.reject_unknown_keys();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "drones[1].colour");
  }
}

TEST(Config, AllKeysReadPassesTheUnknownKeyCheck) {
  const Node root = Node::parse("a: 1\nb:\n  c: 2\n");
  (void)root.get<int>("a");
  (void)root.child("b").get<int>("c");
  EXPECT_NO_THROW(root.reject_unknown_keys());
}

TEST(Config, MissingFileAndBadYamlAreClearErrors) {
  EXPECT_THROW((void)Node::load_file("/nonexistent/orcamesh.yaml"), ConfigError);
  EXPECT_THROW((void)Node::parse("a: [1, 2\n"), ConfigError);
}

TEST(Config, AFolderIsRefusedAsAFileNamingIt) {
  // Regression (tests/fuzz, fuzz_experiment `scenario: .`): yaml-cpp leaked its buffer on a folder.
  try {
    (void)Node::load_file(".");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.source(), ".");
    EXPECT_NE(std::string(e.what()).find("is a folder, not a file"), std::string::npos) << e.what();
  }
}

TEST(Config, AKeyThatIsAListOrAMapIsAConfigErrorNamingItsParent) {
  // Regression (tests/fuzz, fuzz_mesh_config): yaml-cpp's BadConversion escaped instead.
  for (const char* text : {"mesh:\n  ? [a, b]\n  : 1\n", "mesh:\n  ? {a: 1}\n  : 1\n"}) {
    try {
      (void)Node::parse(text, "m.yaml");
      FAIL() << "expected ConfigError for " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "mesh");
      EXPECT_NE(std::string(e.what()).find("a key must be a plain value"), std::string::npos) << e.what();
    }
  }
}

TEST(Config, AnAliasInsideItsOwnAnchorIsAConfigErrorNotAStackOverflow) {
  // Regression (tests/fuzz, fuzz_mesh_config): the cycle yaml-cpp builds recursed forever.
  try {
    (void)Node::parse("mesh: &x\n  b: *x\n", "m.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nested more than 64 levels deep"), std::string::npos) << e.what();
  }
}

TEST(Config, DuplicatedKeyIsRejectedNamingIt) {
  try {
    (void)Node::parse("drones:\n  - id: 1\n    id: 2\n", "d.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "drones[0].id");
  }
}

TEST(Config, NonFiniteNumberIsRejected) {
  const Node root = Node::parse("a: .nan\nb: .inf\n");
  EXPECT_THROW((void)root.get<double>("a"), ConfigError);
  EXPECT_THROW((void)root.get_or<double>("b", 1.0), ConfigError);
}

TEST(Config, PassedOverSectionCountsAsReadWhileUnknownKeysElsewhereStillFail) {
  const Node root = Node::parse("a: 1\nother:\n  x: 1\n  y: [1, {z: 2}]\n");
  (void)root.get<int>("a");
  root.pass_over("other");
  root.pass_over("absent");  // nothing to mark
  EXPECT_NO_THROW(root.reject_unknown_keys());
  const Node typo = Node::parse("a: 1\nb: 2\nother: {x: 1}\n");
  (void)typo.get<int>("a");
  typo.pass_over("other");
  EXPECT_THROW(typo.reject_unknown_keys(), ConfigError);
}

TEST(Config, ExactNumberIsShortestAndReadsBackToTheSameDouble) {
  EXPECT_EQ(exact_number(0.7), "0.7");
  EXPECT_EQ(exact_number(2.0), "2");
  EXPECT_EQ(exact_number(-4.0), "-4");
  for (double v : {0.1 + 0.2, 1.0 / 3.0, 1e-6, -3.956, 123456789.125, 1e300, M_PI / 180.0}) {
    const Node n = Node::parse("v: " + exact_number(v) + "\n");
    EXPECT_EQ(n.get<double>("v"), v) << exact_number(v);
  }
  EXPECT_THROW((void)exact_number(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::config
