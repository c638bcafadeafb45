#include "orcamesh/launcher/compose.hpp"

#include <gtest/gtest.h>

#include <set>

#include "orcamesh/config/config.hpp"

namespace orcamesh::launcher {
namespace {

using Strings = std::vector<std::string>;

TEST(Interpolate, BracedAndBareVariablesAreReplaced) {
  const VariableMap vars = {{"DRONE", "drone2"}, {"N", "7"}};
  EXPECT_EQ(interpolate("rt/${DRONE}/odometry", vars), "rt/drone2/odometry");
  EXPECT_EQ(interpolate("$DRONE-$N", vars), "drone2-7");
}

TEST(Interpolate, DoubleDollarIsALiteralDollar) {
  EXPECT_EQ(interpolate("cost $$5 and $${X}", {}), "cost $5 and ${X}");
}

TEST(Interpolate, ColonDashDefaultAppliesWhenUnsetOrEmpty) {
  const VariableMap vars = {{"EMPTY", ""}, {"SET", "v"}};
  EXPECT_EQ(interpolate("${UNSET:-d}", vars), "d");
  EXPECT_EQ(interpolate("${EMPTY:-d}", vars), "d");
  EXPECT_EQ(interpolate("${SET:-d}", vars), "v");
}

TEST(Interpolate, DashDefaultAppliesOnlyWhenUnset) {
  const VariableMap vars = {{"EMPTY", ""}};
  EXPECT_EQ(interpolate("${UNSET-d}", vars), "d");
  EXPECT_EQ(interpolate("[${EMPTY-d}]", vars), "[]");
}

TEST(Interpolate, DefaultIsItselfInterpolated) {
  const VariableMap vars = {{"HOST", "10.77.0.1"}};
  EXPECT_EQ(interpolate("${SERVER:-${HOST}:11811}", vars), "10.77.0.1:11811");
}

TEST(Interpolate, RequiredVariableMissingThrowsWithItsMessage) {
  try {
    (void)interpolate("${DRONE:?set DRONE to the drone id}", {});
    FAIL() << "expected ComposeError";
  } catch (const ComposeError& e) {
    EXPECT_NE(std::string(e.what()).find("DRONE"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("set DRONE to the drone id"), std::string::npos);
  }
  EXPECT_THROW((void)interpolate("${E:?x}", {{"E", ""}}), ComposeError);
  EXPECT_EQ(interpolate("${E?x}", {{"E", ""}}), "");
}

TEST(Interpolate, UnsetWithoutDefaultIsEmptyAndReported) {
  std::set<std::string> unset;
  EXPECT_EQ(interpolate("a${NOPE}b$ALSO_NOT", {}, &unset), "ab");
  EXPECT_EQ(unset, (std::set<std::string>{"ALSO_NOT", "NOPE"}));
}

TEST(Interpolate, MalformedExpressionsThrow) {
  EXPECT_THROW((void)interpolate("price $", {}), ComposeError);
  EXPECT_THROW((void)interpolate("${UNCLOSED", {}), ComposeError);
  EXPECT_THROW((void)interpolate("${1BAD}", {}), ComposeError);
  EXPECT_THROW((void)interpolate("$-x", {}), ComposeError);
  EXPECT_THROW((void)interpolate("${A+b}", {}), ComposeError);
}

TEST(SplitCommand, QuotesAndEscapesFollowPosixShellRules) {
  EXPECT_EQ(split_command("a  b\tc"), (Strings{"a", "b", "c"}));
  EXPECT_EQ(split_command("say 'hello world' \"a \\\"q\\\" $x\" back\\ slash"),
            (Strings{"say", "hello world", "a \"q\" $x", "back slash"}));
  EXPECT_EQ(split_command("x '' y"), (Strings{"x", "", "y"}));
  EXPECT_EQ(split_command("--k='v w'"), (Strings{"--k=v w"}));
  EXPECT_TRUE(split_command("   ").empty());
}

TEST(SplitCommand, UnclosedQuoteThrows) {
  EXPECT_THROW((void)split_command("a 'b"), ComposeError);
  EXPECT_THROW((void)split_command("a \"b"), ComposeError);
}

TEST(Duration, ComposeDurationsConvertToSeconds) {
  EXPECT_DOUBLE_EQ(parse_duration_s("10s"), 10.0);
  EXPECT_DOUBLE_EQ(parse_duration_s("1m30s"), 90.0);
  EXPECT_DOUBLE_EQ(parse_duration_s("500ms"), 0.5);
  EXPECT_DOUBLE_EQ(parse_duration_s("2"), 2.0);
  EXPECT_DOUBLE_EQ(parse_duration_s("1h"), 3600.0);
  EXPECT_THROW((void)parse_duration_s("10 parsecs"), ComposeError);
  EXPECT_THROW((void)parse_duration_s(""), ComposeError);
  EXPECT_THROW((void)parse_duration_s("-1s"), ComposeError);
}

TEST(Restart, PoliciesParseAndPrintBack) {
  EXPECT_EQ(parse_restart("no"), (RestartSpec{RestartMode::kNo, 0}));
  EXPECT_EQ(parse_restart("always"), (RestartSpec{RestartMode::kAlways, 0}));
  EXPECT_EQ(parse_restart("unless-stopped"), (RestartSpec{RestartMode::kUnlessStopped, 0}));
  EXPECT_EQ(parse_restart("on-failure"), (RestartSpec{RestartMode::kOnFailure, 0}));
  EXPECT_EQ(parse_restart("on-failure:5"), (RestartSpec{RestartMode::kOnFailure, 5}));
  EXPECT_EQ(to_string(parse_restart("on-failure:5")), "on-failure:5");
  EXPECT_THROW((void)parse_restart("sometimes"), ComposeError);
  EXPECT_THROW((void)parse_restart("on-failure:x"), ComposeError);
}

const char* kDrone = R"(
x-common: &common
  image: orcamesh:latest
  network_mode: host
  ipc: host
services:
  detector:
    <<: *common
    command: ["/usr/local/bin/orcamesh_detector", "--drone", "${DRONE:?set DRONE}", "--config", "/etc/orcamesh/d.yaml"]
    environment:
      FASTRTPS_DEFAULT_PROFILES_FILE: /etc/orcamesh/qos/mesh.xml
      PASS_THROUGH:
    restart: on-failure
  estimator:
    image: orcamesh:latest
    command: /usr/local/bin/orcamesh_estimator --drone ${DRONE} --name 'two words'
    environment:
      - LEVEL=${LEVEL:-info}
    depends_on: [detector]
    restart: always
    stop_grace_period: 3s
    stop_signal: SIGINT
  avoidance:
    image: orcamesh:latest
    command: ["/usr/local/bin/orcamesh_avoidance"]
    depends_on:
      estimator:
        condition: service_started
  extra:
    image: orcamesh:latest
    command: ["true"]
    profiles: [debug]
)";

TEST(ParseCompose, ServicesCommandsEnvironmentAndPoliciesAreRead) {
  const ComposeFile f = parse_compose(kDrone, "drone.yaml", {{"DRONE", "drone3"}, {"PASS_THROUGH", "p"}});
  ASSERT_EQ(f.services.size(), 4u);
  const Service* det = f.find("detector");
  ASSERT_NE(det, nullptr);
  EXPECT_EQ(det->argv, (Strings{"/usr/local/bin/orcamesh_detector", "--drone", "drone3", "--config", "/etc/orcamesh/d.yaml"}));
  ASSERT_EQ(det->environment.size(), 2u);
  EXPECT_EQ(det->environment[0], (std::pair<std::string, std::string>{"FASTRTPS_DEFAULT_PROFILES_FILE", "/etc/orcamesh/qos/mesh.xml"}));
  EXPECT_EQ(det->environment[1], (std::pair<std::string, std::string>{"PASS_THROUGH", "p"}));
  EXPECT_EQ(det->restart, (RestartSpec{RestartMode::kOnFailure, 0}));

  const Service* est = f.find("estimator");
  ASSERT_NE(est, nullptr);
  EXPECT_EQ(est->argv, (Strings{"/usr/local/bin/orcamesh_estimator", "--drone", "drone3", "--name", "two words"}));
  EXPECT_EQ(est->environment, (std::vector<std::pair<std::string, std::string>>{{"LEVEL", "info"}}));
  ASSERT_EQ(est->depends_on.size(), 1u);
  EXPECT_EQ(est->depends_on[0].service, "detector");
  EXPECT_EQ(est->stop_signal, SIGINT);
  EXPECT_DOUBLE_EQ(est->stop_grace_period_s, 3.0);
  EXPECT_EQ(f.find("avoidance")->depends_on[0].service, "estimator");
  EXPECT_EQ(f.find("extra")->profiles, (Strings{"debug"}));
}

TEST(ParseCompose, ContainerConfinementKeysAreReadAsTheContainersAndDoNotChangeTheProcess) {
  // deploy/compose's confinement: user, capabilities, no-new-privileges, read-only root, tmpfs,
  // limits, one IPC and network namespace per project, the project's network. A local process
  // runs as the user who starts the launcher, in that user's namespaces: nothing to apply.
  const char* text = R"(
x-confined: &confined
  user: "10001:10001"
  read_only: true
  tmpfs: [/tmp]
  cap_drop: [ALL]
  security_opt: [no-new-privileges:true]
  ulimits:
    rtprio: 20
    nice: 25
services:
  owner:
    <<: *confined
    ipc: shareable
    shm_size: 128m
    networks:
      mesh:
        ipv4_address: ${ADDR:-}
    command: ["/usr/local/bin/orcamesh_detector", "--drone", "drone1"]
  member:
    <<: *confined
    ipc: "service:owner"
    network_mode: "service:owner"
    command: ["/usr/local/bin/orcamesh_estimator"]
    depends_on: [owner]
networks:
  mesh:
    name: ${NET:-orcamesh}
    external: true
)";
  const ComposeFile f = parse_compose(text, "confined.yaml", {});
  ASSERT_EQ(f.services.size(), 2u);
  EXPECT_EQ(f.find("owner")->argv, (Strings{"/usr/local/bin/orcamesh_detector", "--drone", "drone1"}));
  EXPECT_TRUE(f.find("owner")->environment.empty());
  EXPECT_EQ(f.find("member")->argv, (Strings{"/usr/local/bin/orcamesh_estimator"}));
  ASSERT_EQ(f.find("member")->depends_on.size(), 1u);
  EXPECT_EQ(f.find("member")->depends_on[0].service, "owner");
}

TEST(ParseCompose, MissingRequiredVariableNamesTheKey) {
  try {
    (void)parse_compose(kDrone, "drone.yaml", {});
    FAIL() << "expected ComposeError";
  } catch (const ComposeError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("services.detector.command[2]"), std::string::npos) << what;
    EXPECT_NE(what.find("set DRONE"), std::string::npos) << what;
  }
}

TEST(ParseCompose, UnknownServiceKeyIsRejectedWithItsPath) {
  const char* text = "services:\n  a:\n    command: [x]\n    restrat: always\n";
  try {
    (void)parse_compose(text, "c.yaml", {});
    FAIL() << "expected ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "services.a.restrat");
  }
}

TEST(ParseCompose, AKeyThatIsAListIsAComposeErrorWithItsPath) {
  // Regression (tests/fuzz, fuzz_compose): yaml-cpp's BadConversion escaped instead.
  try {
    (void)parse_compose("services:\n  ? [a, b]\n  : {command: [x]}\n", "c.yaml", {});
    FAIL() << "expected ComposeError";
  } catch (const ComposeError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("c.yaml: services: a key must be a plain value"), std::string::npos) << what;
  }
}

TEST(ParseCompose, AnAliasInsideItsOwnAnchorIsAComposeErrorNotAStackOverflow) {
  // Regression (tests/fuzz, fuzz_compose): the cycle yaml-cpp builds recursed forever.
  EXPECT_THROW((void)parse_compose("services:\n  a: &x\n    command: [x]\n    x-self: *x\n    b: *x\n", "c.yaml", {}),
               ComposeError);
}

TEST(ParseCompose, BadRestartPolicyAndHealthConditionAreRejected) {
  EXPECT_THROW((void)parse_compose("services:\n  a:\n    command: [x]\n    restart: maybe\n", "c", {}),
               config::ConfigError);
  EXPECT_THROW((void)parse_compose("services:\n  a:\n    command: [x]\n  b:\n    command: [y]\n"
                                   "    depends_on:\n      a:\n        condition: service_healthy\n",
                                   "c", {}),
               config::ConfigError);
}

TEST(ParseCompose, ServiceWithoutCommandIsRejected) {
  EXPECT_THROW((void)parse_compose("services:\n  a:\n    image: x\n", "c", {}), config::ConfigError);
}

TEST(ParseCompose, UnknownDependencyIsRejected) {
  EXPECT_THROW((void)parse_compose("services:\n  a:\n    command: [x]\n    depends_on: [ghost]\n", "c", {}),
               ComposeError);
}

TEST(ParseCompose, EntrypointIsPrependedToCommand) {
  const ComposeFile f =
      parse_compose("services:\n  a:\n    entrypoint: [/bin/sh, -c]\n    command: 'echo hi'\n", "c", {});
  EXPECT_EQ(f.services[0].argv, (Strings{"/bin/sh", "-c", "echo", "hi"}));
}

TEST(SelectServices, ProfilesGateServices) {
  const ComposeFile f = parse_compose(kDrone, "drone.yaml", {{"DRONE", "drone1"}});
  EXPECT_EQ(select_services(f, {}).size(), 3u);
  EXPECT_EQ(select_services(f, {"debug"}).size(), 4u);
}

TEST(SelectServices, NamedServicesBringTheirDependencies) {
  const ComposeFile f = parse_compose(kDrone, "drone.yaml", {{"DRONE", "drone1"}});
  const auto chosen = select_services(f, {}, {"estimator"});
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_EQ(chosen[0]->name, "detector");
  EXPECT_EQ(chosen[1]->name, "estimator");
  EXPECT_THROW((void)select_services(f, {}, {"nope"}), ComposeError);
}

TEST(SelectServices, DependencyDisabledByProfileIsAnError) {
  const ComposeFile f = parse_compose(
      "services:\n  a:\n    command: [x]\n    profiles: [p]\n  b:\n    command: [y]\n    depends_on: [a]\n", "c", {});
  EXPECT_THROW((void)select_services(f, {}), ComposeError);
  EXPECT_EQ(select_services(f, {"p"}).size(), 2u);
}

TEST(StartOrder, DependenciesComeFirstAndTiesKeepFileOrder) {
  const ComposeFile f = parse_compose(
      "services:\n"
      "  monitor:\n    command: [m]\n    depends_on: [sim]\n"
      "  logger:\n    command: [l]\n"
      "  sim:\n    command: [s]\n    depends_on: [discovery]\n"
      "  discovery:\n    command: [d]\n",
      "c", {});
  const auto order = start_order(select_services(f, {}));
  Strings names;
  for (const Service* s : order) names.push_back(s->name);
  EXPECT_EQ(names, (Strings{"logger", "discovery", "sim", "monitor"}));
}

TEST(StartOrder, CycleIsReportedWithItsServices) {
  const ComposeFile f = parse_compose(
      "services:\n  a:\n    command: [x]\n    depends_on: [b]\n  b:\n    command: [y]\n    depends_on: [a]\n"
      "  c:\n    command: [z]\n",
      "c", {});
  try {
    (void)start_order(select_services(f, {}));
    FAIL() << "expected ComposeError";
  } catch (const ComposeError& e) {
    EXPECT_NE(std::string(e.what()).find("a, b"), std::string::npos) << e.what();
  }
}

TEST(MapPaths, InstalledExecutableIsFoundInBinDirOrOneFolderBelow) {
  Service s;
  s.name = "detector";
  s.argv = {"/usr/local/bin/orcamesh_detector", "--config", "/etc/orcamesh/drone.yaml", "--x=/etc/orcamesh/q.xml",
            "/etc/orcamesh2/keep"};
  s.environment = {{"FASTRTPS_DEFAULT_PROFILES_FILE", "/etc/orcamesh/qos/mesh.xml"}};
  PathMap map;
  map.bin_dirs = {"/b/empty", "/b/build"};
  map.prefixes = {{"/etc/orcamesh", "/repo/deploy"}};
  const std::set<std::string> files = {"/b/build/services/detector/orcamesh_detector"};
  auto exists = [&](const std::string& p) { return files.count(p) > 0; };
  auto subdirs = [](const std::string& d) {
    if (d == "/b/build") return Strings{"common", "services/detector"};
    return Strings{};
  };
  const Service out = map_paths(s, map, exists, subdirs);
  EXPECT_EQ(out.argv, (Strings{"/b/build/services/detector/orcamesh_detector", "--config", "/repo/deploy/drone.yaml",
                               "--x=/repo/deploy/q.xml", "/etc/orcamesh2/keep"}));
  EXPECT_EQ(out.environment[0].second, "/repo/deploy/qos/mesh.xml");
}

TEST(MapPaths, MissingOrAmbiguousExecutableThrowsNamingTheService) {
  Service s;
  s.name = "estimator";
  s.argv = {"/usr/local/bin/orcamesh_estimator"};
  PathMap map;
  map.bin_dirs = {"/b"};
  auto none = [](const std::string&) { return false; };
  auto subdirs = [](const std::string&) { return Strings{"x", "y"}; };
  try {
    (void)map_paths(s, map, none, subdirs);
    FAIL() << "expected ComposeError";
  } catch (const ComposeError& e) {
    EXPECT_NE(std::string(e.what()).find("estimator"), std::string::npos);
  }
  auto both = [](const std::string& p) { return p == "/b/x/orcamesh_estimator" || p == "/b/y/orcamesh_estimator"; };
  EXPECT_THROW((void)map_paths(s, map, both, subdirs), ComposeError);
}

TEST(MapPaths, OtherExecutablesAreLeftForPath) {
  Service s;
  s.name = "discovery";
  s.argv = {"fastdds", "discovery", "-i", "0"};
  PathMap map;
  map.bin_dirs = {"/b"};
  const Service out = map_paths(s, map, [](const std::string&) { return false; },
                                [](const std::string&) { return Strings{}; });
  EXPECT_EQ(out.argv, s.argv);
}

TEST(ParseMapping, RequiresBothSides) {
  EXPECT_EQ(parse_mapping("/etc/orcamesh=deploy"), (std::pair<std::string, std::string>{"/etc/orcamesh", "deploy"}));
  EXPECT_THROW((void)parse_mapping("=x"), ComposeError);
  EXPECT_THROW((void)parse_mapping("x="), ComposeError);
  EXPECT_THROW((void)parse_mapping("x"), ComposeError);
}

}  // namespace
}  // namespace orcamesh::launcher
