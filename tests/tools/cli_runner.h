#ifndef CONSTRAINT_TESTS_TOOLS_CLI_RUNNER_H_
#define CONSTRAINT_TESTS_TOOLS_CLI_RUNNER_H_

// Runs the `constraint` program (CONSTRAINT_CLI) as a user does, for the tests of the
// command line.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace constraint::testing {

/// `s` quoted for /bin/sh.
inline std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs the program with `args` (already shell-quoted), stdin closed (or read from the
/// file `stdin_path`), capturing both streams; with `timeout_s` > 0, killed after that
/// many seconds (exit code 124 or 137), so that a test of something that used to hang
/// fails instead of hanging.
inline CliRun RunCli(const std::string& args, int timeout_s = 0,
                     const std::string& stdin_path = "/dev/null") {
  ScratchDir dir;
  const std::string err_path = dir.Path("stderr.txt");
  const std::string timeout =
      timeout_s > 0 ? "timeout -k 5 " + std::to_string(timeout_s) + " " : std::string();
  const std::string command =
      timeout + Quote(CONSTRAINT_CLI) + " " + args + " <" + Quote(stdin_path) + " 2>" + Quote(err_path);
  CliRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "popen failed: " << command;
    return run;
  }
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  run.err = ReadText(err_path);
  return run;
}

/// The refusal contract: status 2, nothing on stdout, one line on stderr naming `what`.
inline void ExpectOneLineError(const CliRun& run, const std::string& what) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.out, ::testing::IsEmpty());
  const std::vector<std::string> lines = Lines(run.err);
  ASSERT_EQ(lines.size(), 1u) << run.err;
  EXPECT_THAT(lines[0], ::testing::HasSubstr(what));
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_TOOLS_CLI_RUNNER_H_
