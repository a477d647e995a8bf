#include "core/output_files.hpp"

#include <cerrno>
#include <cstdio>

#include <fcntl.h>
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

namespace {

// A new hidden folder beside `folder` (.NAME.<kind>-XXXX), on the same filesystem so that renames out
// of it are atomic.
fs::path makeStagingFolder(const fs::path& folder, const std::string& kind = "staging") {
  const fs::path parent = folder.has_parent_path() ? folder.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error(parent.string() + ": cannot create folder: " + ec.message());
  std::random_device rd;
  for (int attempt = 0; attempt < 16; ++attempt) {
    const fs::path staging = parent / ("." + folder.filename().string() + "." + kind + "-" + std::to_string(rd()));
    if (fs::create_directory(staging, ec)) return staging;
    if (ec) throw std::runtime_error(staging.string() + ": cannot create folder: " + ec.message());
  }
  throw std::runtime_error(folder.string() + ": cannot create a staging folder beside it");
}

bool isWorkingDirectory(const fs::path& folder) {
  std::error_code ec;
  return fs::equivalent(folder, fs::current_path(), ec);
}

}  // namespace

std::vector<fs::path> OutputSet::commit() {
  // `plan --out .`: the folder name has no filename part; work on its canonical form.
  const fs::path folder = fs::absolute(folder_).lexically_normal();
  const fs::path target = folder.has_filename() ? folder : folder.parent_path();
  const fs::path staging = makeStagingFolder(target);
  std::vector<fs::path> written;
  std::vector<fs::path> moved;
  std::error_code ec;
  try {
    for (const auto& [name, content] : files_) writeFileAtomic(staging / name, content);
    for (const auto& [name, content] : files_) written.push_back(folder_ / name);
    const bool empty_target = !fs::exists(target) || (fs::is_directory(target) && fs::is_empty(target));
    if (empty_target && !isWorkingDirectory(target)) {
      fs::rename(staging, target, ec);  // replaces an empty folder: one step, all files at once
      if (!ec) return written;
      // A concurrent writer created the folder meanwhile: fall through to moving file by file.
      ec.clear();
    }
    for (const auto& [name, content] : files_) {
      const fs::path to = target / name;
      fs::create_directories(to.parent_path(), ec);
      if (ec) throw std::runtime_error(to.parent_path().string() + ": cannot create folder: " + ec.message());
      fs::rename(staging / name, to, ec);
      if (ec) throw std::runtime_error(to.string() + ": cannot move into place: " + ec.message());
      moved.push_back(to);
    }
    fs::remove_all(staging, ec);
  } catch (...) {
    std::error_code ignore;
    for (const auto& p : moved) fs::remove(p, ignore);
    fs::remove_all(staging, ignore);
    throw;
  }
  return written;
}

namespace {

// Removes the .NAME.swap-* folders that killed commitReplacing() calls left beside `target`.
void removeLeftSwapFolders(const fs::path& target) {
  const std::string prefix = "." + target.filename().string() + ".swap-";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && entry.is_directory(ec)) fs::remove_all(entry.path(), ec);
  }
}

// Whether every entry of `target` that the new set does not replace can be carried over by a hard
// link (regular files); fills `keep` with them.
bool collectKept(const fs::path& target, const std::vector<std::string>& queued, const std::vector<std::string>& drop,
                 std::vector<fs::path>& keep) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(target, ec)) {
    const std::string name = entry.path().filename().string();
    const auto listed = [&](const std::vector<std::string>& names) {
      for (const auto& n : names)
        if (n == name) return true;
      return false;
    };
    if (listed(queued) || listed(drop)) {
      if (!entry.is_symlink(ec) && entry.is_directory(ec)) return false;  // a folder replaced by a file
      continue;
    }
    if (entry.is_symlink(ec) || !entry.is_regular_file(ec)) return false;
    keep.push_back(entry.path());
  }
  return !ec;
}

}  // namespace

std::vector<fs::path> OutputSet::commitReplacing(const std::vector<std::string>& drop) {
  const fs::path folder = fs::absolute(folder_).lexically_normal();
  const fs::path target = folder.has_filename() ? folder : folder.parent_path();
  std::error_code ec;
  const auto fallback = [&] {
    std::vector<fs::path> written = commit();
    std::error_code ignore;
    for (const auto& name : drop) {
      bool queued = false;
      for (const auto& f : files_) queued = queued || f.first == name;
      if (!queued) fs::remove(target / name, ignore);
    }
    return written;
  };
  if (!fs::is_directory(target, ec) || fs::is_empty(target, ec)) return fallback();  // new folder: one rename
  if (isWorkingDirectory(target)) return fallback();
  std::vector<std::string> queued;
  for (const auto& f : files_) {
    if (f.first.find('/') != std::string::npos) return fallback();
    queued.push_back(f.first);
  }
  std::vector<fs::path> keep;
  if (!collectKept(target, queued, drop, keep)) return fallback();
  removeLeftSwapFolders(target);
  const fs::path staging = makeStagingFolder(target, "swap");
  try {
    for (const auto& [name, content] : files_) writeFileAtomic(staging / name, content);
    for (const auto& p : keep) {
      fs::create_hard_link(p, staging / p.filename(), ec);
      if (ec) throw std::runtime_error(p.string() + ": cannot link into the new folder: " + ec.message());
    }
  } catch (...) {
    std::error_code ignore;
    fs::remove_all(staging, ignore);
    throw;
  }
  if (renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
    const int err = errno;
    std::error_code ignore;
    fs::remove_all(staging, ignore);
    if (err == EINVAL || err == ENOSYS || err == EOPNOTSUPP) return fallback();
    throw std::runtime_error(target.string() +
                             ": cannot exchange with its new content: " + std::generic_category().message(err));
  }
  fs::remove_all(staging, ec);  // the old content (a kill here leaves it for the next commit to remove)
  std::vector<fs::path> written;
  for (const auto& f : files_) written.push_back(folder_ / f.first);
  return written;
}

std::vector<std::string> OutputSet::names() const {
  std::vector<std::string> out;
  for (const auto& f : files_) out.push_back(f.first);
  return out;
}

}  // namespace gmaponet::core
