#include "tests/architecture/layer_check.hpp"

#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace gmaponet::architecture {
namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool isSource(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".cpp" || ext == ".hpp" || ext == ".h" || ext == ".cc" || ext == ".in";
}

}  // namespace

Layers parseLayers(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  Layers layers;
  std::map<std::string, int> declared_at;
  std::vector<std::pair<std::string, std::pair<std::string, int>>> edges;  // from, (to, line)
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    const std::string line = trim(text.substr(0, text.find('#')));
    if (line.empty()) continue;
    const auto colon = line.find(':');
    const std::string where = file.string() + ":" + std::to_string(number);
    if (colon == std::string::npos) throw std::runtime_error(where + ": expected 'folder: folders...'");
    const std::string folder = trim(line.substr(0, colon));
    if (folder.empty() || folder.find_first_of(" \t/") != std::string::npos)
      throw std::runtime_error(where + ": bad folder name '" + folder + "'");
    if (declared_at.count(folder)) throw std::runtime_error(where + ": folder '" + folder + "' declared twice");
    declared_at[folder] = number;
    Layers::Rule rule;
    std::istringstream rest(line.substr(colon + 1));
    for (std::string to; rest >> to;) {
      if (to == "*") {
        rule.any = true;
        continue;
      }
      if (to == folder) throw std::runtime_error(where + ": '" + folder + "' lists itself");
      rule.allowed.insert(to);
      edges.push_back({folder, {to, number}});
    }
    layers.rules[folder] = rule;
  }
  for (const auto& [from, to_line] : edges)
    if (!declared_at.count(to_line.first))
      throw std::runtime_error(file.string() + ":" + std::to_string(to_line.second) + ": '" + from +
                               "' lists undeclared folder '" + to_line.first + "'");
  // No cycle. A `*` folder reaches every other folder, so a folder that lists it closes one.
  std::map<std::string, int> state;  // 0 new, 1 on the stack, 2 done
  std::function<void(const std::string&, std::vector<std::string>&)> visit = [&](const std::string& f,
                                                                                 std::vector<std::string>& stack) {
    state[f] = 1;
    stack.push_back(f);
    const auto& rule = layers.rules.at(f);
    std::set<std::string> next = rule.allowed;
    if (rule.any)
      for (const auto& [g, r] : layers.rules)
        if (g != f) next.insert(g);
    for (const auto& g : next) {
      if (state[g] == 1) {
        std::string cycle;
        bool on = false;
        for (const auto& s : stack) {
          if (s == g) on = true;
          if (on) cycle += s + " -> ";
        }
        throw std::runtime_error(file.string() + ": cycle " + cycle + g);
      }
      if (state[g] == 0) visit(g, stack);
    }
    stack.pop_back();
    state[f] = 2;
  };
  for (const auto& [f, r] : layers.rules) {
    std::vector<std::string> stack;
    if (state[f] == 0) visit(f, stack);
  }
  return layers;
}

std::vector<Violation> checkIncludes(const fs::path& root, const Layers& layers, const std::set<std::string>& skip) {
  std::set<std::string> tops;
  for (const auto& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name[0] == '.' || skip.count(name)) continue;
    if (fs::exists(entry.path() / "CMakeCache.txt")) continue;  // a build tree inside the source tree
    tops.insert(name);
  }
  static const std::regex include_re(R"(^\s*#\s*include\s*["<]([A-Za-z0-9_.\-]+)/([^">]+)[">])");
  std::vector<Violation> violations;
  for (const auto& top : tops) {
    const auto rule = layers.rules.find(top);
    bool has_sources = false;
    for (auto it = fs::recursive_directory_iterator(root / top); it != fs::recursive_directory_iterator(); ++it) {
      if (it->is_directory() && it->path().filename().string()[0] == '.') {
        it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file() || !isSource(it->path())) continue;
      has_sources = true;
      if (rule == layers.rules.end()) continue;
      std::ifstream in(it->path());
      const std::string relative = fs::relative(it->path(), root).generic_string();
      std::string text;
      for (int number = 1; std::getline(in, text); ++number) {
        std::smatch m;
        if (!std::regex_search(text, m, include_re)) continue;
        const std::string to = m[1];
        if (to == top || !tops.count(to)) continue;  // own folder, or a third-party header
        if (rule->second.any || rule->second.allowed.count(to)) continue;
        violations.push_back(
            {relative, number, top + " may not include " + to + " (" + to + "/" + std::string(m[2]) + ")"});
      }
    }
    if (has_sources && rule == layers.rules.end())
      violations.push_back({top + "/", 0, "folder '" + top + "' has C++ files but is not declared in the layers file"});
  }
  return violations;
}

}  // namespace gmaponet::architecture
