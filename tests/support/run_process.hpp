#pragma once
// Runs a command line for CLI tests and captures exit code, stdout and stderr.

#include <sys/wait.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace morphnav::testutil {

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string readWhole(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `command` through /bin/sh; stdout/stderr go to temporary files and are read back.
inline ProcessResult runCommand(const std::string& command) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("morphnav_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto out = dir / "out.txt";
  const auto err = dir / "err.txt";
  const std::string full = command + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(full.c_str());
  ProcessResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readWhole(out);
  r.err = readWhole(err);
  return r;
}

}  // namespace morphnav::testutil
