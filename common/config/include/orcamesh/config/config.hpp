#pragma once
// Strict YAML configuration reading for every orcamesh core and service.
//
// A configuration error always names the file and the full key path, e.g.
//   scenario.yaml: drones[1].camera.width_px: must be in [16, 8192], got -3
// Keys that nobody read are errors too (a typo must not become a silent default):
// call Node::reject_unknown_keys() once a whole file has been read.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace orcamesh::config {

/// Thrown for a missing, malformed, out-of-range, non-finite, duplicated or unknown key. what() names source and key.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string source, std::string key, const std::string& reason);
  const std::string& source() const { return source_; }
  const std::string& key() const { return key_; }

 private:
  std::string source_;
  std::string key_;
};

/// A view of one YAML node with its path; copies share the record of keys read.
class Node {
 public:
  /// Loads a file; throws ConfigError (key "") when it cannot be read or parsed.
  static Node load_file(const std::string& path);
  /// Parses text; `source` names it in errors.
  static Node parse(const std::string& text, const std::string& source = "<string>");

  /// Full key path of this node ("" for the root), e.g. "drones[1].camera".
  const std::string& path() const { return path_; }
  const std::string& source() const { return state_->source; }

  bool has(std::string_view key) const;
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_null() const { return !node_ || node_.IsNull(); }

  /// Required child map or sequence; throws naming the key when absent.
  Node child(std::string_view key) const;
  /// Child when present.
  std::optional<Node> optional_child(std::string_view key) const;

  /// Elements of a sequence node; throws when this node is not a sequence.
  std::size_t size() const;
  Node at(std::size_t index) const;
  /// Keys of a map node, in file order (marks none of them read).
  std::vector<std::string> keys() const;

  /// Required scalar or list of scalars converted to T (double, int, bool, std::string,
  /// std::vector<...>); throws naming the key when absent or not convertible.
  template <typename T>
  T get(std::string_view key) const {
    return convert<T>(*lookup(key, true), key);
  }
  /// As get(), with a default when the key is absent.
  template <typename T>
  T get_or(std::string_view key, T fallback) const {
    const std::optional<YAML::Node> n = lookup(key, false);
    if (!n) return fallback;
    return convert<T>(*n, key);
  }
  /// As get_or() for numbers, also checking lo <= value <= hi (finite).
  double number_in(std::string_view key, double fallback, double lo, double hi) const;
  double number_in(std::string_view key, double lo, double hi) const;  // required
  /// As number_in() for integer keys: a value that is not an integer (3.7, 1e3, "three")
  /// is an error naming the key, never truncated.
  std::int64_t integer_in(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  /// This node's own scalar value.
  template <typename T>
  T as() const {
    return convert<T>(node_, "");
  }

  /// Throws ConfigError for the first map key anywhere below this node that was never read.
  void reject_unknown_keys() const;
  /// Marks `key` and every key below it as read without reading them (nothing when absent): for
  /// a section of the file that another reader owns and checks, e.g. a scenario file's
  /// `pipeline:`, which the world passes over and the drone setup reads (common/drone).
  void pass_over(std::string_view key) const;

  /// An error for `key` below this node (for checks a core does itself).
  [[noreturn]] void fail(std::string_view key, const std::string& reason) const;
  std::string key_path(std::string_view key) const;

 private:
  struct State {
    std::string source;
    std::set<std::string> read;
  };
  Node(YAML::Node node, std::string path, std::shared_ptr<State> state);
  std::optional<YAML::Node> lookup(std::string_view key, bool required) const;
  void mark(const std::string& path) const;
  void check_read(const YAML::Node& node, const std::string& path) const;
  static void reject_duplicate_keys(const YAML::Node& node, const std::string& path, const std::string& source);

  template <typename T>
  T convert(const YAML::Node& n, std::string_view key) const {
    T value{};
    try {
      value = n.as<T>();
    } catch (const YAML::Exception&) {
      fail(key, "cannot be read as " + type_name<T>() + " (got '" + describe(n) + "')");
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) fail(key, "must be a finite number (got '" + describe(n) + "')");
    }
    return value;
  }
  template <typename T>
  static std::string type_name();
  static std::string describe(const YAML::Node& n);

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<State> state_;
};

/// The shortest decimal text that YAML (and strtod) reads back as exactly `v` (finite), e.g.
/// 0.7 -> "0.7", 1e-06 -> "1e-06": for writers whose files must read back to equal values.
/// Throws std::invalid_argument for NaN or infinity.
std::string exact_number(double v);

template <typename T>
std::string Node::type_name() {
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) return "a number";
  else if constexpr (std::is_same_v<T, bool>) return "true/false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else return "the expected type";
}

}  // namespace orcamesh::config
