#include "core/output_files.hpp"

#include <fstream>
#include <random>
#include <stdexcept>
#include <system_error>

namespace gmaponet::core {

namespace fs = std::filesystem;

void writeFileAtomic(const fs::path& path, const std::string& content) {
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw std::runtime_error(folder.string() + ": cannot create folder: " + ec.message());
  std::random_device rd;
  const fs::path tmp = folder / ("." + path.filename().string() + ".tmp" + std::to_string(rd()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp.string() + ": cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw std::runtime_error(path.string() + ": write failed");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw std::runtime_error(path.string() + ": cannot move into place: " + ec.message());
  }
}

void OutputSet::add(const std::string& name, std::string content) {
  for (auto& f : files_) {
    if (f.first == name) {
      f.second = std::move(content);
      return;
    }
  }
  files_.emplace_back(name, std::move(content));
}

std::vector<fs::path> OutputSet::commit() {
  std::vector<fs::path> written;
  try {
    for (const auto& [name, content] : files_) {
      const fs::path p = folder_ / name;
      writeFileAtomic(p, content);
      written.push_back(p);
    }
  } catch (...) {
    std::error_code ec;
    for (const auto& p : written) fs::remove(p, ec);
    throw;
  }
  return written;
}

std::vector<std::string> OutputSet::names() const {
  std::vector<std::string> out;
  for (const auto& f : files_) out.push_back(f.first);
  return out;
}

}  // namespace gmaponet::core
