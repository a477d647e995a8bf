#pragma once
// Helpers shared by the test suites.

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

namespace gmaponet::test {

/// Path of a file in data/ (Moving AI, OctoMap, VRP benchmark data; provenance in data/README.md).
inline std::string dataPath(const std::string& relative) { return std::string(GMAPONET_DATA_DIR) + "/" + relative; }

/// What `settings.validate()` throws as std::invalid_argument, or "" when it accepts the settings.
template <class Settings>
std::string validationMessage(const Settings& settings) {
  try {
    settings.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// A fresh, empty folder under the system temp folder, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("gmaponet-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Writes `content` to `name` inside the folder and returns the full path.
  std::string write(const std::string& name, const std::string& content) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// Whole content of a file.
inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace gmaponet::test
