// dfsr: the command-line tool. One CLI11 subcommand per verb, each with its own options
// (apps/commands.hpp); `dfsr SUB --help` lists them with their defaults. Usage errors name the
// subcommand and the option; an option of another subcommand says which.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/planning/nav_seams.hpp"
#include "dfsr/variants/registry.hpp"
#include "validators.hpp"

namespace {

using dfsr::apps::Command;

/// Exit code of usage and runtime errors alike (scripts test for 0, 2 and 3: checks failed).
constexpr int kErrorExit = 2;

/// The subcommands users see, in the order of `dfsr --help`.
std::vector<CLI::App*> Verbs(CLI::App& dfsr) {
  return dfsr.get_subcommands([](CLI::App* sub) { return !sub->get_group().empty(); });
}

std::vector<std::string> VerbNames(CLI::App& dfsr) {
  std::vector<std::string> names;
  for (CLI::App* sub : Verbs(dfsr)) names.push_back(sub->get_name());
  return names;
}

/// Why a command did not take all its arguments: the first argument it left, or "" if none.
/// An option of other subcommands names them.
std::string LeftoverMessage(CLI::App& dfsr, const CLI::App& command) {
  const std::vector<std::string> rest = command.remaining();
  for (const std::string& arg : rest) {
    if (arg.size() < 2 || arg[0] != '-' || arg == "--") continue;
    const std::string option = arg.substr(0, arg.find('='));
    std::vector<std::string> owners;
    for (CLI::App* sub : Verbs(dfsr))
      if (sub != &command && sub->get_option_no_throw(option) != nullptr)
        owners.push_back(sub->get_name());
    if (owners.empty()) return "unknown option '" + option + "'";
    std::string message = option + " is not an option of ";
    message += &command == &dfsr ? "dfsr" : command.get_name();
    message += " (it is an option of " + dfsr::apps::JoinComma(owners) + ")";
    return message;
  }
  if (!rest.empty()) return "unexpected argument '" + rest.front() + "'";
  return "";
}

/// Prints a usage error of the chosen subcommand (or of dfsr itself) and returns the exit code.
int UsageError(CLI::App& dfsr, const std::string& message) {
  const std::vector<CLI::App*> chosen = dfsr.get_subcommands();  // The parsed ones.
  const std::string who = chosen.empty() ? "dfsr" : "dfsr " + chosen.front()->get_name();
  std::cerr << who << ": " << message << "\nRun '" << who << " --help' for "
            << (chosen.empty() ? "the commands." : "its options.") << "\n";
  return kErrorExit;
}

/// The message of a failed parse: leftovers first (they are usually the cause of the rest).
std::string ParseErrorMessage(CLI::App& dfsr, const CLI::ParseError& e) {
  const std::vector<CLI::App*> chosen = dfsr.get_subcommands();
  if (!chosen.empty()) {
    std::string leftover = LeftoverMessage(dfsr, *chosen.front());
    if (!leftover.empty()) return leftover;
    return e.what();
  }
  // No subcommand parsed: the first argument is not one.
  const std::vector<std::string> rest = dfsr.remaining();
  if (rest.empty()) return "no command given";
  if (rest.front().rfind('-', 0) == 0) return "unknown option '" + rest.front() + "'";
  return "unknown command '" + rest.front() +
         "'; commands: " + dfsr::apps::JoinComma(VerbNames(dfsr));
}

Command AddListVariantsCommand(CLI::App& dfsr) {
  CLI::App* cmd =
      dfsr.add_subcommand("list-variants", "every seam, variant, summary and parameter");
  return {cmd, [] {
            std::cout << dfsr::variants::DescribeVariants()
                      << dfsr::planning::DescribeNavigationVariants();
            return 0;
          }};
}

Command AddListScenariosCommand(CLI::App& dfsr) {
  CLI::App* cmd = dfsr.add_subcommand("list-scenarios", "the built-in scenarios");
  return {cmd, [] {
            for (const auto& n : dfsr::datasets::ScenarioNames())
              std::cout << n << "\n    " << dfsr::datasets::ScenarioDescription(n) << "\n";
            return 0;
          }};
}

/// `dfsr help [SUB]`: the same as `dfsr [SUB] --help` (not listed).
Command AddHelpCommand(CLI::App& dfsr) {
  CLI::App* cmd = dfsr.add_subcommand("help", "");
  cmd->group("");
  auto verb = std::make_shared<std::string>();
  cmd->add_option("SUB", *verb, "a subcommand")
      ->check(dfsr::apps::OneOf("command", VerbNames(dfsr)));
  return {cmd, [&dfsr, verb] {
            std::cout << (verb->empty() ? dfsr.help() : dfsr.get_subcommand(*verb)->help("dfsr"));
            return 0;
          }};
}

/// Builds the command line, parses it and runs the chosen subcommand; returns the exit code.
/// Usage errors are handled here; runtime errors (dfsr::Error) propagate.
int Dfsr(int argc, char** argv) {
  CLI::App dfsr("dfsr - dynamic free-space roadmaps for quadrotor motion planning", "dfsr");
  dfsr.set_version_flag("--version", std::string("dfsr ") + DFSR_VERSION);
  dfsr.require_subcommand(1);
  dfsr.allow_extras();  // Leftovers get dfsr's own messages (LeftoverMessage).
  // As before CLI11: an option given twice takes its last value.
  dfsr.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  std::vector<Command> commands = {dfsr::apps::AddPaperCommand(dfsr),
                                   dfsr::apps::AddRunCommand(dfsr),
                                   dfsr::apps::AddCompareSeedsCommand(dfsr),
                                   dfsr::apps::AddRoadmapCommand(dfsr),
                                   dfsr::apps::AddRenderCommand(dfsr),
                                   dfsr::apps::AddBenchCommand(dfsr),
                                   dfsr::apps::AddMergeCommand(dfsr),
                                   dfsr::apps::AddReportCommand(dfsr),
                                   dfsr::apps::AddNavigateCommand(dfsr),
                                   AddListVariantsCommand(dfsr),
                                   AddListScenariosCommand(dfsr)};
  commands.push_back(AddHelpCommand(dfsr));  // Last: it validates the names of the others.
  for (const Command& c : commands) c.app->allow_extras();
  dfsr.footer("`dfsr SUB --help` lists a subcommand's options and their defaults.");

  try {
    dfsr.parse(argc, argv);
    std::string leftover = LeftoverMessage(dfsr, dfsr);
    for (const Command& c : commands)
      if (leftover.empty() && c.app->parsed()) leftover = LeftoverMessage(dfsr, *c.app);
    if (!leftover.empty()) return UsageError(dfsr, leftover);
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
    return UsageError(dfsr, "no command given");
  } catch (const CLI::ParseError& e) {  // Also from a command's own checks (bench --shard).
    if (e.get_exit_code() == 0) return dfsr.exit(e);  // --help, --version.
    return UsageError(dfsr, ParseErrorMessage(dfsr, e));
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Dfsr(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dfsr: error: " << e.what() << "\n";
    return kErrorExit;
  }
}
