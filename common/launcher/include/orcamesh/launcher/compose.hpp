#pragma once
// Reading docker-compose files for the local launcher (orcamesh_launch).
//
// The launcher runs the services of the SAME compose files that users deploy as containers,
// as local processes. This header is the DDS-free part: variable interpolation exactly as
// docker-compose 1.29 does it, command splitting, the service model, profile selection,
// dependency order and the explicit mapping from the image's paths to local paths.
//
// What is read from a service (everything else the launcher cannot honour is rejected, so a
// compose file never silently means something different locally than in a container):
//   command, entrypoint      argv = entrypoint + command (string form split like a POSIX shell)
//   environment, env_file    map or list "K=V"/"K"; env_file lines KEY=VALUE
//   depends_on               list, or map with condition service_started |
//                            service_completed_successfully (service_healthy is refused:
//                            the launcher runs no health checks)
//   restart                  no | always | on-failure[:N] | unless-stopped
//   profiles                 a service with profiles runs only when one is selected
//   stop_signal              SIGTERM (default), SIGINT, SIGKILL, SIGHUP, SIGQUIT, SIGUSR1/2
//   stop_grace_period        compose duration ("10s", "1m30s", "500ms"); default 10 s
//   working_dir              mapped like command arguments
// Container-only keys (image, build, network_mode, networks, ipc, shm_size, volumes, ulimits,
// user, cap_add, cap_drop, security_opt, read_only, tmpfs, ...) are accepted and ignored: they
// describe the container (its namespaces, identity, privileges, filesystem), and a local
// process has the host's: it runs as the user who starts the launcher, with that user's
// privileges and limits, in the launcher's namespaces (--netns for another network namespace).
// Keys starting with "x-" are compose extensions and are ignored at every level.

#include <csignal>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace orcamesh::launcher {

/// Variables for interpolation, by name.
using VariableMap = std::map<std::string, std::string>;

/// Thrown for bad compose input; what() names the file and, where there is one, the key.
class ComposeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Compose interpolation of one value:
///   $$ -> $;  $VAR, ${VAR} -> value or "" when unset;
///   ${VAR:-default} -> default when VAR is unset or empty;  ${VAR-default} -> when unset;
///   ${VAR:?message} -> error when unset or empty;  ${VAR?message} -> error when unset.
/// Defaults and messages are themselves interpolated. Names are [A-Za-z_][A-Za-z0-9_]*.
/// `unset_used`, when given, receives the names of unset variables used without a default
/// (compose warns about them; the launcher does too).
/// Throws ComposeError for ${VAR:?..}/${VAR?..} failures and malformed expressions.
std::string interpolate(std::string_view text, const VariableMap& vars,
                        std::set<std::string>* unset_used = nullptr);

/// Splits a command string into words as a POSIX shell (and Python's shlex, which compose
/// uses) would, without expansion: single quotes literal, double quotes with \" \\ \$ \`
/// escapes, backslash escapes outside quotes. Throws ComposeError on an unclosed quote.
std::vector<std::string> split_command(std::string_view command);

/// Parses a compose duration: a sequence of <number><unit>, unit in h m s ms us; a bare
/// number means seconds. Throws ComposeError when malformed or negative.
double parse_duration_s(std::string_view text);

enum class RestartMode { kNo, kAlways, kOnFailure, kUnlessStopped };

/// A restart policy. max_retries applies to on-failure only; 0 means unlimited.
struct RestartSpec {
  RestartMode mode = RestartMode::kNo;
  int max_retries = 0;
  bool operator==(const RestartSpec&) const = default;
};
/// "no" | "always" | "on-failure" | "on-failure:N" | "unless-stopped"; throws otherwise.
RestartSpec parse_restart(std::string_view text);
std::string to_string(const RestartSpec& spec);

enum class DependsCondition { kStarted, kCompletedSuccessfully };

struct Dependency {
  std::string service;
  DependsCondition condition = DependsCondition::kStarted;
};

/// One service, interpolated, with its environment in file order.
struct Service {
  std::string name;
  std::vector<std::string> argv;  ///< entrypoint + command; never empty after parsing
  std::vector<std::pair<std::string, std::string>> environment;
  std::vector<Dependency> depends_on;
  RestartSpec restart;
  std::vector<std::string> profiles;
  int stop_signal = SIGTERM;
  double stop_grace_period_s = 10.0;
  std::string working_dir;  ///< "" = the launcher's working directory
};

struct ComposeFile {
  std::string source;
  std::vector<Service> services;  ///< in file order
  std::set<std::string> unset_variables;  ///< used without default while interpolating
  const Service* find(std::string_view name) const;
};

/// Parses compose text. `source` names it in errors; `base_dir` resolves env_file paths.
/// Throws ComposeError (bad interpolation, unsupported values, cycles are checked later) or
/// orcamesh::config::ConfigError (missing, malformed or unknown keys, with the key path).
ComposeFile parse_compose(const std::string& text, const std::string& source, const VariableMap& vars,
                          const std::string& base_dir = ".");
/// Loads a file; env_file paths are relative to the file's directory, as compose does.
ComposeFile load_compose(const std::string& path, const VariableMap& vars);

/// Reads a compose .env file: KEY=VALUE lines, '#' comments and blank lines skipped, values
/// taken literally (surrounding single or double quotes removed). Throws ComposeError naming
/// the line when a line has no '=' or a bad name. A missing file gives an empty map when
/// `must_exist` is false.
VariableMap read_env_file(const std::string& path, bool must_exist = true);

/// The enabled services: those without profiles, those with a profile in `profiles`, and,
/// if `only` is not empty, only those named plus everything they depend on (as
/// `docker-compose up SERVICE` does). Throws ComposeError naming an unknown service, or a
/// dependency that exists but is disabled by its profiles.
std::vector<const Service*> select_services(const ComposeFile& file, const std::set<std::string>& profiles,
                                            const std::vector<std::string>& only = {});

/// A start order in which every service comes after its dependencies; ties keep file order.
/// Throws ComposeError naming the services of a dependency cycle.
std::vector<const Service*> start_order(const std::vector<const Service*>& services);

/// The explicit mapping from paths inside the image to local paths.
///   bin_dirs: an argv[0] that is `image_bin_dir/NAME` (the image installs every executable
///             to /usr/local/bin) becomes the first existing `DIR/NAME` or `DIR/*/NAME` over
///             bin_dirs in order (a CMake build puts services/<x>/NAME one level down);
///             no match is an error, as is a match in two subfolders of the same DIR.
///   prefixes: every argument, working_dir and environment value that starts with FROM
///             (at a path boundary) gets FROM replaced by TO, first matching rule wins, e.g.
///             /etc/orcamesh=deploy (the image copies deploy/ to /etc/orcamesh).
/// With no bin_dirs, argv[0] is left alone (and found through PATH if it has no '/').
struct PathMap {
  std::string image_bin_dir = "/usr/local/bin";
  std::vector<std::string> bin_dirs;
  std::vector<std::pair<std::string, std::string>> prefixes;
};

/// Applies a PathMap to a service. `exists` tells whether a regular executable file exists
/// (injected so tests need no file system); `list_subdirs` lists a directory's subfolders.
/// Throws ComposeError naming the service when argv[0] cannot be mapped.
Service map_paths(const Service& service, const PathMap& map,
                  const std::function<bool(const std::string&)>& exists,
                  const std::function<std::vector<std::string>(const std::string&)>& list_subdirs);

/// The same with the real file system.
Service map_paths(const Service& service, const PathMap& map);

/// Parses "FROM=TO" (both non-empty); throws ComposeError otherwise.
std::pair<std::string, std::string> parse_mapping(std::string_view text);

}  // namespace orcamesh::launcher
