#include "run_options.hpp"

#include <sstream>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/realtime_memory.hpp"
#include "dfsr/bench/switches.hpp"
#include "dfsr/variants/capabilities.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

constexpr const char* kVariantsGroup = "Variants (shown: the configuration `default`'s)";
constexpr const char* kSettingsGroup = "Run settings (shown: the configuration `default`'s)";
constexpr const char* kScenarioGroup = "Scenario";
constexpr const char* kSwitchesGroup =
    "Switches: dfsr's shortcuts (true in `default`, false in `faithful`)";

template <class T>
std::string Text(const T& value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

}  // namespace

void ApplySeamOverrides(bench::RunConfig& cfg, const SeamOverrides& overrides) {
  for (const auto& [seam, spec] : overrides) cfg.variants.Set(seam, spec);
}

std::string DefaultSeamSpec(variants::Seam seam) { return bench::DefaultVariants()[seam]; }

bench::RunConfig ConfigFor(const std::string& name, const RunOverrides& overrides) {
  bench::RunConfig c = bench::NamedConfig(name);
  ApplySeamOverrides(c, overrides.seams);
  if (overrides.check_every) c.check_every = *overrides.check_every;
  if (overrides.coverage) {
    c.polyhedronization.target_coverage = *overrides.coverage;
    c.coverage = *overrides.coverage;  // Explicit: beats a scenario's own coverage as well.
  }
  if (overrides.threads) c.threads = *overrides.threads;
  for (const auto& [flag_name, on] : overrides.switches) bench::SwitchNamed(flag_name).set(c, on);
  c.batch_ticks = c.batch_ticks || overrides.batch_ticks;
  c.cpu_clock = c.cpu_clock || overrides.cpu_clock;
  if (overrides.prefault_mib) c.prefault_mib = *overrides.prefault_mib;
  variants::RequireCompatible(c.variants);  // A combination a capability rules out: refused.
  return c;
}

void AddSeamOption(CLI::App& command, RunOverrides& overrides, variants::Seam seam) {
  const variants::SeamInfo& info = variants::InfoOf(seam);
  command
      .add_option_function<std::string>(
          std::string("--") + info.flag,
          [&overrides, seam](const std::string& spec) { overrides.seams.emplace_back(seam, spec); },
          std::string(info.title) + ": " + info.help + "; one of " +
              JoinComma(variants::VariantNames(seam)))
      ->type_name("SPEC")
      ->default_str(DefaultSeamSpec(seam))
      ->check(SeamSpec(seam))
      ->group(kVariantsGroup);
}

void AddBuildOptions(CLI::App& command, RunOverrides& overrides) {
  const bench::RunConfig d = bench::NamedConfig("default");
  command
      .add_option_function<double>(
          "--coverage", [&overrides](const double& rho) { overrides.coverage = rho; },
          "polyhedronization target coverage")
      ->type_name("RHO")
      ->check(NumberIn(0.0, 1.0, true))
      ->default_str(Text(d.polyhedronization.target_coverage))
      ->group(kSettingsGroup);
  command
      .add_option_function<int>(
          "--threads", [&overrides](const int& n) { overrides.threads = n; },
          "worker threads of the polyhedronization and the door LPs; 0 = all cores; the "
          "results are the same for any N")
      ->type_name("N")
      ->check(IntegerIn(0, 1024))
      ->default_str(Text(d.threads))
      ->group(kSettingsGroup);
}

void AddRunOptions(CLI::App& command, RunOverrides& overrides) {
  for (const variants::SeamInfo& info : variants::Seams())
    AddSeamOption(command, overrides, info.seam);
  const bench::RunConfig d = bench::NamedConfig("default");
  for (const bench::SwitchInfo& sw : bench::Switches()) {
    const std::string name = sw.name;
    command
        .add_option_function<std::string>(
            std::string("--") + sw.flag,
            [&overrides, name](const std::string& v) { overrides.switches[name] = v == "true"; },
            std::string(sw.help) + "; default: the configuration's")
        ->type_name("BOOL")
        ->check(OneOf("value", {"true", "false"}))
        ->group(kSwitchesGroup);
  }
  command
      .add_option_function<int>(
          "--check-every", [&overrides](const int& k) { overrides.check_every = k; },
          "oracle checks after every K-th event; 0 = none")
      ->type_name("K")
      ->check(IntegerIn(0, 1000000))
      ->default_str(Text(d.check_every))
      ->group(kSettingsGroup);
  AddBuildOptions(command, overrides);
  command
      .add_flag("--batch-ticks", overrides.batch_ticks,
                "move a tick's obstacles together: one restoration of all movers, their "
                "decompositions, one graph update (events become tick phases)")
      ->group(kSettingsGroup);
  command
      .add_flag("--cpu-clock", overrides.cpu_clock,
                "time t_d, t_r, t_g and the tick by the process's CPU time instead of wall "
                "time (a shared machine's load then drops out; recorded as cpu_clock=1)")
      ->group(kSettingsGroup);
  command
      .add_option_function<int>(
          "--prefault-mib", [&overrides](const int& mib) { overrides.prefault_mib = mib; },
          "real-time memory before the first timed event: glibc keeps freed memory (until the "
          "run ends: then glibc's defaults are set back), the pages already mapped are backed "
          "and MIB MiB of heap pre-faulted, so the events take no first-touch page faults; "
          "0 = off (recorded as prefault_mib; no result depends on it)")
      ->type_name("MIB")
      ->check(IntegerIn(0, bench::kMaxPrefaultMib))
      ->default_str(Text(d.prefault_mib))
      ->group(kSettingsGroup);
}

void AddConfigsOption(CLI::App& command, std::vector<std::string>& configs) {
  command
      .add_option("--configs,--config", configs,
                  "named configurations, one run each: " + JoinComma(bench::NamedConfigNames()) +
                      "; the variant and run-setting options override their choices")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->capture_default_str()
      ->check(AcceptedBy("", [](const std::string& name) { bench::NamedConfig(name); }));
}

void AddScenarioOptions(CLI::App& command, ScenarioChoice& choice) {
  command.add_option("--seed", choice.seed, "scenario seed")
      ->type_name("N")
      ->check(IntegerIn(0, 1LL << 62))
      ->capture_default_str()
      ->group(kScenarioGroup);
  command.add_option("--scale", choice.options.scale, "map footprint scale")
      ->type_name("X")
      ->check(NumberIn(0.0, 4.0, true))
      ->capture_default_str()
      ->group(kScenarioGroup);
  command
      .add_option("--ticks", choice.options.ticks,
                  "the scenario's duration in ticks; default: the scenario's")
      ->type_name("N")
      ->check(IntegerIn(1, 1000000))
      ->group(kScenarioGroup);
  command
      .add_option("--obstacles", choice.options.obstacles,
                  "the number of dynamic obstacles; default: the scenario's")
      ->type_name("N")
      ->check(IntegerIn(0, 4096))
      ->group(kScenarioGroup);
  command
      .add_option("--real-map", choice.options.real_map_path,
                  "geb079.bt for the real scenario; default: Debian's liboctomap-dev copy")
      ->type_name("PATH")
      ->group(kScenarioGroup);
}

CLI::Validator ScenarioName() { return OneOf("scenario", datasets::ScenarioNames()); }

CLI::Validator SeamSpec(variants::Seam seam) {
  return AcceptedBy("", [seam](const std::string& spec) { variants::CanonicalSpec(seam, spec); });
}

}  // namespace dfsr::apps
