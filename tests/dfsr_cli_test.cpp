// The `dfsr` command line (apps/): every subcommand has its own --help listing its options and
// their true defaults, an option of another subcommand is refused naming both, and bad values
// are usage errors (exit 2) naming the option and the valid range or names.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/variants/seams.hpp"
#include "run_options.hpp"
#include "support/run_dfsr.hpp"

namespace dfsr {
namespace {

using testing::Contains;
using Output = testing::DfsrOutput;

/// Runs the dfsr binary with `args` (shell words); stdout and stderr apart.
Output Dfsr(const std::string& args) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dfsr_cli_" + std::to_string(::getpid()));
  const Output o = testing::RunDfsr(args, dir);
  std::filesystem::remove_all(dir);
  return o;
}

struct HelpCase {
  std::string command;
  std::vector<std::string> options;
};

TEST(DfsrCli, EverySubcommandHasItsOwnHelp) {
  const std::vector<HelpCase> cases = {
      {"paper", {"--scenarios", "--configs", "--seed", "--out", "--quiet", "--threads"}},
      {"run", {"--scenario", "--configs", "--coverage", "--check-every", "--batch-ticks"}},
      {"compare-seeds", {"--scenario", "--seeds", "--generators", "--out", "--scale"}},
      {"roadmap",
       {"--map", "--scenario", "--res", "--radius", "--seed-generator", "--door", "--out"}},
      {"render", {"--map", "--scenario", "--figure", "--size", "--slice-z", "--out"}},
      {"bench", {"MATRIX", "--list", "--cell", "--shard", "--jobs", "--db", "--emit-slurm"}},
      {"merge", {"OUT.db", "IN", "--force"}},
      {"report", {"DB", "--where", "--baseline", "--out", "--title", "--no-plots"}},
      {"navigate",
       {"--scenarios", "--experiments", "--trials", "--v-max", "--search", "--linear-solver",
        "--picture-trials"}},
      {"list-variants", {}},
      {"list-scenarios", {}},
  };
  const Output top = Dfsr("--help");
  EXPECT_EQ(top.code, 0) << top.err;
  for (const HelpCase& c : cases) {
    EXPECT_TRUE(Contains(top.out, "\n  " + c.command + " ")) << c.command << " not in\n" << top.out;
    for (const std::string& form : {c.command + " --help", "help " + c.command}) {
      const Output h = Dfsr(form);
      EXPECT_EQ(h.code, 0) << form << ": " << h.err;
      EXPECT_TRUE(Contains(h.out, "Usage: dfsr " + c.command + " ")) << form << ":\n" << h.out;
      for (const std::string& option : c.options)
        EXPECT_TRUE(Contains(h.out, option)) << form << " lacks " << option << ":\n" << h.out;
    }
  }
  // Options of the scenario commands are not listed where they do not apply.
  EXPECT_FALSE(Contains(Dfsr("run --help").out, "--seeds"));
  EXPECT_FALSE(Contains(Dfsr("compare-seeds --help").out, "--stabbing"));
  EXPECT_FALSE(Contains(Dfsr("list-scenarios --help").out, "--seed"));
}

TEST(DfsrCli, HelpShowsTheDefaultConfigurationsChoices) {
  for (const std::string command : {"paper", "run"}) {
    const Output h = Dfsr(command + " --help");
    ASSERT_EQ(h.code, 0) << h.err;
    for (const variants::SeamInfo& info : variants::Seams()) {
      const std::string shown =
          "--" + std::string(info.flag) + " SPEC=" + apps::DefaultSeamSpec(info.seam);
      EXPECT_TRUE(Contains(h.out, shown)) << shown << " not in\n" << h.out;
    }
    for (const std::string& name : bench::NamedConfigNames())
      EXPECT_TRUE(Contains(h.out, name)) << name;
    EXPECT_TRUE(Contains(h.out, "--check-every K:in [0, 1000000]=" +
                                    std::to_string(bench::NamedConfig("default").check_every)));
    EXPECT_TRUE(Contains(h.out, "--root-graph BOOL"));
  }
  EXPECT_TRUE(Contains(Dfsr("paper --help").out, "=[faithful,paper,default]"));
  EXPECT_TRUE(Contains(Dfsr("run --help").out, "=[default]"));
  EXPECT_TRUE(Contains(Dfsr("compare-seeds --help").out, "--out DIR=reports/out/seeds"));
}

struct ErrorCase {
  std::string args;
  std::string message;  ///< Part of stderr.
};

TEST(DfsrCli, UsageErrorsNameTheOptionAndExitWith2) {
  const std::vector<ErrorCase> cases = {
      {"list-scenarios --seeds 5",
       "dfsr list-scenarios: --seeds is not an option of list-scenarios (it is an option of "
       "compare-seeds)"},
      {"compare-seeds --threads 2",
       "--threads is not an option of compare-seeds (it is an option of paper, run, roadmap, "
       "render)"},
      {"bench m.json --configs default",
       "--configs is not an option of bench (it is an option of "
       "paper, run)"},
      {"paper --bogus", "dfsr paper: unknown option '--bogus'"},
      {"list-variants extra", "dfsr list-variants: unexpected argument 'extra'"},
      {"", "dfsr: no command given"},
      {"fly",
       "unknown command 'fly'; commands: paper, run, compare-seeds, roadmap, render, bench, "
       "merge"},
      {"run --scenario cluster --threads x",
       "--threads: expected an integer in [0, 1024], got 'x'"},
      {"run --scenario cluster --threads -1", "--threads: expected an integer in [0, 1024]"},
      {"run --scenario cluster --coverage 1.5",
       "--coverage: expected a finite number in (0, 1], got '1.5'"},
      {"run --scenario cluster --coverage 0", "--coverage: expected a finite number in (0, 1]"},
      {"run --scenario cluster --scale 4.5", "--scale: expected a finite number in (0, 4]"},
      {"run --scenario cluster --ticks 0", "--ticks: expected an integer in [1, 1000000]"},
      {"run --scenario cluster --root-graph maybe", "--root-graph: unknown value 'maybe'"},
      {"run --scenario cluster --seed-generator nope",
       "--seed-generator: unknown seed variant 'nope'"},
      {"run --scenario cluster --door \"chebyshev(nope=1)\"", "--door:"},
      {"run", "dfsr run: --scenario or --map is required"},
      {"paper --scenarios cluster,mars", "--scenarios: unknown scenario 'mars'; valid: cluster"},
      {"paper --configs default,fastest", "--configs: unknown configuration 'fastest'"},
      {"compare-seeds --seeds 0", "--seeds: expected an integer in [1, 10000000]"},
      {"compare-seeds --generators rils,nope", "--generators: unknown seed variant 'nope'"},
      {"bench m.json --jobs 0", "--jobs: expected an integer in [1, 4096], got '0'"},
      {"bench m.json --shard 1", "--shard"},
      {"bench m.json --shards 4", "--shards requires --emit-slurm"},
      {"bench m.json --expect-key abc", "--expect-key requires --cell"},
      {"bench m.json --cell 1 --emit-slurm d", "excludes"},
      {"bench", "dfsr bench: MATRIX is required"},
      {"merge out.db", "dfsr merge: IN is required"},
      {"report", "dfsr report: DB is required"},
  };
  for (const ErrorCase& c : cases) {
    const Output o = Dfsr(c.args);
    EXPECT_EQ(o.code, 2) << c.args << ": " << o.err;
    EXPECT_TRUE(Contains(o.err, c.message)) << c.args << ": expected '" << c.message << "' in\n"
                                            << o.err;
    EXPECT_TRUE(o.out.empty()) << c.args << ": " << o.out;
  }
}

// `dfsr navigate --db` keeps the blocked-path trial's snapshots and `dfsr report` draws them:
// the whole path through the binary (about a second on the half-size cluster map).
TEST(DfsrCli, NavigateIntoADatabaseAndItsReportsPictures) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dfsr_cli_nav_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::string db = (dir / "r.db").string();
  const Output nav = testing::RunDfsr(
      "navigate --experiments blocked --scenarios cluster --scale 0.5 --quiet --db " + db +
          " --out " + (dir / "nav").string(),
      dir);
  ASSERT_EQ(nav.code, 0) << nav.err;
  EXPECT_TRUE(Contains(nav.out, "| cluster | blocked |")) << nav.out;
  const Output rep =
      testing::RunDfsr("report " + db + " --no-plots --out " + (dir / "report").string(), dir);
  ASSERT_EQ(rep.code, 0) << rep.err;
  std::size_t pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "report" / "navigation"))
    pngs += e.path().extension() == ".png" && std::filesystem::file_size(e.path()) > 1000;
  EXPECT_GE(pngs, 1U);
  std::ifstream in(dir / "report" / "report.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(Contains(md, "## Navigation pictures"));
  EXPECT_TRUE(Contains(md, "](navigation/cluster-blocked-0-event"));
  EXPECT_TRUE(Contains(rep.err, std::to_string(pngs) + " navigation pictures")) << rep.err;
  std::filesystem::remove_all(dir);
}

// `dfsr navigate --pairs` flies only the listed pairs of the draw, in every cell; `--evade
// sweep` and `--evade predicted` are cells of their own; a bad evasion or horizon is a usage
// error naming the choices.
TEST(DfsrCli, NavigateFliesTheListedPairsAndTheSweepEvasionIsACell) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dfsr_cli_pairs_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Output nav = testing::RunDfsr(
      "navigate --experiments random --scenarios sparse --scale 0.5 --pairs 3,1 --evade "
      "on,sweep,predicted "
      "--replan-trigger trajectory_invalid --quiet --out " +
          (dir / "nav").string(),
      dir);
  ASSERT_EQ(nav.code, 0) << nav.err;
  std::ifstream in(dir / "nav" / "navigation.jsonl");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 6U);  // Pairs 1 and 3, each in the three cells.
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string index = i < 3 ? "\"index\":1," : "\"index\":3,";
    EXPECT_TRUE(Contains(lines[i], index)) << i << ": " << lines[i].substr(0, 300);
  }
  EXPECT_TRUE(Contains(lines[1], "\"evade_sweep\":true"));
  EXPECT_FALSE(Contains(lines[0], "\"evade_sweep\""));
  EXPECT_TRUE(Contains(lines[2], "\"evade_predicted\":true"));
  EXPECT_TRUE(Contains(lines[2], "\"evade_horizon_s\":2.0"));
  EXPECT_FALSE(Contains(lines[0], "\"evade_predicted\":true"));
  EXPECT_FALSE(Contains(lines[1], "\"evade_predicted\":true"));
  EXPECT_TRUE(Contains(nav.out, "| sweep |")) << nav.out;
  EXPECT_TRUE(Contains(nav.out, "| predicted |")) << nav.out;
  EXPECT_EQ(Dfsr("navigate --evade predicted --evade-horizon 0").code, 2);
  const Output bad = Dfsr("navigate --evade sideways");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(Contains(bad.err, "sweep")) << bad.err;
  std::filesystem::remove_all(dir);
}

TEST(DfsrCli, VersionAndListings) {
  const Output v = Dfsr("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("dfsr ", 0), 0U) << v.out;
  const Output s = Dfsr("list-scenarios");
  EXPECT_EQ(s.code, 0);
  // Each name on its own line, then its description, indented.
  EXPECT_EQ(s.out.rfind("cluster\n    cluster: ", 0), 0U) << s.out;
  for (const char* name : {"\nsparse\n", "\nreal\n", "\ncluster_paper\n", "\nsparse_paper\n"})
    EXPECT_TRUE(Contains(s.out, name)) << s.out;
}

}  // namespace
}  // namespace dfsr
