// The options of `dfsr paper` and `dfsr run` (apps/run_options.hpp) in process: the seam
// options come from the seam table, what the command line leaves out keeps the named
// configuration's value, and the validators name the valid range.
#include <gtest/gtest.h>

#include <string>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/switches.hpp"
#include "dfsr/variants/seams.hpp"
#include "run_options.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

/// The spec a RunConfig holds for a seam.
std::string SpecIn(const bench::RunConfig& cfg, variants::Seam seam) { return cfg.variants[seam]; }

/// Parses `args` with the run options of a fresh command.
RunOverrides Parse(const std::string& args) {
  CLI::App app("test", "run");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  RunOverrides o;
  AddRunOptions(app, o);
  app.parse(args, false);
  return o;
}

TEST(RunOptions, EverySeamHasItsOptionWithTheDefaultConfigurationsSpec) {
  CLI::App app("test", "run");
  RunOverrides o;
  AddRunOptions(app, o);
  const bench::RunConfig d = bench::NamedConfig("default");
  for (const variants::SeamInfo& info : variants::Seams()) {
    const CLI::Option* opt = app.get_option_no_throw(std::string("--") + info.flag);
    ASSERT_NE(opt, nullptr) << info.flag;
    EXPECT_EQ(opt->get_default_str(), SpecIn(d, info.seam)) << info.flag;
    EXPECT_EQ(DefaultSeamSpec(info.seam), SpecIn(d, info.seam)) << info.flag;
    EXPECT_NE(opt->get_description().find(info.help), std::string::npos) << info.flag;
  }
}

TEST(RunOptions, NothingGivenIsTheNamedConfiguration) {
  const RunOverrides none = Parse("");
  EXPECT_TRUE(none.seams.empty());
  for (const std::string& name : bench::NamedConfigNames()) {
    const bench::RunConfig named = bench::NamedConfig(name);
    const bench::RunConfig c = ConfigFor(name, none);
    EXPECT_EQ(c.config, name);
    for (const variants::SeamInfo& info : variants::Seams())
      EXPECT_EQ(SpecIn(c, info.seam), SpecIn(named, info.seam)) << name << " " << info.flag;
    EXPECT_EQ(c.check_every, named.check_every);
    EXPECT_EQ(c.threads, named.threads);
    EXPECT_EQ(c.batch_ticks, named.batch_ticks);
    EXPECT_EQ(c.prefault_mib, named.prefault_mib);
    // The run's environment, alike for every named configuration.
    EXPECT_EQ(named.prefault_mib, bench::RunConfig{}.prefault_mib) << name;
    EXPECT_EQ(c.polyhedronization.target_coverage, named.polyhedronization.target_coverage);
    for (const bench::SwitchInfo& sw : bench::Switches())
      EXPECT_EQ(sw.get(c), sw.get(named)) << name << " " << sw.name;
  }
}

TEST(RunOptions, GivenOptionsOverrideOnlyTheirField) {
  const RunOverrides o = Parse(
      "--stabbing rtree --door centroid --stabbing brute --root-graph false --threads 2 "
      "--check-every 0 --coverage 0.5 --batch-ticks");
  ASSERT_EQ(o.seams.size(), 2U);  // The last --stabbing counts.
  const bench::RunConfig c = ConfigFor("paper", o);
  const bench::RunConfig paper = bench::NamedConfig("paper");
  EXPECT_EQ(c.variants[variants::Seam::kStabbing], "brute");
  EXPECT_EQ(c.variants[variants::Seam::kDoor], "centroid");
  EXPECT_EQ(c.variants[variants::Seam::kSeedGenerator],
            paper.variants[variants::Seam::kSeedGenerator]);
  EXPECT_EQ(c.variants[variants::Seam::kGraphUpdate], paper.variants[variants::Seam::kGraphUpdate]);
  EXPECT_EQ(c.variants[variants::Seam::kQuery], paper.variants[variants::Seam::kQuery]);
  EXPECT_FALSE(c.roadmap.doors.root_graph);
  EXPECT_EQ(c.threads, 2);
  EXPECT_EQ(c.check_every, 0);
  EXPECT_EQ(c.polyhedronization.target_coverage, 0.5);
  EXPECT_EQ(c.coverage, 0.5);  // Explicit, so it beats a paper-scale scenario's own too.
  EXPECT_TRUE(c.batch_ticks);
  EXPECT_EQ(c.prefault_mib, paper.prefault_mib);
  EXPECT_EQ(ConfigFor("paper", Parse("--prefault-mib 0")).prefault_mib, 0);
  EXPECT_EQ(ConfigFor("faithful", Parse("--prefault-mib 64")).prefault_mib, 64);
  EXPECT_TRUE(ConfigFor("paper", Parse("--root-graph true")).roadmap.doors.root_graph);
  // Every switch has its flag; given, it overrides only its own field.
  for (const bench::SwitchInfo& sw : bench::Switches()) {
    const bench::RunConfig off =
        ConfigFor("default", Parse(std::string("--") + sw.flag + " false"));
    for (const bench::SwitchInfo& other : bench::Switches())
      EXPECT_EQ(other.get(off), &other == &sw ? false : other.fallback) << sw.flag;
  }
  EXPECT_FALSE(ConfigFor("default", Parse("--merged-updates false")).merged_updates);
  EXPECT_TRUE(ConfigFor("faithful", Parse("--true-obb true")).true_obb);
}

TEST(RunOptions, BadValuesAreValidationErrorsNamingTheOption) {
  auto message = [](const std::string& args) -> std::string {
    try {
      Parse(args);
    } catch (const CLI::ValidationError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(message("--threads 1025"), "--threads: expected an integer in [0, 1024], got '1025'");
  EXPECT_EQ(message("--coverage 0"), "--coverage: expected a finite number in (0, 1], got '0'");
  EXPECT_EQ(message("--coverage inf"), "--coverage: expected a finite number in (0, 1], got 'inf'");
  EXPECT_EQ(message("--coverage 1"), "accepted");
  EXPECT_EQ(message("--root-graph yes"), "--root-graph: unknown value 'yes'; valid: true, false");
  EXPECT_EQ(message("--via-reuse 2"), "--via-reuse: unknown value '2'; valid: true, false");
  EXPECT_NE(message("--query rays").find("--query: unknown query variant 'rays'"),
            std::string::npos);
  EXPECT_EQ(message("--query \"points(spacing=0.2)\""), "accepted");
  for (const char* bad : {"-1", "1025", "nan", "1.5", "8M"})
    EXPECT_EQ(message(std::string("--prefault-mib ") + bad),
              std::string("--prefault-mib: expected an integer in [0, 1024], got '") + bad + "'")
        << bad;
  EXPECT_EQ(message("--prefault-mib 1024"), "accepted");
}

TEST(Validators, RangesAndNames) {
  std::string text = "7";
  EXPECT_EQ(IntegerIn(0, 7)(text), "");
  text = "8";
  EXPECT_EQ(IntegerIn(0, 7)(text), "expected an integer in [0, 7], got '8'");
  text = "1.5";
  EXPECT_EQ(IntegerIn(0, 7)(text), "expected an integer in [0, 7], got '1.5'");
  text = "0";
  EXPECT_EQ(NumberIn(0, 4, false)(text), "");
  EXPECT_EQ(NumberIn(0, 4, true)(text), "expected a finite number in (0, 4], got '0'");
  text = "nan";
  EXPECT_EQ(NumberIn(0, 4, false)(text), "expected a finite number in [0, 4], got 'nan'");
  text = "c";
  EXPECT_EQ(OneOf("letter", {"a", "b"})(text), "unknown letter 'c'; valid: a, b");
  text = "fastest";
  EXPECT_EQ(AcceptedBy("", [](const std::string& n) { bench::NamedConfig(n); })(text),
            "unknown configuration 'fastest'; valid: default paper baseline faithful");
}

}  // namespace
}  // namespace dfsr::apps
