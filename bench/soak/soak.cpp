// dfsr_soak: a long run of the cluster scenario (default 100 000 obstacle events) through the
// scenario runner, with the oracles checked on a sample of events, and the process's resident
// memory followed throughout. It fails (exit 1) if a check fails or if the resident set grows
// by more than the bound between the end of the warm-up and the end of the run: a leak or an
// unbounded cache shows as growth long before it shows as a crash. Run under LeakSanitizer
// (`make soak` does both) it also proves that nothing is leaked at exit.
//
//   dfsr_soak [--events N] [--check-every K] [--max-growth-mib M] [--scale S] [--quiet]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/datasets/scenario.hpp"

namespace {

/// A field of /proc/self/status in KiB (VmRSS: resident now; VmHWM: peak resident).
long StatusKib(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0)
      return std::strtol(line.c_str() + field.size() + 1, nullptr, 10);
  return -1;
}

struct Args {
  long events = 100000;
  int check_every = 2500;
  double max_growth_mib = 64.0;
  double scale = 1.0;
  bool quiet = false;
};

[[noreturn]] void Usage(const std::string& why) {
  std::cerr << "dfsr_soak: " << why
            << "\nusage: dfsr_soak [--events N] [--check-every K] [--max-growth-mib M] "
               "[--scale S] [--quiet]\n";
  std::exit(2);
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--quiet") {
      a.quiet = true;
      continue;
    }
    if (i + 1 >= argc) Usage(k + " needs a value");
    const std::string v = argv[++i];
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !(x > 0)) Usage(k + ": expected a positive number");
    if (k == "--events")
      a.events = static_cast<long>(x);
    else if (k == "--check-every")
      a.check_every = static_cast<int>(x);
    else if (k == "--max-growth-mib")
      a.max_growth_mib = x;
    else if (k == "--scale")
      a.scale = x;
    else
      Usage("unknown option " + k);
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args a = Parse(argc, argv);
  dfsr::datasets::ScenarioOptions so;
  so.scale = a.scale;
  dfsr::datasets::Scenario sc = dfsr::datasets::MakeScenario("cluster", 1, so);
  const long per_tick = static_cast<long>(sc.obstacles.size());
  if (per_tick == 0) Usage("the scenario has no obstacle");
  sc.ticks = static_cast<int>((a.events + per_tick - 1) / per_tick);
  const long events = sc.ticks * per_tick;

  dfsr::bench::RunConfig cfg;  // The named `default` configuration.
  cfg.check_every = a.check_every;
  // Resident memory after the warm-up (a tenth of the ticks: the roadmap's node pool, the
  // graph's buffers and the allocator have reached their working size) and at the end.
  const int warm_tick = std::max(50, sc.ticks / 10 / 50 * 50);
  long rss_warm = -1, rss_max_after_warm = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double warm_s = 0.0;
  cfg.progress = [&](const std::string& line) {
    const auto tick_at = line.find(": tick ");
    if (tick_at != std::string::npos) {
      const int tick = std::atoi(line.c_str() + tick_at + 7);
      const long rss = StatusKib("VmRSS");
      if (tick >= warm_tick && rss_warm < 0) {
        rss_warm = rss;
        warm_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      if (rss_warm >= 0) rss_max_after_warm = std::max(rss_max_after_warm, rss);
      if (!a.quiet && tick % 2500 == 0)
        std::cerr << "[soak] " << line << ", RSS " << rss / 1024 << " MiB" << std::endl;
    }
  };
  if (!a.quiet)
    std::cerr << "[soak] cluster (scale " << a.scale << "), " << sc.obstacles.size()
              << " obstacles, " << sc.ticks << " ticks = " << events << " events, checks every "
              << a.check_every << " events" << std::endl;
  const long rss_start = StatusKib("VmRSS");
  const dfsr::reports::RunRecord rec = dfsr::bench::RunScenario(sc, cfg);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long rss_end = StatusKib("VmRSS");
  const long hwm = StatusKib("VmHWM");
  const double growth_mib = static_cast<double>(rss_end - rss_warm) / 1024.0;
  const bool checks_ok = rec.checks.ok();
  const bool bounded = rss_warm >= 0 && growth_mib <= a.max_growth_mib;

  std::ostringstream s;
  s.precision(4);
  s << "events " << events << " (" << sc.ticks << " ticks x " << per_tick << " obstacles)\n"
    << "time " << seconds << " s (" << 1e3 * seconds / static_cast<double>(events)
    << " ms per event with the checks; warm-up " << warm_s << " s)\n"
    << "checked events " << rec.checks.checked_events << ", safety violations "
    << rec.checks.safety_violations << ", graph mismatches " << rec.checks.graph_mismatches
    << ", restore mismatches " << rec.checks.restore_mismatches << "\n"
    << "RSS start " << rss_start / 1024.0 << " MiB, after warm-up (tick " << warm_tick << ") "
    << rss_warm / 1024.0 << " MiB, max after warm-up " << rss_max_after_warm / 1024.0
    << " MiB, end " << rss_end / 1024.0 << " MiB, peak (VmHWM) " << hwm / 1024.0 << " MiB\n"
    << "growth after warm-up " << growth_mib << " MiB (bound " << a.max_growth_mib << " MiB)\n";
  std::cout << s.str();
  if (!checks_ok) std::cout << "FAILED: oracle checks\n";
  if (!bounded) std::cout << "FAILED: resident memory grew beyond the bound\n";
  return checks_ok && bounded ? 0 : 1;
} catch (const std::exception& e) {
  std::cerr << "dfsr_soak: error: " << e.what() << "\n";
  return 1;
}
