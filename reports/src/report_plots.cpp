#include "dfsr/reports/report_plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

extern char** environ;  // NOLINT: POSIX, for posix_spawnp.

namespace dfsr::reports {
namespace {

/// Runs argv[0] (searched on PATH) with stdout and stderr to `log` (or /dev/null when empty);
/// no shell, so arguments (an SQL expression) reach the child unchanged. Returns the exit
/// status, or -1 if it could not start or did not exit normally.
int Spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const char* target = log.empty() ? "/dev/null" : log.c_str();
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, target, O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Tail(const std::string& path, std::size_t max_chars) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  if (text.size() > max_chars) text = "..." + text.substr(text.size() - max_chars);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

std::string PlotScriptPath() {
  if (const char* env = std::getenv("DFSR_PLOT_SCRIPT"); env != nullptr && *env != '\0') return env;
  return std::string(DFSR_SOURCE_DIR) + "/reports/plots/plot.py";
}

std::string FindPlotPython() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("DFSR_PYTHON"); env != nullptr && *env != '\0')
    candidates.emplace_back(env);
  // Debian's interpreter first: python3-matplotlib installs there, and a python3 earlier on
  // PATH (a virtualenv, pyenv) often lacks it.
  candidates.emplace_back("/usr/bin/python3");
  candidates.emplace_back("python3");
  for (const std::string& py : candidates) {
    if (py.find('/') != std::string::npos && access(py.c_str(), X_OK) != 0) continue;
    if (Spawn({py, "-c", "import matplotlib"}, "") == 0) return py;
  }
  return "";
}

PlotRun RunPlots(const std::string& db_path, const std::string& where, const std::string& out_dir) {
  PlotRun run;
  const std::string script = PlotScriptPath();
  if (!std::filesystem::exists(script)) {
    run.message = "plot script " + script + " not found";
    return run;
  }
  const std::string python = FindPlotPython();
  if (python.empty()) {
    run.message =
        "no plots: no python3 with matplotlib (install Debian's python3-matplotlib, or set "
        "DFSR_PYTHON)";
    return run;
  }
  std::filesystem::create_directories(out_dir);
  const std::string manifest = (std::filesystem::path(out_dir) / "plots.json").string();
  const std::string log = (std::filesystem::path(out_dir) / "plot.log").string();
  std::filesystem::remove(manifest);
  std::vector<std::string> args = {python, script, db_path, out_dir};
  if (!where.empty()) {
    args.emplace_back("--where");
    args.push_back(where);
  }
  const int rc = Spawn(args, log);
  if (rc != 0 || !std::filesystem::exists(manifest)) {
    run.message = "no plots: " + script + " failed (exit " + std::to_string(rc) +
                  "): " + Tail(log, 400) + " (log: " + log + ")";
    return run;
  }
  try {
    std::ifstream in(manifest);
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& p : j.at("plots"))
      run.plots.push_back({p.at("name").get<std::string>(), p.at("caption").get<std::string>()});
  } catch (const std::exception& e) {
    run.message = "no plots: bad manifest " + manifest + ": " + e.what();
    return run;
  }
  run.ok = true;
  return run;
}

}  // namespace dfsr::reports
