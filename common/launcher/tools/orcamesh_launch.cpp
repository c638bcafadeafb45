// orcamesh_launch: runs the services of a docker-compose file as local processes.
//
// The compose files under deploy/compose/ are what users deploy as containers; this runs the
// same files here, where no container engine runs, so that the tests run what users deploy.
// See common/launch/include/orcamesh/launcher/compose.hpp for what is read from a compose file.

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include <CLI/CLI.hpp>

#include "orcamesh/config/config.hpp"
#include "orcamesh/launcher/compose.hpp"
#include "orcamesh/launcher/supervisor.hpp"

extern char** environ;

namespace {

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~") == std::string::npos) return s;
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string absolute(const std::string& p) { return std::filesystem::absolute(p).lexically_normal().string(); }

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace orcamesh::launcher;

  CLI::App app{
      "orcamesh_launch: run the services of a docker-compose file as local processes, with the\n"
      "compose file's commands, environment, depends_on order and restart policies.\n"
      "Variables for ${VAR} interpolation come from the .env file beside the compose file (or\n"
      "--env-file), then the environment, then -e VAR=VALUE (later wins), as with docker-compose.\n"
      "Children inherit the launcher's environment plus their 'environment:' entries.\n"
      "Paths: an executable /usr/local/bin/NAME (where the image installs) is looked up in each\n"
      "--bin-dir DIR as DIR/NAME or DIR/*/NAME; --map FROM=TO rewrites path prefixes in arguments,\n"
      "environment values and working_dir (e.g. --map /etc/orcamesh=deploy)."};
  std::string compose_path;
  std::string env_file;
  std::vector<std::string> set_vars;
  std::vector<std::string> profiles;
  std::vector<std::string> bin_dirs;
  std::vector<std::string> maps;
  std::string image_bin_dir = "/usr/local/bin";
  std::string netns;
  std::string log_dir = "launch-logs";
  double duration_s = 0.0;
  std::string status_file;
  std::string exit_code_from;
  std::string label;
  bool dry_run = false;
  bool quiet = false;
  double backoff_initial_s = 0.1;
  double backoff_max_s = 10.0;
  std::vector<std::string> only;
  app.add_option("-f,--file", compose_path, "compose file")->required()->check(CLI::ExistingFile);
  app.add_option("--env-file", env_file, "variables file (default: .env beside the compose file, if any)");
  // One value per occurrence (repeat the option), so that service names after it stay services.
  app.add_option("-e,--env", set_vars, "VAR=VALUE for interpolation (overrides the environment)")->allow_extra_args(false);
  app.add_option("--profile", profiles, "enable services of this compose profile (repeatable)")->allow_extra_args(false);
  app.add_option("--bin-dir", bin_dirs, "local folder holding the image's executables (repeatable)")->allow_extra_args(false);
  app.add_option("--map", maps, "FROM=TO path prefix rewrite for arguments (repeatable)")->allow_extra_args(false);
  app.add_option("--image-bin-dir", image_bin_dir, "where the image installs executables")->capture_default_str();
  app.add_option("--netns", netns, "run every service inside the network namespace NAME (ip netns)");
  app.add_option("--log-dir", log_dir, "one log file per service, <dir>/<service>.log")->capture_default_str();
  app.add_option("--duration", duration_s, "stop everything after this many seconds (0 = run until signalled)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--status-file", status_file, "write per-service starts, restarts and exits as JSON at the end");
  app.add_option("--exit-code-from", exit_code_from, "stop everything when this service ends; return its exit code");
  app.add_option("--label", label, "prefix for event lines (default: the netns or the file name)");
  app.add_option("--backoff-initial", backoff_initial_s, "first restart delay, s")->capture_default_str();
  app.add_option("--backoff-max", backoff_max_s, "largest restart delay, s")->capture_default_str();
  app.add_flag("--dry-run", dry_run, "print the resolved services in start order and exit");
  app.add_flag("-q,--quiet", quiet, "no event lines");
  app.add_option("services", only, "run only these services and their dependencies");
  CLI11_PARSE(app, argc, argv);

  try {
    VariableMap vars;
    const std::string compose_dir = fs::path(compose_path).parent_path().string();
    if (env_file.empty()) {
      vars = read_env_file((compose_dir.empty() ? std::string(".") : compose_dir) + "/.env", false);
    } else {
      vars = read_env_file(env_file, true);
    }
    for (char** e = environ; e && *e; ++e) {
      const std::string kv(*e);
      const auto eq = kv.find('=');
      if (eq != std::string::npos) vars[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    for (const std::string& s : set_vars) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) throw ComposeError("-e expects VAR=VALUE, got '" + s + "'");
      vars[s.substr(0, eq)] = s.substr(eq + 1);
    }
    const ComposeFile file = load_compose(compose_path, vars);
    for (const std::string& v : file.unset_variables)
      std::cerr << "orcamesh_launch: warning: variable " << v << " is not set; using an empty string\n";

    PathMap map;
    map.image_bin_dir = image_bin_dir;
    for (const std::string& d : bin_dirs) {
      struct stat st {};
      if (::stat(d.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw ComposeError("--bin-dir " + d + ": not a folder");
      map.bin_dirs.push_back(absolute(d));
    }
    for (const std::string& m : maps) {
      auto [from, to] = parse_mapping(m);
      map.prefixes.emplace_back(from, absolute(to));
    }

    const std::set<std::string> profile_set(profiles.begin(), profiles.end());
    const std::vector<const Service*> order = start_order(select_services(file, profile_set, only));
    if (label.empty()) label = netns.empty() ? fs::path(compose_path).stem().string() : netns;

    std::vector<ProcessSpec> specs;
    if (!dry_run) fs::create_directories(log_dir);
    for (const Service* s : order) {
      const Service local = map_paths(*s, map);
      ProcessSpec p;
      p.name = local.name;
      p.argv = local.argv;
      p.environment = local.environment;
      p.depends_on = local.depends_on;
      p.restart = local.restart;
      p.stop_signal = local.stop_signal;
      p.stop_grace_period_s = local.stop_grace_period_s;
      p.working_dir = local.working_dir;
      p.log_path = absolute(log_dir + "/" + local.name + ".log");
      p.netns = netns;
      specs.push_back(p);
    }

    if (dry_run) {
      for (const ProcessSpec& p : specs) {
        std::cout << p.name << ":\n  restart: " << to_string(p.restart) << "\n";
        if (!p.depends_on.empty()) {
          std::cout << "  depends_on:";
          for (const Dependency& d : p.depends_on) std::cout << " " << d.service;
          std::cout << "\n";
        }
        for (const auto& [k, v] : p.environment) std::cout << "  env: " << k << "=" << shell_quote(v) << "\n";
        std::cout << "  command:";
        for (const std::string& a : p.argv) std::cout << " " << shell_quote(a);
        std::cout << "\n";
      }
      return 0;
    }

    SupervisorOptions options;
    options.backoff.initial_delay_s = backoff_initial_s;
    options.backoff.max_delay_s = backoff_max_s;
    if (duration_s > 0.0) options.duration_s = duration_s;
    options.exit_code_from = exit_code_from;
    options.verbose = !quiet;
    options.label = label;
    Supervisor supervisor(std::move(specs), options);
    supervisor.install_signal_handlers();
    const int rc = supervisor.run();
    if (!status_file.empty()) {
      std::ofstream out(status_file);
      out << supervisor.records_json() << "\n";
    }
    return rc;
  } catch (const orcamesh::config::ConfigError& e) {
    std::cerr << "orcamesh_launch: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "orcamesh_launch: " << e.what() << "\n";
    return 2;
  }
}
