#include "cli/help_markdown.hpp"

#include <algorithm>
#include <iostream>
#include <set>
#include <sstream>
#include <vector>

namespace gmaponet::cli {

namespace {

/// One table cell: no line breaks, `|` escaped, `<` not read as HTML.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n' || c == '\r') {
      out += ' ';
    } else if (c == '|') {
      out += "\\|";
    } else if (c == '<') {
      out += "&lt;";
    } else {
      out += c;
    }
  }
  return out;
}

std::string code(const std::string& text) {
  return text.empty() ? std::string{} : "`" + cell(text) + "`";
}

/// Every spelling of an option, the preferred (first long) one first.
std::vector<std::string> spellings(const CLI::Option& opt) {
  std::vector<std::string> names;
  for (const auto& l : opt.get_lnames()) names.push_back("--" + l);
  for (const auto& s : opt.get_snames()) names.push_back("-" + s);
  if (names.empty()) names.push_back(opt.get_name(true));
  return names;
}

std::string joinCodes(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + code(n);
  return s;
}

/// The options an option needs or excludes, by preferred name, sorted (the sets are keyed by pointer).
std::vector<std::string> names(const std::set<CLI::Option*>& options) {
  std::vector<std::string> out;
  for (const CLI::Option* o : options) out.push_back(spellings(*o).front());
  std::sort(out.begin(), out.end());
  return out;
}

bool isHelp(const CLI::App& app, const CLI::Option* opt) {
  return opt == app.get_help_ptr() || opt == app.get_help_all_ptr();
}

std::string valueOf(const CLI::Option& opt) {
  if (opt.get_type_size_max() == 0 || opt.get_items_expected_max() == 0) return "flag";
  std::string type = opt.get_type_name();
  if (opt.get_expected_max() > 1 && !opt.get_positional()) type += " …";
  if (opt.get_delimiter() != '\0') type += std::string(" (list, `") + opt.get_delimiter() + "`-separated)";
  return type;
}

/// `text` as a sentence, so that the notes appended after it read as sentences too.
std::string sentence(std::string text) {
  if (!text.empty() && text.back() != '.') text += '.';
  return text;
}

std::string describe(const CLI::Option& opt) {
  std::string d = sentence(opt.get_description());
  if (opt.get_required()) d = "**Required.** " + d;
  const auto needs = names(opt.get_needs());
  if (!needs.empty()) d += " Needs " + joinCodes(needs) + ".";
  const auto excludes = names(opt.get_excludes());
  if (!excludes.empty()) d += " Excludes " + joinCodes(excludes) + ".";
  if (!opt.get_envname().empty()) d += " Environment: " + code(opt.get_envname()) + ".";
  return d;
}

std::string usage(const CLI::App& app, const std::string& prefix) {
  std::string u = prefix;
  bool options = false;
  for (const CLI::Option* opt : app.get_options()) {
    if (!opt->get_positional() && !isHelp(app, opt)) options = true;
  }
  if (options) u += " [OPTIONS]";
  for (const CLI::Option* opt : app.get_options()) {
    if (!opt->get_positional()) continue;
    const bool many = opt->get_expected_max() > 1 || opt->get_items_expected_max() > 1;
    u += " " + std::string(opt->get_required() ? "" : "[") + opt->get_name(true) + (many ? "…" : "") +
         (opt->get_required() ? "" : "]");
  }
  return u;
}

void optionTable(std::ostream& os, const CLI::App& app, bool with_help) {
  std::vector<const CLI::Option*> shown;
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->get_group().empty()) continue;  // hidden
    if (!with_help && isHelp(app, opt)) continue;
    shown.push_back(opt);
  }
  if (shown.empty()) return;
  os << "| option | aliases | value | default | description |\n|---|---|---|---|---|\n";
  for (const CLI::Option* opt : shown) {
    std::vector<std::string> all = spellings(*opt);
    const std::string first = opt->get_positional() ? opt->get_name(true) : all.front();
    if (!opt->get_positional()) all.erase(all.begin());
    else all.clear();
    os << "| " << code(first) << " | " << joinCodes(all) << " | " << cell(valueOf(*opt)) << " | "
       << code(opt->get_default_str()) << " | " << cell(describe(*opt)) << " |\n";
  }
  os << "\n";
}

std::vector<const CLI::App*> commands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* sub) { return !sub->get_name().empty() && !sub->get_group().empty(); });
}

}  // namespace

std::string helpMarkdown(const CLI::App& app) {
  // Not app.get_name(): after parsing it is argv[0], a path that differs between builds.
  const std::string exe = "gmaponet";
  std::ostringstream os;
  os << "# Command-line reference\n\n"
     << "Generated from the program's own option definitions by `" << exe
     << " --help-markdown` (`scripts/gen_cli_docs.sh` writes this page; a test fails when it differs from the "
        "program). Do not edit it by hand.\n\n"
     << cell(app.get_description()) << "\n\n"
     << "Usage: `" << exe << " COMMAND [OPTIONS]`. Every command also takes `-h`, `--help`.\n\n";
  if (!app.get_footer().empty()) os << app.get_footer() << "\n\n";
  os << "| command | what it does |\n|---|---|\n";
  for (const CLI::App* sub : commands(app)) {
    os << "| [`" << sub->get_name() << "`](#" << exe << "-" << sub->get_name() << ") | "
       << cell(sub->get_description()) << " |\n";
  }
  os << "\n## Global options\n\n";
  optionTable(os, app, true);
  for (const CLI::App* sub : commands(app)) {
    os << "## " << exe << " " << sub->get_name() << "\n\n" << cell(sub->get_description()) << "\n\n";
    if (!sub->get_aliases().empty()) {
      std::vector<std::string> aliases(sub->get_aliases().begin(), sub->get_aliases().end());
      os << "Aliases: " << joinCodes(aliases) << ".\n\n";
    }
    os << "Usage: `" << usage(*sub, exe + " " + sub->get_name()) << "`\n\n";
    optionTable(os, *sub, false);
  }
  std::string text = os.str();
  while (text.size() > 1 && text[text.size() - 1] == '\n' && text[text.size() - 2] == '\n') text.pop_back();
  return text;
}

void addHelpMarkdownFlag(CLI::App& app) {
  app.add_flag_callback(
      "--help-markdown",
      [&app] {
        std::cout << helpMarkdown(app);
        throw CLI::Success();
      },
      "Print the command-line reference as Markdown (docs/cli.md) and exit");
}

}  // namespace gmaponet::cli
