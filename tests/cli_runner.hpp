#pragma once
// Runs a shell command (the faultnav binary, as a user would) and captures its output.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace faultnav::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  //!< stdout and stderr together
};

inline CommandResult shell(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (const std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

//! The faultnav binary under test with `args`.
inline CommandResult run_cli(const std::string& args) { return shell(std::string(FAULTNAV_CLI) + " " + args); }

}  // namespace faultnav::test
