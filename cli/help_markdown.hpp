#pragma once
/// @file `gmaponet --help-markdown`: the command-line reference as Markdown, read from the CLI11 app
/// itself (every command's description, usage, options, aliases and defaults), so that docs/cli.md
/// is generated (scripts/gen_cli_docs.sh) and a test fails when it drifts from the code.

#include <string>

#include <CLI/CLI.hpp>

namespace gmaponet::cli {

/// The Markdown reference of `app` and its subcommands, in the order they were added.
std::string helpMarkdown(const CLI::App& app);

/// Adds `--help-markdown` to `app`: prints helpMarkdown(app) and exits 0. Call after every
/// subcommand is added (the flag itself is listed among the global options).
void addHelpMarkdownFlag(CLI::App& app);

}  // namespace gmaponet::cli
