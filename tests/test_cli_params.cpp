// `faultnav params` and `--param NAME=VALUE`: the parameter tables as users see and set them.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli_runner.hpp"
#include "test_support.hpp"

namespace {

using faultnav::test::CommandResult;
using faultnav::test::run_cli;
using faultnav::test::source_path;

nlohmann::json run_json(const std::string& args) {
  const CommandResult r = run_cli(args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  return nlohmann::json::parse(r.out.substr(r.out.find('{')));
}

TEST(CliParams, DocsParametersIsWhatParamsPrints) {
  const CommandResult r = run_cli("params");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out, faultnav::test::read_file(source_path("docs/parameters.md")))
      << "docs/parameters.md is stale: regenerate it with `faultnav params > docs/parameters.md`";
}

TEST(CliParams, JsonListsEveryTableEntryOnceWithItsRobotsDefault) {
  const CommandResult omnirob = run_cli("params --json");
  ASSERT_EQ(omnirob.exit_code, 0) << omnirob.out;
  const auto entries = nlohmann::json::parse(omnirob.out);
  // RunOptions 11, FdiParameters 4, ControllerParameters 28, SafetyParameters 6, HybridOptions 8,
  // RouteTracking 6, RouteParameters 26.
  ASSERT_EQ(entries.size(), 89U);
  std::set<std::string> names;
  for (const auto& e : entries) {
    const auto name = e["ompl_name"].get<std::string>();
    if (!name.empty()) {
      EXPECT_TRUE(names.insert(name).second) << name << " twice";
    }
  }
  EXPECT_EQ(names.size(), 88U);  // all but the goal tolerance, which is the goal region's
  const CommandResult agv = run_cli("params --json --robot " + source_path("robot/heavy_agv.yaml"));
  ASSERT_EQ(agv.exit_code, 0) << agv.out;
  const auto scaled = nlohmann::json::parse(agv.out);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string name = entries[i]["name"].get<std::string>();
    if (name == "influence_range_m") {
      EXPECT_GT(scaled[i]["value"].get<double>(), entries[i]["value"].get<double>());
    }
    if (name == "tracking.arrival_tolerance_m") {
      EXPECT_EQ(scaled[i]["value"], entries[i]["value"]);  // as tuned
    }
  }
}

TEST(CliParams, ParamSetsAValueOverTheFlags) {
  const std::string map = source_path("maps/paper.yaml");
  const auto base = run_json("run " + map + " --faults 24");
  const auto wider = run_json("run " + map + " --faults 24 --param influence_range=1.2");
  EXPECT_NE(base["path_length_m"], wider["path_length_m"]);
  // The flag gives d_o = 1.2 too: the same run.
  const auto flag = run_json("run " + map + " --faults 24 --influence-range 1.2");
  EXPECT_EQ(flag["path_length_m"], wider["path_length_m"]);
  // Without the FDI the controller knows the faults from the start: nothing is detected.
  const auto known = run_json("run " + map + " --faults 24 --param use_fdi=false");
  EXPECT_EQ(known["path_length_m"], run_json("run " + map + " --faults 24 --no-fdi")["path_length_m"]);
}

TEST(CliParams, VerifySetsParamsOnEveryCase) {
  const std::string map = source_path("maps/paper.yaml");
  const auto cases = [&](const std::string& extra) {
    const CommandResult r = run_cli("verify " + map + " --faults 24 --json --quiet " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return nlohmann::json::parse(r.out.substr(r.out.find('[')));
  };
  const auto base = cases("");
  const auto wider = cases("--param influence_range=1.2");
  ASSERT_EQ(base.size(), 1U);
  ASSERT_EQ(wider.size(), 1U);
  EXPECT_TRUE(wider[0]["passed"].get<bool>());
  EXPECT_NE(base[0]["path_length_m"], wider[0]["path_length_m"]);
  const CommandResult bad = run_cli("verify " + map + " --faults 24 --param use_fdi=2");
  EXPECT_EQ(bad.exit_code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--param: use_fdi must be true or false"), std::string::npos) << bad.out;
}

TEST(CliParams, BadParamsExitTwoNamingTheParameter) {
  const std::string map = source_path("maps/paper.yaml");
  for (const auto& [args, message] :
       {std::pair{"--param nope=1", "'nope' is not a parameter"},
        std::pair{"--param influence_range=-1", "influence_range must be a number in (0, inf), got '-1'"},
        std::pair{"--param influence_range=nan", "influence_range must be a number"},
        std::pair{"--param use_fdi=2", "use_fdi must be true or false"},
        std::pair{"--param route_tree_samples=1.5", "route_tree_samples must be"},
        std::pair{"--param influence_range", "must be NAME=VALUE"}}) {
    const CommandResult r = run_cli("run " + map + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << ": " << r.out;
  }
}

}  // namespace
