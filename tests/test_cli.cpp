// Runs the faultnav binary as a user would and checks its output and exit codes.

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "faultnav/scene/scenario.hpp"
#include "test_support.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using faultnav::test::CommandResult;
using faultnav::test::shell;
CommandResult run(const std::string& args) {
  return faultnav::test::run_cli(args);
}

TEST(Cli, FaultsJsonListsAllSixteenSets) {
  const auto r = run("faults --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto sets = nlohmann::json::parse(r.out);
  ASSERT_EQ(sets.size(), 16U);
  int controllable = 0;
  for (const auto& s : sets) {
    const auto failed = s.at("failed").get<std::vector<int>>();
    const auto state = s.at("state").get<std::string>();
    if (s.at("controllable").get<bool>()) ++controllable;
    if (failed.size() >= 3) {
      EXPECT_EQ(state, "S6");
      EXPECT_FALSE(s.at("controllable").get<bool>());
    }
    if (failed == std::vector<int>{1, 2} || failed == std::vector<int>{3, 4}) {
      EXPECT_EQ(state, "S3");
    }
    if (failed == std::vector<int>{2, 3} || failed == std::vector<int>{1, 4}) {
      EXPECT_EQ(state, "S4");
    }
    if (failed == std::vector<int>{1, 3} || failed == std::vector<int>{2, 4}) {
      EXPECT_EQ(state, "S5");
    }
  }
  EXPECT_EQ(controllable, 11);
}

TEST(Cli, FaultsTableIsReadable) {
  const auto r = run("faults");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("S5"), std::string::npos);
  EXPECT_NE(r.out.find("diagonal pair"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run("faults --no-such-flag").exit_code, 2);
  EXPECT_EQ(run("no-such-command").exit_code, 2);
  EXPECT_EQ(run("").exit_code, 2);
  const auto missing = run("faults --robot /nonexistent.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.out.find("/nonexistent.yaml"), std::string::npos);
}

std::string source(const std::string& relative) {
  return std::string(FAULTNAV_SOURCE_DIR) + "/" + relative;
}

TEST(Cli, CheckPaperMap) {
  const auto r = run("check " + source("maps/paper.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("valid").get<bool>());
  EXPECT_EQ(j.at("obstacles").size(), 4U);
  EXPECT_EQ(j.at("triangles").get<int>(), 48);
  EXPECT_GT(j.at("missions")[0].at("start_clearance_m").get<double>(), 1.0);
  const auto text = run("check " + source("maps/paper.yaml"));
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("wall_1"), std::string::npos);
}

TEST(Cli, QueryReportsDistanceAndBearing) {
  // Pose (20, 20) facing +x: wall 1 is ahead-left.
  const auto r = run("query " + source("maps/paper.yaml") + " --pose 20,20,0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("valid").get<bool>());
  EXPECT_GT(j.at("distance_m").get<double>(), 0.0);
  EXPECT_GT(j.at("bearing_rad").get<double>(), 0.0);
  EXPECT_EQ(j.at("footprint_m"), nlohmann::json({1.2, 0.7}));
  const auto inside = nlohmann::json::parse(run("query " + source("maps/paper.yaml") + " --pose 22,22,0 --json").out);
  EXPECT_FALSE(inside.at("valid").get<bool>());
  EXPECT_EQ(inside.at("distance_m").get<double>(), 0.0);
}

TEST(Cli, BareMeshNeedsStartAndGoal) {
  const auto mesh = source("tests/data/box.obj");
  EXPECT_EQ(run("check " + mesh).exit_code, 0);  // geometry only
  EXPECT_EQ(run("check " + mesh + " --start -1,3.5,0 --goal 3.5,0 --bounds -2,-2,5,5").exit_code, 0);
  EXPECT_EQ(run("check " + mesh + " --start 1,2,0 --goal 3.5,0 --bounds -2,-2,5,5").exit_code,
            2);  // start inside the box
  EXPECT_EQ(run("check " + mesh + " --start 1,x,0 --goal 2.5,0").exit_code, 2);
}

TEST(Cli, BadMapsExitTwoWithTheFileNamed) {
  for (const char* bad : {"tests/data/empty.stl", "tests/data/garbage.stl", "tests/data/missing.yaml"}) {
    const auto r = run(std::string("check ") + source(bad));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.out.find(bad), std::string::npos) << r.out;
  }
}

TEST(Cli, RunWritesResultFilesAndJson) {
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_cli_run";
  std::filesystem::remove_all(dir);
  const auto r = run("run " + source("maps/paper.yaml") + " --faults 1 --json --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* field : {"outcome", "reached", "collisions", "boundary_violations", "path_length_m",
                            "min_clearance_m", "time_to_goal_s", "steps", "wall_time_s", "state", "faults"}) {
    EXPECT_TRUE(j.contains(field)) << field;
  }
  EXPECT_EQ(j.at("outcome"), "reached");
  EXPECT_EQ(j.at("state"), "S2");
  EXPECT_EQ(j.at("faults"), nlohmann::json({1}));
  for (const char* file : {"trajectory.csv", "result.json", "path.png", "path.svg", "torques.png", "torques.svg",
                           "error.png", "error.svg"}) {
    EXPECT_TRUE(std::filesystem::file_size(dir / file) > 100) << file;
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left a temporary file";
  }
}

TEST(Cli, RunExitCodes) {
  // Uncontrollable: exit 1 with a message; bad wheel: exit 2; mid-run fault accepted.
  const auto s6 = run("run " + source("maps/paper.yaml") + " --faults 123");
  EXPECT_EQ(s6.exit_code, 1);
  EXPECT_NE(s6.out.find("not controllable"), std::string::npos);
  EXPECT_EQ(run("run " + source("maps/paper.yaml") + " --faults 15").exit_code, 2);
  EXPECT_EQ(run("run " + source("maps/paper.yaml") + " --fault-at x:1").exit_code, 2);
  EXPECT_EQ(run("run " + source("maps/paper.yaml") + " --control-period -1").exit_code, 2);
  const auto mid = run("run " + source("maps/paper.yaml") + " --fault-at 12.5:1 --json");
  ASSERT_EQ(mid.exit_code, 0) << mid.out;
  const auto j = nlohmann::json::parse(mid.out);
  EXPECT_TRUE(j.at("fdi").at("detections")[0].at("detected").get<bool>());
}

TEST(Cli, FisEvalPrintsFullPrecisionRows) {
  const auto r =
      run("fis eval " + source("planner/rules/run_to_goal.fis") + " < " + source("tests/data/rtg_inputs.txt"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // Hand-checked rows: goal straight ahead → Forward (0); angle −1 rad = QuitRight at 2 m
  // (half VeryClose, half Close: 0.5·VeryLargeRight(−1) + 0.5·Right(−0.5) = −0.75); HighLeft far.
  EXPECT_EQ(r.out, "0\n-0.75\n0.5\n");
  EXPECT_EQ(run("fis eval " + source("tests/data/garbage.stl") + " < /dev/null").exit_code, 2);
}

// The Octave toolkit's example as it ships: hedged rules read, written back with the hedges,
// and evaluated as Octave's evalfis gives at (1, 1) and (10, 10) (tests/data/octave/).
TEST(Cli, FisShowAndEvalOctaveHedges) {
  const std::string fis = source("tests/data/octave/sugeno_tip_calculator.fis");
  const auto shown = run("fis show " + fis);
  ASSERT_EQ(shown.exit_code, 0) << shown.out;
  EXPECT_NE(shown.out.find("1.30 1.30, 1.30 1.20 1 (1) : 1"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("2.40 2.40, 3 3.20 3.30 (1) : 1"), std::string::npos) << shown.out;
  const auto evaluated = shell("printf '1 1\\n10 10\\n' | " + std::string(FAULTNAV_CLI) + " fis eval " + fis);
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.out;
  EXPECT_EQ(evaluated.out.substr(0, evaluated.out.find('\n')), "10 10 12.5");
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

TEST(Cli, VerifyPassingCasesWriteJunit) {
  const auto xml_path = std::filesystem::temp_directory_path() / "faultnav_verify_pass.xml";
  std::filesystem::remove(xml_path);
  const auto r =
      run("verify " + source("maps/paper.yaml") + " --faults none,1,12 --jobs 2 --junit " + xml_path.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("3 passed, 0 failed"), std::string::npos);
  std::ifstream in(xml_path);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(xml.rfind("<?xml", 0), 0U);
  EXPECT_EQ(count(xml, "<testcase "), 3U);
  EXPECT_EQ(count(xml, "<failure"), 0U);
  EXPECT_NE(xml.find("tests=\"3\" failures=\"0\""), std::string::npos);
}

// `verify maps/*.yaml` includes the office's bare grid, which has no mission: among other maps
// it is skipped with a warning; alone, or with only such maps, it is an error.
TEST(Cli, VerifySkipsAMapWithoutAMissionAmongOthers) {
  const std::string grid = source("maps/office_grid.yaml");
  const auto r = run("verify " + grid + " " + source("maps/paper.yaml") + " --faults none --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("office_grid.yaml: the map has no start/goal mission to verify; skipped"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("1 passed, 0 failed"), std::string::npos) << r.out;
  const auto alone = run("verify " + grid + " --faults none");
  EXPECT_EQ(alone.exit_code, 2);
  EXPECT_NE(alone.out.find("office_grid.yaml: the map has no start/goal mission to verify"), std::string::npos);
  const auto only_grids = run("verify " + grid + " " + grid + " --faults none");
  EXPECT_EQ(only_grids.exit_code, 2);
  EXPECT_NE(only_grids.out.find("none of the maps has a start/goal mission"), std::string::npos) << only_grids.out;
}

TEST(Cli, VerifyPaperMapUnderAllControllableSets) {
  const auto xml_path = std::filesystem::temp_directory_path() / "faultnav_verify_all.xml";
  const auto r = run("verify " + source("maps/paper.yaml") + " --faults all --junit " + xml_path.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(xml_path);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(count(xml, "<testcase "), 11U);
  EXPECT_EQ(count(xml, "<failure"), 0U);
  EXPECT_NE(xml.find("tests=\"11\" failures=\"0\""), std::string::npos);
}

TEST(Cli, VerifyTrapAndUncontrollableCasesFail) {
  const auto xml_path = std::filesystem::temp_directory_path() / "faultnav_verify_fail.xml";
  const auto r = run("verify " + source("maps/u_trap.yaml") + " " + source("maps/paper.yaml") +
                     " --faults none,123 --junit " + xml_path.string());
  EXPECT_EQ(r.exit_code, 1) << r.out;
  std::ifstream in(xml_path);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(count(xml, "<testcase "), 4U);
  EXPECT_EQ(count(xml, "<testsuite "), 2U);
  // The trapped case names its outcome and where it stopped; S6 fails as uncontrollable.
  EXPECT_NE(xml.find("classname=\"u_trap.main\" name=\"faults none (S1)\""), std::string::npos);
  EXPECT_NE(xml.find("<failure type=\"stuck\" message=\"stuck: no progress"), std::string::npos);
  EXPECT_EQ(count(xml, "<failure type=\"uncontrollable\""), 2U);
  EXPECT_EQ(count(xml, "<failure"), 3U);
  EXPECT_EQ(run("verify " + source("tests/data/garbage.stl")).exit_code, 2);
  EXPECT_EQ(run("verify " + source("maps/paper.yaml") + " --faults 5").exit_code, 2);
  EXPECT_EQ(run("verify " + source("maps/paper.yaml") + " --planner astar").exit_code, 2);
  // Route guidance gets out of the trap the paper's controller is stuck in.
  EXPECT_EQ(run("verify " + source("maps/u_trap.yaml") + " --planner hybrid --faults none,24").exit_code, 0);
}

TEST(Cli, FdiSweepReportsFalseAlarmsAndLatency) {
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_cli_fdi";
  std::filesystem::remove_all(dir);
  const auto r = run("fdi-sweep " + source("maps/paper.yaml") +
                     " --noise 0.2 --thresholds 0.4,1.5 --debounce 1,3 --fault-times 10 --hours 0.05 --jobs 2 --out " +
                     dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "fdi_sweep.json"));
  ASSERT_EQ(j.size(), 4U);
  // r* = 0.4 N·m is 1.8 σ_r: alarms every few seconds without debounce; the default r* none.
  EXPECT_GT(j[0].at("false_alarms").get<int>(), 10);
  EXPECT_EQ(j[3].at("false_alarms").get<int>(), 0);
  EXPECT_EQ(j[3].at("runs").get<int>(), 4);
  EXPECT_EQ(j[3].at("missed").get<int>(), 0);
  EXPECT_LT(j[3].at("max_latency_s").get<double>(), 0.1);
  for (const char* file :
       {"fdi_sweep.csv", "fdi_sweep.json", "fdi_sweep.md", "fdi_false_alarms.png", "fdi_latency.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  EXPECT_EQ(run("fdi-sweep --debounce 0").exit_code, 2);
  EXPECT_EQ(run("fdi-sweep --thresholds x").exit_code, 2);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// "<n> runs" lines of an OMPL log, one per planner.
std::vector<std::string> run_count_lines(const std::string& log) {
  std::vector<std::string> lines;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.size() > 5 && line.ends_with(" runs")) lines.push_back(line);
  }
  return lines;
}

TEST(Cli, BenchWritesOmplLogsAndShardsMergeToTheSameRuns) {
  const auto base = std::filesystem::temp_directory_path() / "faultnav_cli_bench";
  std::filesystem::remove_all(base);
  const std::string common =
      "bench " + source("maps/paper.yaml") + " --planners fuzzy,RRTConnect,cRRT --faults none,24 --runs 2 --time 1 ";
  const auto whole = run(common + "--jobs 2 --out " + (base / "whole").string());
  ASSERT_EQ(whole.exit_code, 0) << whole.out;
  for (const char* file : {"paper_faults_none.log", "paper_faults_24.log", "summary.md", "summary.csv", "summary.json",
                           "summary.png", "summary.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(base / "whole" / file)) << file;
  }
  const std::string log = read_text(base / "whole" / "paper_faults_24.log");
  EXPECT_EQ(log.rfind("OMPL version", 0), 0U);
  for (const char* planner : {"control_fuzzy", "geometric_RRTConnect", "control_cRRT"}) {
    EXPECT_NE(log.find(std::string("\n") + planner + "\n"), std::string::npos) << planner;
  }
  EXPECT_NE(log.find("\n2 runs per planner\n"), std::string::npos);
  EXPECT_EQ(run_count_lines(log), (std::vector<std::string>{"2 runs", "2 runs", "2 runs"}));
  // The fuzzy planner solves both sets, without collisions.
  const auto summary = nlohmann::json::parse(std::ifstream(base / "whole" / "summary.json"));
  for (const auto& row : summary) {
    if (row.at("planner") == "fuzzy") {
      EXPECT_EQ(row.at("solved"), 2) << row.dump();
    }
    if (row.at("solved") == 2) {  // two solved runs: the quartiles lie a quarter in from each
      const double q25 = row.at("q25_solved_time_s");
      const double q75 = row.at("q75_solved_time_s");
      const double median = row.at("median_solved_time_s");
      EXPECT_LE(q25, median) << row.dump();
      EXPECT_LE(median, q75) << row.dump();
      EXPECT_NEAR(median - q25, q75 - median, 1e-9 * (1 + median)) << row.dump();
    }
    EXPECT_EQ(row.at("collisions"), 0) << row.dump();
  }

  ASSERT_EQ(run(common + "--shard 1/2 --out " + (base / "s1").string()).exit_code, 0);
  ASSERT_EQ(run(common + "--shard 2/2 --out " + (base / "s2").string()).exit_code, 0);
  const auto merged = run("bench-merge " + (base / "s1").string() + " " + (base / "s2").string() + " --out " +
                          (base / "merged").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.out;
  for (const char* file : {"paper_faults_none.log", "paper_faults_24.log"}) {
    EXPECT_EQ(run_count_lines(read_text(base / "merged" / file)), run_count_lines(read_text(base / "whole" / file)))
        << file;
  }
  // Merging a shard twice is refused.
  EXPECT_EQ(run("bench-merge " + (base / "s1").string() + " " + (base / "s1").string() + " --out " +
                (base / "twice").string())
                .exit_code,
            2);

  // Planner Arena's importer accepts the logs, with every planner in the runs table.
  if (std::system("command -v ompl_benchmark_statistics > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "ompl-demos not installed";
  const auto db = base / "whole" / "bench.db";
  ASSERT_EQ(shell("ompl_benchmark_statistics " + (base / "whole").string() + "/*.log -d " + db.string()).exit_code, 0);
  const auto planners =
      shell("python3 -c \"import sqlite3; c = sqlite3.connect('" + db.string() +
            "'); print(sorted(r[0] for r in c.execute('select distinct p.name from runs r join plannerConfigs p "
            "on r.plannerid = p.id'))); print(c.execute('select count(*) from runs').fetchone()[0])\"");
  EXPECT_NE(planners.out.find("['control_cRRT', 'control_fuzzy', 'geometric_RRTConnect']"), std::string::npos)
      << planners.out;
  EXPECT_NE(planners.out.find("\n12\n"), std::string::npos) << planners.out;  // 2 experiments x 3 planners x 2 runs
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"faults", "robot", "check", "query", "run", "sweep", "fis eval", "verify", "fdi-sweep",
                          "bench", "bench-merge"}) {
    const auto r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("--help"), std::string::npos) << sub;
    EXPECT_EQ(run(std::string(sub) + " --bogus").exit_code, 2) << sub;
  }
}

}  // namespace

// The new-user world as one OBJ: a floor quad, a wall and a beam 2 m up.
TEST(Cli, HeightBandReadsARealWorld) {
  const auto path = (std::filesystem::temp_directory_path() / "faultnav_room.obj").string();
  std::ofstream(path) << "v -9 -9 0\nv 9 -9 0\nv 9 9 0\nv -9 9 0\nf 1 2 3\nf 1 3 4\n"
                         "v 2 -6 0\nv 2 6 0\nv 2 6 2.5\nv 2 -6 2.5\nf 5 6 7\nf 5 7 8\n"
                         "v -9 0 2\nv 9 0 2\nv 9 0.3 2\nv -9 0.3 2\nf 9 10 11\nf 9 11 12\n";
  const auto query = run("query " + path + " --pose -4,0,0 --json");
  ASSERT_EQ(query.exit_code, 0) << query.out;
  EXPECT_TRUE(nlohmann::json::parse(query.out).at("valid").get<bool>());
  const auto blocked = run("query " + path + " --pose 2.3,0,0 --json");
  ASSERT_EQ(blocked.exit_code, 0) << blocked.out;
  EXPECT_FALSE(nlohmann::json::parse(blocked.out).at("valid").get<bool>());
  const auto tall = run("query " + path + " --pose -4,0.1,0 --json --max-obstacle-height 2.2");
  ASSERT_EQ(tall.exit_code, 0) << tall.out;
  EXPECT_FALSE(nlohmann::json::parse(tall.out).at("valid").get<bool>());
  const auto check = run("check " + path + " --json");
  ASSERT_EQ(check.exit_code, 0) << check.out;
  const auto j = nlohmann::json::parse(check.out);
  EXPECT_EQ(j.at("kept").get<int>(), 2);
  EXPECT_EQ(j.at("dropped_ground").get<int>(), 2);
  EXPECT_EQ(j.at("dropped_overhead").get<int>(), 2);
  EXPECT_EQ(j.at("sources").size(), 1U);
  const auto run_ok = run("run " + path + " --start -6,-4,0 --goal -6,4 --json --out " +
                          (std::filesystem::temp_directory_path() / "faultnav_room_run").string());
  EXPECT_EQ(run_ok.exit_code, 0) << run_ok.out;
  const auto bad = run("query " + path + " --pose 0,0,0 --max-obstacle-height 0.01");
  EXPECT_EQ(bad.exit_code, 2) << bad.out;
  EXPECT_NE(bad.out.find("max_obstacle_height_m"), std::string::npos) << bad.out;
  std::filesystem::remove(path);
}

// export-map writes a map_server map that loads back, is conservative (valid there ⇒ valid in
// the world), and agrees wherever the footprint is more than one cell from a wall.
TEST(Cli, ExportMapRoundTrips) {
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_export_test";
  std::filesystem::remove_all(dir);
  const double resolution = 0.1;
  const auto r =
      run("export-map " + faultnav::test::source_path("maps/paper.yaml") + " --resolution 0.1 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* f : {"map.pgm", "map.yaml", "map.png"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto robot = faultnav::load_robot_parameters(faultnav::test::source_path("robot/kuka_omnirob.yaml"));
  const auto original_scene = faultnav::load_scenario(faultnav::test::source_path("maps/paper.yaml"));
  const auto original = faultnav::make_collision_world(original_scene, robot);
  const auto exported = faultnav::make_collision_world(faultnav::load_scenario(dir / "map.yaml"), robot);
  EXPECT_NEAR(exported.bounds().x_max_m, 45.0, 1e-9);
  faultnav::test::Random rnd(3);
  int compared = 0;
  for (int k = 0; k < 3000; ++k) {
    const faultnav::Pose2 pose{rnd.uniform(0, 45), rnd.uniform(0, 45), rnd.uniform(-4, 4)};
    const bool exported_valid = exported.is_valid(pose);
    if (exported_valid) {
      EXPECT_TRUE(original.is_valid(pose)) << pose.x_m << ", " << pose.y_m;
    }
    if (original.clearance(pose) > std::sqrt(2.0) * resolution) {
      EXPECT_TRUE(exported_valid) << pose.x_m << ", " << pose.y_m;
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
  EXPECT_EQ(
      run("export-map " + faultnav::test::source_path("maps/paper.yaml") + " --resolution -1 --out " + dir.string())
          .exit_code,
      2);
  std::filesystem::remove_all(dir);
}

// bench reads its maps with the same flags as every MAP command: raised into the building's
// lintel (underside 2.1 m), the band closes the door and no planner solves.
// --param sweeps a planner parameter: each value is its own experiment, and the value reaches
// the planner (a lower top speed takes longer to the goal). Bad ones exit 2 naming the flag.
TEST(Cli, BenchSweepsPlannerParameters) {
  const auto out = std::filesystem::temp_directory_path() / "faultnav_cli_bench_param";
  std::filesystem::remove_all(out);
  const auto r =
      run("bench " + source("maps/paper.yaml") +
          " --planners fuzzy --faults none --runs 1 --param max_speed=0.4,0.8 --quiet --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  ASSERT_EQ(summary.size(), 2U) << summary.dump();
  std::map<std::string, double> to_goal;
  for (const auto& row : summary) to_goal[row.at("parameters").get<std::string>()] = row.at("median_time_to_goal_s");
  ASSERT_EQ(to_goal.count("max_speed=0.4"), 1U) << summary.dump();
  EXPECT_GT(to_goal["max_speed=0.4"], 1.3 * to_goal["max_speed=0.8"]);
  EXPECT_TRUE(std::filesystem::exists(out / "paper_faults_none_max_speed=0.4.log"));
  // Each unit is seeded by its number (base seed 1), as without a sweep: the check of the
  // parameters leaves OMPL's seed generator untouched.
  std::set<std::uint64_t> seeds;
  for (const auto& unit : std::filesystem::directory_iterator(out / "units")) {
    seeds.insert(nlohmann::json::parse(std::ifstream(unit.path())).at("seed").get<std::uint64_t>());
  }
  EXPECT_EQ(seeds, (std::set<std::uint64_t>{1000004, 1000005}));
  for (const char* bad : {"max_speed", "max_speed=", "nonsense=1", "max_speed=-1", "speed_margin=2"}) {
    const auto b = run("bench " + source("maps/paper.yaml") + " --planners fuzzy --faults none --runs 1 --param " +
                       bad + " --quiet --out " + (out / "bad").string());
    EXPECT_EQ(b.exit_code, 2) << bad << ": " << b.out;
    EXPECT_NE(b.out.find("--param"), std::string::npos) << bad << ": " << b.out;
  }
}

TEST(Cli, BenchTakesTheMapFlags) {
  const auto dir = std::filesystem::temp_directory_path() / "faultnav_bench_band";
  const std::string common = "bench " + faultnav::test::source_path("maps/building.yaml") +
                             " --planners hybrid --faults none --runs 1 --time 5 --out " + dir.string();
  const auto open = run(common);
  ASSERT_EQ(open.exit_code, 0) << open.out;
  const auto summary = [&] {
    return nlohmann::json::parse(faultnav::test::read_file((dir / "summary.json").string()));
  };
  EXPECT_EQ(summary().at(0).at("solved").get<int>(), 1) << summary().dump();
  const auto closed = run(common + " --max-obstacle-height 2.5");
  ASSERT_EQ(closed.exit_code, 0) << closed.out;
  EXPECT_EQ(summary().at(0).at("solved").get<int>(), 0) << summary().dump();
  std::filesystem::remove_all(dir);
}

// Progress to a file or pipe (CI, Slurm logs) is plain lines; --quiet silences it.
TEST(Cli, ProgressToAPipeHasNoCarriageReturns) {
  const std::string paper = source("maps/paper.yaml");
  for (const std::string& command :
       {"verify " + paper + " --faults none,24", "sweep " + paper + " --faults none,1",
        "fdi-sweep " + paper + " --noise 0.2 --thresholds 1.5 --debounce 1,3 --hours 0.01"}) {
    // stderr alone: stdout (the JSON) is dropped inside the subshell.
    const auto stderr_of = [&](const std::string& flags) {
      std::string line = "(";
      line.append(FAULTNAV_CLI).append(" ").append(command).append(flags).append(" 2>&1 >/dev/null)");
      return shell(line);
    };
    const auto r = stderr_of(" --json");
    EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.out;
    EXPECT_EQ(r.out.find('\r'), std::string::npos) << command << "\n" << r.out;
    EXPECT_NE(r.out.find("[2/2]"), std::string::npos) << command << "\n" << r.out;
    const auto quiet = stderr_of(" --json --quiet");
    EXPECT_EQ(quiet.out, "") << command;
  }
}

TEST(Cli, PrintedNumbersAreRounded) {
  // 0.1 + 0.2 style noise must not reach people: bounds read from a mesh are floats.
  const auto r = run("check " + source("meshes/paper_wall_1.stl"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("bounds      [17.1728, 19.444] .. [26.8272, 24.556] m"), std::string::npos) << r.out;
}

// The FDI's settings from the command line: they change what the run detects, and bad values
// exit 2 naming the flag.
TEST(Cli, FdiFlagsReachTheDetector) {
  const std::string run_args = "run " + source("maps/paper.yaml") + " --faults none --fault-at 5:1 --json";
  const auto detection = [&](const std::string& flags) {
    std::string line = "(";
    line.append(FAULTNAV_CLI).append(" ").append(run_args).append(" ").append(flags).append(" 2>/dev/null)");
    const auto r = shell(line);
    EXPECT_EQ(r.exit_code, 0) << flags << "\n" << r.out;
    return nlohmann::json::parse(r.out)["fdi"]["detections"][0];
  };
  const auto base = detection("");
  ASSERT_TRUE(base["detected"].get<bool>());
  EXPECT_FALSE(detection("--fdi-threshold 1e6")["detected"].get<bool>());  // never reported
  EXPECT_GT(detection("--fdi-debounce 20")["latency_s"].get<double>(), base["latency_s"].get<double>());
  EXPECT_TRUE(detection("--sensor-noise 0,0")["detected"].get<bool>());
  for (const std::string command : {"run", "sweep", "verify"}) {
    for (const auto& [flags, named] :
         std::vector<std::pair<std::string, std::string>>{{"--fdi-threshold 0", "--fdi-threshold"},
                                                          {"--fdi-threshold nan", "--fdi-threshold"},
                                                          {"--fdi-debounce 1.5", "--fdi-debounce"},
                                                          {"--fdi-debounce 0", "--fdi-debounce"},
                                                          {"--sensor-noise 0.2", "--sensor-noise"},
                                                          {"--sensor-noise -1,0.2", "--sensor-noise"}}) {
      const auto r = run(command + " " + source("maps/paper.yaml") + " --faults none " + flags);
      EXPECT_EQ(r.exit_code, 2) << command << " " << flags << "\n" << r.out;
      EXPECT_NE(r.out.find(named), std::string::npos) << command << " " << flags << "\n" << r.out;
    }
  }
}
