#include "dfsr/reports/context.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

#include "dfsr/geometry/types.hpp"

#ifndef DFSR_SOURCE_DIR
#error "DFSR_SOURCE_DIR must be defined (reports/CMakeLists.txt)"
#endif
#ifndef DFSR_BUILD_FLAGS_STR
#error "DFSR_BUILD_FLAGS_STR must be defined (reports/CMakeLists.txt)"
#endif

namespace dfsr::reports {
namespace {

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

/// Runs a shell command; returns false unless it exits with status 0.
bool RunCommand(const std::string& command, std::string& output) {
  output.clear();
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return false;
  std::array<char, 512> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string GitCommit() {
  // stderr is dropped: outside a checkout (an installed binary, a tarball) "unknown" is the
  // honest answer, not an error.
  const std::string git = "git -C " + ShellQuote(DFSR_SOURCE_DIR) + " ";
  std::string out;
  if (!RunCommand(git + "rev-parse --short=12 HEAD 2>/dev/null", out)) return "unknown";
  std::string commit = Trim(out);
  if (commit.empty()) return "unknown";
  if (RunCommand(git + "status --porcelain 2>/dev/null", out) && !Trim(out).empty()) {
    commit += "-dirty";
  }
  return commit;
}

std::string Compiler() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "g++ " __VERSION__;
#else
  return "unknown";
#endif
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  // x86 says "model name"; some ARM kernels only say "Hardware" or "Processor".
  for (const char* key : {"model name", "Hardware", "Processor"}) {
    in.clear();
    in.seekg(0);
    while (std::getline(in, line)) {
      if (line.rfind(key, 0) != 0) continue;
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string value = Trim(line.substr(colon + 1));
      if (!value.empty()) return value;
    }
  }
  return "unknown";
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf.data();
}

std::string HostName() {
  std::array<char, 256> buf{};
  if (::gethostname(buf.data(), buf.size() - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf.data();
}

}  // namespace

RunContext CaptureContext(int threads) {
  if (threads < 0) throw Error("CaptureContext: thread count " + std::to_string(threads) + " < 0");
  RunContext c;
  c.commit = GitCommit();
  c.compiler = Compiler();
  c.flags = DFSR_BUILD_FLAGS_STR;
  c.cpu = CpuModel();
  c.threads =
      threads > 0 ? threads : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  c.date = UtcNow();
  c.host = HostName();
  return c;
}

}  // namespace dfsr::reports
