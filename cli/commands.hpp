#pragma once
/// @file Each `gmaponet` subcommand registers itself and returns the function that runs it.
/// Exit codes: 0 success, 1 the planner or solver found no solution, 2 bad input or usage.

#include <functional>

#include <CLI/CLI.hpp>

namespace gmaponet::cli {

using CommandFn = std::function<int()>;

CommandFn addPlanCommand(CLI::App& app);
CommandFn addBenchCommand(CLI::App& app);
CommandFn addSolveCommand(CLI::App& app);
CommandFn addRouteCommand(CLI::App& app);
CommandFn addExportCommand(CLI::App& app);
CommandFn addTrainCommand(CLI::App& app);
CommandFn addEvalCommand(CLI::App& app);
CommandFn addExperimentCommand(CLI::App& app);
CommandFn addFlyCommand(CLI::App& app);
CommandFn addMergeCommand(CLI::App& app);

}  // namespace gmaponet::cli
