// The `gmaponet` executable: thin argument parsing over the libraries.

#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "cli/help_markdown.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  using namespace gmaponet;
  CLI::App app{"gmaponet: learned + optimised path planning for logistics UAVs (G-MAPONet, Drones 2025, 9, 871)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gmaponet " GMAPONET_VERSION);  // project() version (cli/CMakeLists.txt)
  app.footer(
      "Exit codes: 0 success; 1 no solution (plan: no path or no usable trajectory; solve: a leg or a check failed; "
      "bench, fly: nothing solved; route: a solution infeasible); 2 bad input or usage (one message on stderr naming "
      "the file and the field; no output written); 3 internal error; 130 / 143 (128 + the signal) when SIGINT / "
      "SIGTERM stopped bench, train or experiment (the results so far are written, marked incomplete).");
  std::map<CLI::App*, cli::CommandFn> commands;
  const auto add = [&](const char* name, cli::CommandFn (*adder)(CLI::App&)) {
    cli::CommandFn fn = adder(app);
    commands[app.get_subcommand(name)] = std::move(fn);
  };
  add("plan", &cli::addPlanCommand);
  add("bench", &cli::addBenchCommand);
  add("solve", &cli::addSolveCommand);
  add("route", &cli::addRouteCommand);
  add("export", &cli::addExportCommand);
  add("train", &cli::addTrainCommand);
  add("eval", &cli::addEvalCommand);
  add("experiment", &cli::addExperimentCommand);
  add("fly", &cli::addFlyCommand);
  add("merge", &cli::addMergeCommand);
  cli::addHelpMarkdownFlag(app);  // after the commands: it lists them
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version, --help-markdown
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (auto* sub : app.get_subcommands()) {
      const auto it = commands.find(sub);
      if (it != commands.end()) return it->second();
    }
    std::cerr << "gmaponet: error: no command given (see --help)\n";
    return 2;
  } catch (const core::InputError& e) {
    std::cerr << "gmaponet: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "gmaponet: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "gmaponet: internal error: " << e.what() << "\n";
    return 3;
  }
}
