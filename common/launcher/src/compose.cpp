#include "orcamesh/launcher/compose.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "orcamesh/config/config.hpp"

namespace orcamesh::launcher {
namespace {

bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

[[noreturn]] void bad_interpolation(std::string_view text, const std::string& why) {
  throw ComposeError("invalid interpolation in '" + std::string(text) + "': " + why +
                     " (write $$ for a literal $)");
}

// Index of the '}' closing the '{' at `open`, honouring nested ${...}.
std::size_t closing_brace(std::string_view text, std::size_t open) {
  int depth = 0;
  for (std::size_t i = open; i < text.size(); ++i) {
    if (text[i] == '{') ++depth;
    if (text[i] == '}' && --depth == 0) return i;
  }
  bad_interpolation(text, "unclosed ${");
}

// Container-only service keys: they configure the container, not the process.
const std::set<std::string>& container_only_keys() {
  static const std::set<std::string> keys = {
      "image",       "build",      "container_name", "hostname",    "domainname",   "network_mode",
      "networks",    "ipc",        "shm_size",       "volumes",     "ulimits",      "cap_add",
      "cap_drop",    "privileged", "init",           "logging",     "labels",       "healthcheck",
      "tty",         "stdin_open", "user",           "ports",       "expose",       "extra_hosts",
      "sysctls",     "deploy",     "devices",        "pid",         "tmpfs",        "security_opt",
      "mem_limit",   "memswap_limit", "cpus",        "cpu_shares",  "cpuset",       "dns",
      "dns_search",  "platform",   "pull_policy",    "read_only",   "group_add",    "mac_address",
      "oom_score_adj", "userns_mode", "volumes_from", "links",     "external_links", "isolation",
      "scale",       "configs",    "secrets",        "cgroup_parent", "device_cgroup_rules"};
  return keys;
}

const std::set<std::string>& top_level_container_keys() {
  static const std::set<std::string> keys = {"networks", "volumes", "configs", "secrets", "name"};
  return keys;
}

bool is_extension(const std::string& key) { return key.rfind("x-", 0) == 0; }

YAML::Node interpolate_tree(const YAML::Node& node, const VariableMap& vars, std::set<std::string>* unset,
                            const std::string& source, const std::string& path, int depth = 0) {
  // An alias inside its own anchor (`a: &x {b: *x}`) is a cycle in yaml-cpp's tree: bounded
  // here (it overflowed the stack; found by tests/fuzz/fuzz_compose). No compose file nests 64.
  if (depth > 64) throw ComposeError(source + ": " + path + ": nested more than 64 levels deep (an alias inside itself?)");
  if (node.IsScalar()) {
    try {
      // Keep the tag (quoted scalars stay strings) by building a fresh scalar node.
      YAML::Node out(interpolate(node.Scalar(), vars, unset));
      return out;
    } catch (const ComposeError& e) {
      throw ComposeError(source + ": " + path + ": " + e.what());
    }
  }
  if (node.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < node.size(); ++i)
      out.push_back(interpolate_tree(node[i], vars, unset, source, path + "[" + std::to_string(i) + "]", depth + 1));
    return out;
  }
  if (node.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    // YAML merge keys ("<<: *anchor" or a list of anchors): merged maps give defaults, keys
    // written beside them win; handled here because yaml-cpp keeps "<<" as a plain key.
    const YAML::Node& self = node;
    const YAML::Node merge = self["<<"];
    if (merge.IsDefined()) {
      std::vector<YAML::Node> sources;
      if (merge.IsMap()) sources.push_back(merge);
      else if (merge.IsSequence())
        for (std::size_t i = 0; i < merge.size(); ++i) sources.push_back(merge[i]);
      else throw ComposeError(source + ": " + path + ".<<: a merge key needs a map or a list of maps");
      for (auto it = sources.rbegin(); it != sources.rend(); ++it) {
        if (!it->IsMap()) throw ComposeError(source + ": " + path + ".<<: a merge key needs maps");
        const YAML::Node merged = interpolate_tree(*it, vars, unset, source, path, depth + 1);
        for (const auto& kv : merged) out[kv.first.as<std::string>()] = kv.second;
      }
    }
    for (const auto& kv : node) {
      // A complex key (`? [a, b]`) would make as<std::string>() throw yaml-cpp's BadConversion
      // (found by tests/fuzz/fuzz_compose).
      if (kv.first.IsMap() || kv.first.IsSequence())
        throw ComposeError(source + ": " + (path.empty() ? std::string("top level") : path) +
                           ": a key must be a plain value, not a map or a list");
      const std::string key = kv.first.as<std::string>();
      if (key == "<<") continue;
      // Extension fields are templates for anchors; they are not interpolated (compose
      // interpolates them too, but nothing reads them, so an error there would be spurious).
      if (is_extension(key)) continue;
      out[key] = interpolate_tree(kv.second, vars, unset, source, path.empty() ? key : path + "." + key, depth + 1);
    }
    return out;
  }
  return YAML::Node(node.Type() == YAML::NodeType::Null ? YAML::NodeType::Null : YAML::NodeType::Undefined);
}

std::vector<std::string> strings_of(const config::Node& node) {
  std::vector<std::string> out;
  if (node.is_sequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(node.at(i).as<std::string>());
  } else if (!node.is_null()) {
    out.push_back(node.as<std::string>());
  }
  return out;
}

int parse_signal(const config::Node& svc, const std::string& text) {
  static const std::map<std::string, int> signals = {
      {"SIGTERM", SIGTERM}, {"SIGINT", SIGINT},   {"SIGKILL", SIGKILL}, {"SIGHUP", SIGHUP},
      {"SIGQUIT", SIGQUIT}, {"SIGUSR1", SIGUSR1}, {"SIGUSR2", SIGUSR2}};
  std::string name = text;
  if (name.rfind("SIG", 0) != 0) name = "SIG" + name;
  const auto it = signals.find(name);
  if (it == signals.end()) svc.fail("stop_signal", "unknown signal '" + text + "'");
  return it->second;
}

void set_env(std::vector<std::pair<std::string, std::string>>& env, const std::string& key, const std::string& value) {
  for (auto& kv : env) {
    if (kv.first == key) {
      kv.second = value;
      return;
    }
  }
  env.emplace_back(key, value);
}

bool valid_name(const std::string& s) {
  if (s.empty() || !name_start(s[0])) return false;
  return std::all_of(s.begin(), s.end(), name_char);
}

Service read_service(const std::string& name, const config::Node& svc, const VariableMap& vars,
                     const std::string& base_dir) {
  Service out;
  out.name = name;
  if (auto ep = svc.optional_child("entrypoint")) {
    auto words = ep->is_sequence() ? strings_of(*ep) : split_command(ep->is_null() ? "" : ep->as<std::string>());
    out.argv.insert(out.argv.end(), words.begin(), words.end());
  }
  if (auto cmd = svc.optional_child("command")) {
    auto words = cmd->is_sequence() ? strings_of(*cmd) : split_command(cmd->is_null() ? "" : cmd->as<std::string>());
    out.argv.insert(out.argv.end(), words.begin(), words.end());
  }
  if (out.argv.empty())
    svc.fail("command", "is required: the launcher has no image whose default command it could run");

  if (auto files = svc.optional_child("env_file")) {
    for (const std::string& f : strings_of(*files)) {
      const std::string path = std::filesystem::path(f).is_absolute() ? f : base_dir + "/" + f;
      for (const auto& [k, v] : read_env_file(path)) set_env(out.environment, k, v);
    }
  }
  if (auto env = svc.optional_child("environment")) {
    if (env->is_map()) {
      for (const std::string& key : env->keys()) {
        const config::Node value = env->child(key);
        if (value.is_null()) {
          // "KEY:" with no value passes the launcher's value through, as compose does.
          const auto it = vars.find(key);
          if (it != vars.end()) set_env(out.environment, key, it->second);
        } else {
          set_env(out.environment, key, value.as<std::string>());
        }
      }
    } else if (env->is_sequence()) {
      for (std::size_t i = 0; i < env->size(); ++i) {
        const std::string item = env->at(i).as<std::string>();
        const auto eq = item.find('=');
        if (eq == std::string::npos) {
          const auto it = vars.find(item);
          if (it != vars.end()) set_env(out.environment, item, it->second);
        } else {
          set_env(out.environment, item.substr(0, eq), item.substr(eq + 1));
        }
      }
    } else if (!env->is_null()) {
      svc.fail("environment", "must be a map or a list of KEY=VALUE");
    }
  }

  if (auto deps = svc.optional_child("depends_on")) {
    if (deps->is_sequence()) {
      for (const std::string& d : strings_of(*deps)) out.depends_on.push_back({d, DependsCondition::kStarted});
    } else if (deps->is_map()) {
      for (const std::string& d : deps->keys()) {
        const config::Node dep = deps->child(d);
        Dependency dependency{d, DependsCondition::kStarted};
        const std::string cond = dep.get_or<std::string>("condition", "service_started");
        if (cond == "service_completed_successfully") {
          dependency.condition = DependsCondition::kCompletedSuccessfully;
        } else if (cond == "service_healthy") {
          dep.fail("condition", "service_healthy is not supported: the launcher runs no health checks");
        } else if (cond != "service_started") {
          dep.fail("condition", "unknown condition '" + cond + "'");
        }
        out.depends_on.push_back(dependency);
      }
    } else {
      svc.fail("depends_on", "must be a list or a map");
    }
  }
  if (svc.has("restart")) {
    const std::string text = svc.get<std::string>("restart");
    try {
      out.restart = parse_restart(text);
    } catch (const ComposeError& e) {
      svc.fail("restart", e.what());
    }
  }
  if (auto profiles = svc.optional_child("profiles")) out.profiles = strings_of(*profiles);
  if (svc.has("stop_signal")) out.stop_signal = parse_signal(svc, svc.get<std::string>("stop_signal"));
  if (svc.has("stop_grace_period")) {
    try {
      out.stop_grace_period_s = parse_duration_s(svc.get<std::string>("stop_grace_period"));
    } catch (const ComposeError& e) {
      svc.fail("stop_grace_period", e.what());
    }
  }
  out.working_dir = svc.get_or<std::string>("working_dir", "");
  return out;
}

bool path_has_prefix(const std::string& value, const std::string& from) {
  if (value.rfind(from, 0) != 0) return false;
  if (value.size() == from.size()) return true;
  return from.back() == '/' || value[from.size()] == '/';
}

std::string map_value(const std::string& value, const PathMap& map) {
  for (const auto& [from, to] : map.prefixes) {
    if (path_has_prefix(value, from)) return to + value.substr(from.size());
  }
  // --option=/path: map the part after the first '='.
  const auto eq = value.find('=');
  if (eq != std::string::npos && eq + 1 < value.size()) {
    const std::string tail = value.substr(eq + 1);
    for (const auto& [from, to] : map.prefixes) {
      if (path_has_prefix(tail, from)) return value.substr(0, eq + 1) + to + tail.substr(from.size());
    }
  }
  return value;
}

}  // namespace

std::string interpolate(std::string_view text, const VariableMap& vars, std::set<std::string>* unset_used) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c != '$') {
      out += c;
      continue;
    }
    if (i + 1 >= text.size()) bad_interpolation(text, "'$' at the end");
    const char n = text[i + 1];
    if (n == '$') {
      out += '$';
      ++i;
      continue;
    }
    if (name_start(n)) {
      std::size_t j = i + 1;
      while (j < text.size() && name_char(text[j])) ++j;
      const std::string name(text.substr(i + 1, j - i - 1));
      const auto it = vars.find(name);
      if (it != vars.end()) {
        out += it->second;
      } else if (unset_used) {
        unset_used->insert(name);
      }
      i = j - 1;
      continue;
    }
    if (n != '{') bad_interpolation(text, std::string("'$' followed by '") + n + "'");
    const std::size_t close = closing_brace(text, i + 1);
    const std::string_view body = text.substr(i + 2, close - i - 2);
    std::size_t k = 0;
    while (k < body.size() && name_char(body[k])) ++k;
    const std::string name(body.substr(0, k));
    if (name.empty() || !name_start(name[0])) bad_interpolation(text, "bad variable name in ${...}");
    const std::string_view rest = body.substr(k);
    const auto it = vars.find(name);
    const bool set = it != vars.end();
    const bool non_empty = set && !it->second.empty();
    if (rest.empty()) {
      if (set) {
        out += it->second;
      } else if (unset_used) {
        unset_used->insert(name);
      }
    } else if (rest.rfind(":-", 0) == 0) {
      out += non_empty ? it->second : interpolate(rest.substr(2), vars, unset_used);
    } else if (rest[0] == '-') {
      out += set ? it->second : interpolate(rest.substr(1), vars, unset_used);
    } else if (rest.rfind(":?", 0) == 0) {
      if (!non_empty) throw ComposeError("required variable " + name + " is missing a value: " +
                                         interpolate(rest.substr(2), vars, unset_used));
      out += it->second;
    } else if (rest[0] == '?') {
      if (!set) throw ComposeError("required variable " + name + " is missing a value: " +
                                   interpolate(rest.substr(1), vars, unset_used));
      out += it->second;
    } else {
      bad_interpolation(text, "unknown operator after ${" + name);
    }
    i = close;
  }
  return out;
}

std::vector<std::string> split_command(std::string_view command) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  for (std::size_t i = 0; i < command.size(); ++i) {
    const char c = command[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else if (c == '\'') {
      in_word = true;
      const std::size_t end = command.find('\'', i + 1);
      if (end == std::string_view::npos) throw ComposeError("unclosed single quote in command: " + std::string(command));
      word += command.substr(i + 1, end - i - 1);
      i = end;
    } else if (c == '"') {
      in_word = true;
      std::size_t j = i + 1;
      for (;; ++j) {
        if (j >= command.size()) throw ComposeError("unclosed double quote in command: " + std::string(command));
        if (command[j] == '"') break;
        if (command[j] == '\\' && j + 1 < command.size() &&
            (command[j + 1] == '"' || command[j + 1] == '\\' || command[j + 1] == '$' || command[j + 1] == '`')) {
          word += command[++j];
        } else {
          word += command[j];
        }
      }
      i = j;
    } else if (c == '\\') {
      in_word = true;
      if (i + 1 < command.size()) word += command[++i];
    } else {
      in_word = true;
      word += c;
    }
  }
  if (in_word) words.push_back(word);
  return words;
}

double parse_duration_s(std::string_view text) {
  if (text.empty()) throw ComposeError("empty duration");
  double total = 0.0;
  std::size_t i = 0;
  bool any = false;
  while (i < text.size()) {
    std::size_t j = i;
    while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.')) ++j;
    if (j == i) throw ComposeError("malformed duration '" + std::string(text) + "'");
    double value = 0.0;
    try {
      value = std::stod(std::string(text.substr(i, j - i)));
    } catch (const std::exception&) {
      throw ComposeError("malformed duration '" + std::string(text) + "'");
    }
    std::size_t k = j;
    while (k < text.size() && std::isalpha(static_cast<unsigned char>(text[k]))) ++k;
    const std::string unit(text.substr(j, k - j));
    double scale = 0.0;
    if (unit.empty() || unit == "s") scale = 1.0;
    else if (unit == "ms") scale = 1e-3;
    else if (unit == "us") scale = 1e-6;
    else if (unit == "m") scale = 60.0;
    else if (unit == "h") scale = 3600.0;
    else throw ComposeError("unknown duration unit '" + unit + "' in '" + std::string(text) + "'");
    if (unit.empty() && k != text.size()) throw ComposeError("malformed duration '" + std::string(text) + "'");
    total += value * scale;
    any = true;
    i = k;
  }
  if (!any || !std::isfinite(total)) throw ComposeError("malformed duration '" + std::string(text) + "'");
  return total;
}

RestartSpec parse_restart(std::string_view text) {
  if (text == "no" || text == "false") return {RestartMode::kNo, 0};
  if (text == "always") return {RestartMode::kAlways, 0};
  if (text == "unless-stopped") return {RestartMode::kUnlessStopped, 0};
  if (text == "on-failure") return {RestartMode::kOnFailure, 0};
  if (text.rfind("on-failure:", 0) == 0) {
    const std::string n(text.substr(11));
    if (!n.empty() && std::all_of(n.begin(), n.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }) &&
        n.size() < 9) {
      return {RestartMode::kOnFailure, std::stoi(n)};
    }
  }
  throw ComposeError("unknown restart policy '" + std::string(text) +
                     "' (expected no, always, on-failure[:N] or unless-stopped)");
}

std::string to_string(const RestartSpec& spec) {
  switch (spec.mode) {
    case RestartMode::kNo: return "no";
    case RestartMode::kAlways: return "always";
    case RestartMode::kUnlessStopped: return "unless-stopped";
    case RestartMode::kOnFailure:
      return spec.max_retries > 0 ? "on-failure:" + std::to_string(spec.max_retries) : "on-failure";
  }
  return "?";
}

const Service* ComposeFile::find(std::string_view name) const {
  for (const Service& s : services)
    if (s.name == name) return &s;
  return nullptr;
}

ComposeFile parse_compose(const std::string& text, const std::string& source, const VariableMap& vars,
                          const std::string& base_dir) {
  YAML::Node raw;
  try {
    raw = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw config::ConfigError(source, "", std::string("not valid YAML: ") + e.what());
  }
  if (!raw.IsMap()) throw config::ConfigError(source, "", "a compose file must be a map with 'services'");
  ComposeFile file;
  file.source = source;
  YAML::Node tree = interpolate_tree(raw, vars, &file.unset_variables, source, "");

  // Drop what only a container engine reads, keeping the rest strict.
  YAML::Node cleaned(YAML::NodeType::Map);
  for (const auto& kv : tree) {
    const std::string key = kv.first.as<std::string>();
    if (top_level_container_keys().count(key)) continue;
    if (key != "services") {
      cleaned[key] = kv.second;
      continue;
    }
    if (!kv.second.IsMap()) throw config::ConfigError(source, "services", "must be a map of services");
    YAML::Node services(YAML::NodeType::Map);
    for (const auto& s : kv.second) {
      const std::string name = s.first.as<std::string>();
      if (!s.second.IsMap()) throw config::ConfigError(source, "services." + name, "must be a map");
      YAML::Node svc(YAML::NodeType::Map);
      for (const auto& f : s.second) {
        const std::string field = f.first.as<std::string>();
        if (container_only_keys().count(field) || is_extension(field)) continue;
        svc[field] = f.second;
      }
      services[name] = svc;
    }
    cleaned[key] = services;
  }
  YAML::Emitter emitter;
  emitter << cleaned;
  const config::Node root = config::Node::parse(emitter.c_str(), source);
  (void)root.get_or<std::string>("version", "");
  const config::Node services = root.child("services");
  for (const std::string& name : services.keys()) {
    file.services.push_back(read_service(name, services.child(name), vars, base_dir));
  }
  root.reject_unknown_keys();
  for (const Service& s : file.services) {
    for (const Dependency& d : s.depends_on) {
      if (!file.find(d.service))
        throw ComposeError(source + ": services." + s.name + ".depends_on: unknown service '" + d.service + "'");
    }
  }
  return file;
}

ComposeFile load_compose(const std::string& path, const VariableMap& vars) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(path, "", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  return parse_compose(ss.str(), path, vars, dir);
}

VariableMap read_env_file(const std::string& path, bool must_exist) {
  VariableMap out;
  std::ifstream in(path);
  if (!in) {
    if (must_exist) throw ComposeError(path + ": cannot open the env file");
    return out;
  }
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    line = line.substr(first);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      throw ComposeError(path + ":" + std::to_string(number) + ": expected KEY=VALUE, got '" + line + "'");
    std::string key = line.substr(0, eq);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
    if (!valid_name(key)) throw ComposeError(path + ":" + std::to_string(number) + ": bad variable name '" + key + "'");
    std::string value = line.substr(eq + 1);
    if (value.size() >= 2 && ((value.front() == '"' && value.back() == '"') || (value.front() == '\'' && value.back() == '\''))) {
      value = value.substr(1, value.size() - 2);
    }
    out[key] = value;
  }
  return out;
}

std::vector<const Service*> select_services(const ComposeFile& file, const std::set<std::string>& profiles,
                                            const std::vector<std::string>& only) {
  auto enabled = [&](const Service& s) {
    if (s.profiles.empty()) return true;
    return std::any_of(s.profiles.begin(), s.profiles.end(), [&](const std::string& p) { return profiles.count(p) > 0; });
  };
  std::set<std::string> chosen;
  if (only.empty()) {
    for (const Service& s : file.services)
      if (enabled(s)) chosen.insert(s.name);
  } else {
    std::vector<std::string> todo = only;
    while (!todo.empty()) {
      const std::string name = todo.back();
      todo.pop_back();
      const Service* s = file.find(name);
      if (!s) throw ComposeError(file.source + ": no service named '" + name + "'");
      if (!chosen.insert(name).second) continue;
      for (const Dependency& d : s->depends_on) todo.push_back(d.service);
    }
  }
  std::vector<const Service*> out;
  for (const Service& s : file.services) {
    if (!chosen.count(s.name)) continue;
    for (const Dependency& d : s.depends_on) {
      const Service* dep = file.find(d.service);
      if (!chosen.count(d.service) || (only.empty() && !enabled(*dep)))
        throw ComposeError(file.source + ": service '" + s.name + "' depends on '" + d.service +
                           "', which is disabled by its profiles");
    }
    out.push_back(&s);
  }
  return out;
}

std::vector<const Service*> start_order(const std::vector<const Service*>& services) {
  std::vector<const Service*> order;
  std::set<std::string> placed;
  std::set<std::string> present;
  for (const Service* s : services) present.insert(s->name);
  while (order.size() < services.size()) {
    bool progress = false;
    for (const Service* s : services) {
      if (placed.count(s->name)) continue;
      const bool ready = std::all_of(s->depends_on.begin(), s->depends_on.end(), [&](const Dependency& d) {
        return placed.count(d.service) || !present.count(d.service);
      });
      if (ready) {
        order.push_back(s);
        placed.insert(s->name);
        progress = true;
        break;  // restart the scan so that ties keep file order
      }
    }
    if (!progress) {
      std::string cycle;
      for (const Service* s : services)
        if (!placed.count(s->name)) cycle += (cycle.empty() ? "" : ", ") + s->name;
      throw ComposeError("dependency cycle among services: " + cycle);
    }
  }
  return order;
}

Service map_paths(const Service& service, const PathMap& map, const std::function<bool(const std::string&)>& exists,
                  const std::function<std::vector<std::string>(const std::string&)>& list_subdirs) {
  Service out = service;
  for (std::size_t i = 1; i < out.argv.size(); ++i) out.argv[i] = map_value(out.argv[i], map);
  for (auto& kv : out.environment) kv.second = map_value(kv.second, map);
  if (!out.working_dir.empty()) out.working_dir = map_value(out.working_dir, map);
  if (map.bin_dirs.empty() || out.argv.empty()) return out;

  const std::string& exe = out.argv[0];
  std::string prefix = map.image_bin_dir;
  if (!prefix.empty() && prefix.back() != '/') prefix += '/';
  if (exe.rfind(prefix, 0) != 0 || exe.find('/', prefix.size()) != std::string::npos) {
    out.argv[0] = map_value(exe, map);  // not an installed executable: only the prefix rules
    return out;
  }
  const std::string name = exe.substr(prefix.size());
  for (const std::string& dir : map.bin_dirs) {
    if (exists(dir + "/" + name)) {
      out.argv[0] = dir + "/" + name;
      return out;
    }
    std::vector<std::string> found;
    for (const std::string& sub : list_subdirs(dir)) {
      if (exists(dir + "/" + sub + "/" + name)) found.push_back(dir + "/" + sub + "/" + name);
    }
    if (found.size() > 1)
      throw ComposeError("service '" + service.name + "': " + name + " found twice under " + dir + ": " + found[0] +
                         " and " + found[1]);
    if (found.size() == 1) {
      out.argv[0] = found[0];
      return out;
    }
  }
  std::string dirs;
  for (const std::string& d : map.bin_dirs) dirs += (dirs.empty() ? "" : ", ") + d;
  throw ComposeError("service '" + service.name + "': " + exe + " has no local executable " + name +
                     " in the bin dirs (" + dirs + ") or one folder below them; build it first");
}

Service map_paths(const Service& service, const PathMap& map) {
  auto exists = [](const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  auto subdirs = [](const std::string& d) {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(d, ec)) {
      if (entry.is_directory(ec)) out.push_back(entry.path().filename().string());
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  return map_paths(service, map, exists, subdirs);
}

std::pair<std::string, std::string> parse_mapping(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == text.size())
    throw ComposeError("expected FROM=TO, got '" + std::string(text) + "'");
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

}  // namespace orcamesh::launcher
