// A robot from a spec sheet runs every command with no extra flag: the integration step follows
// the robot (faultnav::integration_step_s), and --integration-step overrides it where it is stable.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "test_support.hpp"

namespace {

using faultnav::test::run_cli;
using faultnav::test::source_path;

const std::string kYoubot = " --robot " + source_path("robot/kuka_youbot_base_like.yaml");
const std::string kPaper = source_path("maps/paper.yaml");

TEST(CliRobots, YoubotRunsEveryCommandWithNoStepFlag) {
  const auto run = run_cli("run " + kPaper + kYoubot + " --faults 24 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_TRUE(nlohmann::json::parse(run.out).at("reached").get<bool>());
  const auto verify = run_cli("verify " + kPaper + kYoubot + " --faults none,13 --planner hybrid --quiet");
  EXPECT_EQ(verify.exit_code, 0) << verify.out;
  const auto out = std::filesystem::temp_directory_path() / "faultnav_cli_youbot_bench";
  const auto bench = run_cli("bench " + kPaper + kYoubot +
                             " --planners fuzzy,cRRT --faults 24 --runs 1 --time 2 --quiet --out " + out.string());
  ASSERT_EQ(bench.exit_code, 0) << bench.out;
  const auto rows = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  ASSERT_EQ(rows.size(), 2U);
  for (const auto& row : rows) {  // cRRT within its 2 s may or may not solve: it must run
    EXPECT_EQ(row.at("runs").get<int>(), 1) << row.dump();
    if (row.at("planner") == "fuzzy") {
      EXPECT_EQ(row.at("success_rate").get<double>(), 1.0) << row.dump();
    }
  }
}

TEST(CliRobots, IntegrationStepIsCheckedAgainstTheRobot) {
  const auto shorter = run_cli("run " + kPaper + kYoubot + " --faults 24 --integration-step 0.005 --json");
  ASSERT_EQ(shorter.exit_code, 0) << shorter.out;
  for (const std::string& command :
       {"run " + kPaper, "verify " + kPaper, "bench " + kPaper + " --runs 1 --faults none"}) {
    const auto refused = run_cli(command + kYoubot + " --integration-step 0.02");
    EXPECT_EQ(refused.exit_code, 2) << command << ": " << refused.out;
    EXPECT_NE(refused.out.find("--integration-step: integration step 0.02 s exceeds the stable RK4 step 0.009365 s"),
              std::string::npos)
        << command << ": " << refused.out;
  }
  // Set through --param, the message names that.
  const auto through_param = run_cli("run " + kPaper + kYoubot + " --param integration_step=0.02");
  EXPECT_EQ(through_param.exit_code, 2) << through_param.out;
  EXPECT_NE(through_param.out.find("--param integration_step: integration step 0.02 s exceeds"), std::string::npos)
      << through_param.out;
  // --param applies after the other flags: its step wins over --integration-step.
  const auto param_wins =
      run_cli("run " + kPaper + kYoubot + " --integration-step 0.005 --param integration_step=0.02");
  EXPECT_EQ(param_wins.exit_code, 2) << param_wins.out;
  EXPECT_NE(param_wins.out.find("--param integration_step: integration step 0.02 s exceeds"), std::string::npos)
      << param_wins.out;
  const auto param_stable =
      run_cli("run " + kPaper + kYoubot + " --faults 24 --integration-step 0.02 --param integration_step=0.005 --json");
  EXPECT_EQ(param_stable.exit_code, 0) << param_stable.out;
  const auto negative = run_cli("run " + kPaper + " --integration-step -1");
  EXPECT_EQ(negative.exit_code, 2) << negative.out;
  EXPECT_NE(negative.out.find("--integration-step"), std::string::npos) << negative.out;
}

// bench and fdi-sweep drive closed loops too: --plant-robot simulates another robot there.
TEST(CliRobots, BenchAndFdiSweepTakePlantRobot) {
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_cli_plant_robot";
  std::filesystem::create_directories(dir);
  std::ifstream in(source_path("robot/kuka_omnirob.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("mass_kg: 150.0"), 14, "mass_kg: 225.0");
  std::ofstream(dir / "heavier.yaml") << text;
  const auto time_to_goal = [&](const std::string& extra) {
    const auto out = dir / ("bench" + std::to_string(extra.size()));
    const auto r = run_cli("bench " + kPaper + " --planners fuzzy --faults none --runs 1 --time 2 --quiet --out " +
                           out.string() + extra);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return nlohmann::json::parse(std::ifstream(out / "summary.json"))[0].at("median_time_to_goal_s").get<double>();
  };
  EXPECT_GT(time_to_goal(" --plant-robot " + (dir / "heavier.yaml").string()), time_to_goal(""));
  const auto other_footprint = run_cli("fdi-sweep " + kPaper + " --hours 0.01 --fault-times 5 --quiet --plant-robot " +
                                       source_path("robot/heavy_agv.yaml"));
  EXPECT_EQ(other_footprint.exit_code, 2) << other_footprint.out;
  EXPECT_NE(other_footprint.out.find("--plant-robot"), std::string::npos) << other_footprint.out;
}

}  // namespace
