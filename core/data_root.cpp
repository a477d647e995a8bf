#include "core/data_root.hpp"

#include <cstdlib>
#include <system_error>

#include "core/error.hpp"

namespace gmaponet::core {

namespace fs = std::filesystem;

namespace {

bool isFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// The running executable's folder (Linux: /proc/self/exe, symbolic links resolved); empty when
// it cannot be read.
fs::path executableFolder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

DataRoot dataRoot() {
  if (const char* env = std::getenv(kDataDirVariable); env != nullptr && *env != '\0') {
    if (!isFolder(env)) {
      throw InputError("environment", kDataDirVariable,
                       "'" + std::string(env) +
                           "' is not a folder (it should hold models/gmaponet-3d/, as <prefix>/share/gmaponet "
                           "does; unset it to use the installed data)");
    }
    return {fs::path(env), kDataDirVariable};
  }
  // GMAPONET_INSTALL_DATA_FROM_BIN: the installed data folder relative to the installed executable
  // (or absolute), from the install layout (core/CMakeLists.txt).
  const fs::path installed = fs::path(GMAPONET_INSTALL_DATA_FROM_BIN);
  if (installed.is_absolute()) {
    if (isFolder(installed)) return {installed, "installed"};
  } else if (const fs::path bin = executableFolder(); !bin.empty()) {
    const fs::path candidate = (bin / installed).lexically_normal();
    if (isFolder(candidate)) return {candidate, "installed"};
  }
  // GMAPONET_SOURCE_TREE: the source tree this binary was built from.
  if (isFolder(GMAPONET_SOURCE_TREE)) return {fs::path(GMAPONET_SOURCE_TREE), "source tree"};
  throw InputError("environment", kDataDirVariable,
                   "no data folder found (neither an installed share/gmaponet beside the executable nor the source "
                   "tree it was built from): set it to the folder holding models/gmaponet-3d/");
}

fs::path defaultPolicyDir() {
  const DataRoot root = dataRoot();
  const fs::path dir = root.path / "models" / "gmaponet-3d";
  std::error_code ec;
  if (!fs::is_regular_file(dir / "policy.pt", ec)) {
    throw InputError(dir.string(), "policy.pt",
                     "no shipped policy here (data folder: " + root.origin + "); give --policy DIR, or set " +
                         kDataDirVariable + " to a folder holding models/gmaponet-3d/");
  }
  return dir;
}

}  // namespace gmaponet::core
