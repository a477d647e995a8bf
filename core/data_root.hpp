#pragma once
/// @file Where the program finds the data it ships (the trained policy under models/): the one place
/// every default path goes through.

#include <filesystem>
#include <string>

namespace gmaponet::core {

/// The environment variable that overrides the data folder.
inline constexpr const char* kDataDirVariable = "GMAPONET_DATA_DIR";

/// The folder holding the shipped data (`models/gmaponet-3d/`, ...) and how it was found.
struct DataRoot {
  std::filesystem::path path;
  /// "GMAPONET_DATA_DIR", "installed" (next to the executable) or "source tree".
  std::string origin;
};

/// The data folder, looked up in this order:
///   1. $GMAPONET_DATA_DIR when set and not empty (it must be a folder);
///   2. `<folder of the executable>/../share/gmaponet` when it exists (an installed copy, as
///      `cmake --install` and the .deb lay it out);
///   3. the source tree the program was built from (a build tree run in place).
/// Throws InputError naming GMAPONET_DATA_DIR when the variable names no folder, or when none of
/// the three exists.
DataRoot dataRoot();

/// The shipped policy, `dataRoot()/models/gmaponet-3d`: the default of every `--policy`. Throws
/// InputError (as dataRoot(), or when that folder holds no policy.pt) with a message that says how
/// to give one.
std::filesystem::path defaultPolicyDir();

}  // namespace gmaponet::core
