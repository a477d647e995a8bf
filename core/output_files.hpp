#pragma once
/// @file Atomic output: every file appears complete or not at all.

#include <filesystem>
#include <string>
#include <vector>

namespace gmaponet::core {

/// Writes `content` to `path` through a temporary file in the same folder and a rename, creating the
/// folder when needed. Throws std::runtime_error naming the path on failure (no partial file stays).
void writeFileAtomic(const std::filesystem::path& path, const std::string& content);

/// Collects the files of one command and writes them together at the end, so that a run that fails
/// before `commit()` leaves nothing behind.
///
/// `commit()` writes every file into a hidden staging folder next to the output folder
/// (`.NAME.staging-XXXX`), then makes them visible:
///  - output folder absent or empty (and not the working directory): one rename of the staging folder,
///    so the files appear together or not at all, whenever the process is killed;
///  - output folder already holding other files: each file is renamed in from the staging folder
///    (every file is whole; a kill during these few renames can leave a subset). Content already in
///    the folder is never moved, so several processes may write into one shared folder.
/// A failure while committing removes the staging folder and the files already moved in.
class OutputSet {
 public:
  explicit OutputSet(std::filesystem::path folder) : folder_(std::move(folder)) {}
  /// Queues a file, relative to the folder. A later add of the same name replaces it.
  void add(const std::string& name, std::string content);
  /// Writes every queued file atomically; returns their paths.
  std::vector<std::filesystem::path> commit();
  /// For a folder that one run owns and rewrites (a training run's checkpoints): the queued files
  /// become the folder's content in one step, also when the folder already holds an earlier set.
  /// The new folder is staged beside it (`.NAME.swap-XXXX`) with the queued files, hard links to
  /// the folder's other regular files (kept) except those named in `drop` (gone in the same step),
  /// and exchanged with the folder by one rename (renameat2 RENAME_EXCHANGE); the old content is then
  /// deleted. At every moment the folder holds the old set or the new one. A staging folder left by
  /// a killed commit is removed by the next one, so only one process may commit into the folder
  /// this way. Falls back to commit() followed by removing `drop` (the window commit() documents)
  /// when the folder holds subfolders or other non-regular entries, is the working directory, or
  /// the file system cannot exchange.
  std::vector<std::filesystem::path> commitReplacing(const std::vector<std::string>& drop = {});
  const std::filesystem::path& folder() const { return folder_; }
  /// Names queued so far, in order.
  std::vector<std::string> names() const;

 private:
  std::filesystem::path folder_;
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace gmaponet::core
