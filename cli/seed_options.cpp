#include "cli/seed_options.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <vector>

#include "study/study.hpp"

namespace gmaponet::cli {

namespace {

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

}  // namespace

CLI::Option* addSeedOption(CLI::App& app, std::uint64_t& seed, const std::string& description) {
  CLI::Option* opt = app.add_option("--seed,--seeds", seed, description + " (--seeds: the same, naming one seed)");
  opt->capture_default_str();
  // A plain number converts as before; a list must name exactly one seed.
  opt->transform(CLI::Validator(
      [](std::string& value) -> std::string {
        if (allDigits(value)) return {};
        std::vector<std::uint64_t> seeds;
        try {
          seeds = study::parseSeedList(value);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        if (seeds.size() != 1) {
          return "this command takes one seed; '" + value + "' names " + std::to_string(seeds.size()) +
                 " (run the command once per seed)";
        }
        value = std::to_string(seeds.front());
        return {};
      },
      "", "one seed"));
  return opt;
}

CLI::Option* addSeedListOption(CLI::App& app, std::string& seeds, const std::string& description) {
  CLI::Option* list = app.add_option("--seeds", seeds, description + ": a list, e.g. 1-10, 3, 1,4,9, 1-3,8");
  list->capture_default_str();
  CLI::Option* one = app.add_option_function<std::uint64_t>(
      "--seed", [&seeds](const std::uint64_t& s) { seeds = std::to_string(s); }, "One seed N: the same as --seeds N");
  one->excludes(list);
  return list;
}

}  // namespace gmaponet::cli
