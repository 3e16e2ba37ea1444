// The dfsr binary run as a user runs it (tests that define DFSR_BINARY).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "text.hpp"

namespace dfsr::testing {

struct DfsrOutput {
  int code = -1;  ///< Exit code; 128 if the process did not exit normally.
  std::string out, err;
};

/// Runs `DFSR_BINARY args` (shell words) with stdout and stderr captured apart in `dir`.
inline DfsrOutput RunDfsr(const std::string& args, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string(DFSR_BINARY) + " " + args + " >" + (dir / "out").string() +
                          " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  DfsrOutput o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  o.out = ReadFile(dir / "out");
  o.err = ReadFile(dir / "err");
  return o;
}

}  // namespace dfsr::testing
