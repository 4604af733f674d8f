// Running the CLI iaco3d_plan as a program from a test: its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "fixtures.hpp"

namespace iaco3d::test {

/// What one run of iaco3d_plan gave.
struct CliRun {
  int code = -1;
  std::string out, err;
};

/// The whole text of a file ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs iaco3d_plan with `args` (a shell-quoted string); returns exit code, stdout, stderr.
inline CliRun cli(const TempDir& dir, const std::string& args) {
  const std::string out = dir.path("stdout.txt"), err = dir.path("stderr.txt");
  const std::string cmd =
      "'" + std::string(IACO3D_PLAN_EXE) + "' " + args + " > '" + out + "' 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace iaco3d::test
