#include "orcamesh/config/config.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace orcamesh::config {

ConfigError::ConfigError(std::string source, std::string key, const std::string& reason)
    : std::runtime_error(source + ": " + (key.empty() ? std::string() : key + ": ") + reason),
      source_(std::move(source)),
      key_(std::move(key)) {}

Node::Node(YAML::Node node, std::string path, std::shared_ptr<State> state)
    : node_(std::move(node)), path_(std::move(path)), state_(std::move(state)) {}

Node Node::load_file(const std::string& path) {
  // yaml-cpp 0.7 opens a folder and leaks its read buffer when it then fails (found by
  // tests/fuzz/fuzz_experiment with `scenario: .`): refuse a folder before it sees one.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path, "", "is a folder, not a file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, "", "cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", std::string("not valid YAML: ") + e.what());
  }
  reject_duplicate_keys(root, "", path);
  auto state = std::make_shared<State>();
  state->source = path;
  return Node(root, "", state);
}

Node Node::parse(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "", std::string("not valid YAML: ") + e.what());
  }
  reject_duplicate_keys(root, "", source);
  auto state = std::make_shared<State>();
  state->source = source;
  return Node(root, "", state);
}

std::string Node::key_path(std::string_view key) const {
  if (key.empty()) return path_;
  if (path_.empty()) return std::string(key);
  return path_ + "." + std::string(key);
}

void Node::fail(std::string_view key, const std::string& reason) const {
  throw ConfigError(state_->source, key_path(key), reason);
}

void Node::mark(const std::string& path) const { state_->read.insert(path); }

bool Node::has(std::string_view key) const {
  const YAML::Node& self = node_;  // const: yaml-cpp's non-const operator[] inserts the key
  return self.IsMap() && self[std::string(key)].IsDefined();
}

std::optional<YAML::Node> Node::lookup(std::string_view key, bool required) const {
  if (key.empty()) return node_;
  if (!node_.IsMap()) {
    if (required || (node_ && !node_.IsNull())) fail("", "must be a map with key '" + std::string(key) + "'");
    return YAML::Node();
  }
  const YAML::Node& self = node_;  // const: yaml-cpp's non-const operator[] inserts the key
  YAML::Node n = self[std::string(key)];
  if (!n.IsDefined()) {
    if (required) fail(key, "is required but missing");
    return std::nullopt;
  }
  mark(key_path(key));
  return n;
}

Node Node::child(std::string_view key) const {
  return Node(*lookup(key, true), key_path(key), state_);
}

std::optional<Node> Node::optional_child(std::string_view key) const {
  std::optional<YAML::Node> n = lookup(key, false);
  if (!n) return std::nullopt;
  return Node(*n, key_path(key), state_);
}

std::size_t Node::size() const {
  if (!node_.IsSequence()) fail("", "must be a list");
  return node_.size();
}

Node Node::at(std::size_t index) const {
  if (!node_.IsSequence()) fail("", "must be a list");
  if (index >= node_.size()) fail("", "has no element " + std::to_string(index));
  const YAML::Node& self = node_;
  return Node(self[index], path_ + "[" + std::to_string(index) + "]", state_);
}

std::vector<std::string> Node::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

double Node::number_in(std::string_view key, double fallback, double lo, double hi) const {
  const double v = get_or<double>(key, fallback);
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << v;
    fail(key, os.str());
  }
  return v;
}

std::int64_t Node::integer_in(std::string_view key, std::int64_t fallback, std::int64_t lo,
                              std::int64_t hi) const {
  const std::int64_t v = get_or<std::int64_t>(key, fallback);
  if (v < lo || v > hi) {
    fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
  }
  return v;
}

double Node::number_in(std::string_view key, double lo, double hi) const {
  const double v = get<double>(key);
  return number_in(key, v, lo, hi);
}

std::string Node::describe(const YAML::Node& n) {
  if (!n) return "nothing";
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "null";
}

void Node::check_read(const YAML::Node& node, const std::string& path) const {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const std::string child = path.empty() ? key : path + "." + key;
      if (!state_->read.count(child)) throw ConfigError(state_->source, child, "unknown key");
      check_read(kv.second, child);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_read(node[i], path + "[" + std::to_string(i) + "]");
  }
}

void Node::reject_duplicate_keys(const YAML::Node& node, const std::string& path, const std::string& source) {
  // yaml-cpp keeps the first of two equal keys silently; a second `seed:` must not be ignored.
  // Depth is bounded: no orcamesh file nests 64 levels, and an alias inside its own anchor
  // (`a: &x {b: *x}`) is a cycle in yaml-cpp's tree that overflowed the stack here (found by
  // tests/fuzz/fuzz_mesh_config). Every later walk of the tree runs after this one.
  constexpr int kMaxDepth = 64;
  auto walk = [&source](auto&& self, const YAML::Node& n, const std::string& at, int depth) -> void {
    if (depth > kMaxDepth) throw ConfigError(source, at, "nested more than 64 levels deep (an alias inside itself?)");
    if (n.IsMap()) {
      std::set<std::string> seen;
      for (const auto& kv : n) {
        // A complex key (`? [a, b]`) made as<std::string>() throw yaml-cpp's BadConversion, not
        // a ConfigError (found by tests/fuzz/fuzz_mesh_config).
        if (kv.first.IsMap() || kv.first.IsSequence()) {
          throw ConfigError(source, at, "a key must be a plain value, not a map or a list");
        }
        const std::string key = kv.first.as<std::string>();
        const std::string child = at.empty() ? key : at + "." + key;
        if (!seen.insert(key).second) throw ConfigError(source, child, "duplicated key");
        self(self, kv.second, child, depth + 1);
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) self(self, n[i], at + "[" + std::to_string(i) + "]", depth + 1);
    }
  };
  walk(walk, node, path, 0);
}

void Node::reject_unknown_keys() const { check_read(node_, path_); }

void Node::pass_over(std::string_view key) const {
  const std::optional<YAML::Node> n = lookup(key, false);  // marks the key itself
  if (!n) return;
  auto mark_below = [this](auto&& self, const YAML::Node& node, const std::string& path) -> void {
    if (node.IsMap()) {
      for (const auto& kv : node) {
        const std::string child = path + "." + kv.first.as<std::string>();
        mark(child);
        self(self, kv.second, child);
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) self(self, node[i], path + "[" + std::to_string(i) + "]");
    }
  };
  mark_below(mark_below, *n, key_path(key));
}

std::string exact_number(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("exact_number: not a finite number");
  char buf[64];
  // Shortest round-trip form (std::to_chars without a precision).
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) throw std::invalid_argument("exact_number: cannot format");
  return std::string(buf, end);
}

}  // namespace orcamesh::config
