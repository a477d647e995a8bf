#pragma once
/// @file The layering of the source tree as docs/layers.txt declares it, and the check of every
/// `#include` against it. Used by the Layers test on the real tree and on planted copies of it.

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace gmaponet::architecture {

/// docs/layers.txt: folder -> folders its files may include (besides its own); `any` for `*`.
struct Layers {
  struct Rule {
    bool any = false;
    std::set<std::string> allowed;
  };
  std::map<std::string, Rule> rules;
};

/// Parses the layers file. Throws std::runtime_error naming the file and line of a malformed line,
/// a folder declared twice, an edge to an undeclared folder, a self edge or a cycle.
Layers parseLayers(const std::filesystem::path& file);

/// One `#include` the layers do not allow, or a folder with C++ files that they do not declare.
struct Violation {
  std::string file;     ///< relative to the root
  int line = 0;         ///< 0 for an undeclared folder
  std::string message;  ///< e.g. "core may not include rl (rl/policy.hpp)"
};

/// Checks every .cpp/.hpp/.h/.in file under `root`'s top-level folders against `layers`. Includes
/// whose first component is not a top-level folder of `root` (third-party headers) are ignored;
/// folders with no C++ file (data/, docs/, ...) need no declaration. Skips hidden folders, build
/// trees (a top-level folder with a CMakeCache.txt) and any top-level folder named in `skip`.
std::vector<Violation> checkIncludes(const std::filesystem::path& root, const Layers& layers,
                                     const std::set<std::string>& skip = {});

}  // namespace gmaponet::architecture
