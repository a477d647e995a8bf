#pragma once
/// @file One spelling of the seed options in every command: `--seed N` for one seed, `--seeds LIST`
/// for a list ("1-10", "3", "1,4,9", "1-3,8": ascending, each seed once). Every command that takes
/// seeds accepts both names.

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace gmaponet::cli {

/// A command that takes one seed: `--seed N` into `seed`. `--seeds` is the same option (a command
/// line's count of "--seed" sees either name): a list that names one seed ("7", "7-7") is that seed,
/// a list of several is a usage error (exit 2).
CLI::Option* addSeedOption(CLI::App& app, std::uint64_t& seed, const std::string& description);

/// A command that takes a list: `--seeds LIST` into `seeds` (the text, read by
/// study::parseSeedList), and `--seed N`, the list {N}. The two exclude each other.
CLI::Option* addSeedListOption(CLI::App& app, std::string& seeds, const std::string& description);

}  // namespace gmaponet::cli
