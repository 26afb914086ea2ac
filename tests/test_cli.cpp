// Runs the faultnav binary as a user would and checks its output and exit codes.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct CommandResult {
  int exit_code = -1;
  std::string out;
};

CommandResult run(const std::string& args) {
  const std::string command = std::string(FAULTNAV_CLI) + " " + args + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (const std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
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

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"faults", "robot"}) {
    const auto r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << sub;
  }
}

}  // namespace
