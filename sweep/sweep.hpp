#pragma once
/// @file Sweeps split into units of work: shards of a unit list, the fingerprint that tells units of
/// one sweep from another's, unit folders that appear complete or not at all, and the checks a merge
/// makes before it aggregates (one sweep, every unit exactly once).
///
/// A command that runs a sweep (`experiment`, `bench`) enumerates its work as a deterministic list
/// of units, each with a stable id and an index in the list; `--shard I/N` runs the units whose index
/// is I modulo N. Every unit writes one folder `DIR/<kind>/<id>/` holding its record file (run.json,
/// unit.json) with the sweep's fingerprint, the unit's index and id and the shard that ran it. Shards
/// may run in any order, in several processes or machines, into one shared folder.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gmaponet::sweep {

/// The units a process runs: those whose index ≡ index (mod count). Round-robin rather than
/// contiguous blocks, so that the long units a list orders together (one algorithm over its seeds)
/// spread over the shards.
struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;

  bool contains(std::size_t unit_index) const { return unit_index % count == index; }
  /// "I/N".
  std::string toString() const;
  bool operator==(const Shard& o) const { return index == o.index && count == o.count; }
};
/// "I/N" with 0 <= I < N <= 100000 (Slurm's $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT for
/// --array=0-(N-1)). Throws std::invalid_argument saying what is wrong.
Shard parseShard(const std::string& text);

/// The positions of `total` units that `shard` runs, ascending.
std::vector<std::size_t> shardUnits(std::size_t total, const Shard& shard);

/// 16 hex digits of the 64-bit FNV-1a hash of `text` (fingerprints and digests; not cryptographic).
std::string fnv1aHex(const std::string& text);

/// What makes units mergeable: the same command with the same options, run by the same code.
struct SweepFingerprint {
  std::string command;       ///< "experiment" or "bench"
  nlohmann::json options;    ///< every option that decides the unit list or a unit's outcome
  std::string code_version;  ///< core::codeVersion() of the binary

  /// This binary's fingerprint of a sweep.
  static SweepFingerprint of(std::string command, nlohmann::json options);
  /// 16 hex digits (FNV-1a, 64 bit) of the three fields' canonical JSON.
  std::string hash() const;
  /// {"fingerprint": hash(), "command", "options", "code_version"}.
  nlohmann::json toJson() const;
  /// Throws std::invalid_argument on a malformed record.
  static SweepFingerprint fromJson(const nlohmann::json& j);
  bool operator==(const SweepFingerprint& o) const {
    return command == o.command && options == o.options && code_version == o.code_version;
  }
};

/// Where one unit's record says it belongs: written into every unit's record file as
/// {"sweep": …, "unit": {"index", "id"}, "shard": "I/N"}.
struct UnitStamp {
  SweepFingerprint sweep;
  std::size_t index = 0;
  std::string id;
  Shard shard;

  /// Adds the three keys to `record`.
  void addTo(nlohmann::json& record) const;
};

/// The hidden folder a unit works in until it is complete: `<parent>/.<name>.partial` beside
/// `unit_folder`. A unit killed before its commit leaves only this folder (which a rerun of the same
/// unit resumes from); the unit folder itself never holds a partial unit.
std::filesystem::path stagingFolder(const std::filesystem::path& unit_folder);
/// Moves a complete staging folder to `unit_folder` with one rename (same filesystem), first
/// removing whatever incomplete folder is in the way. Throws std::runtime_error naming the folder.
void commitUnitFolder(const std::filesystem::path& staging, const std::filesystem::path& unit_folder);

/// A unit found on disk by collectSweep.
struct FoundUnit {
  std::filesystem::path folder;
  UnitStamp stamp;
  nlohmann::json record;  ///< the whole record file
};

/// The units of one sweep in `dirs`, in list order: every `<dir>/<kind>/<name>/<record_file>`
/// (hidden folders, i.e. unfinished units, are skipped). `expected_ids` gives the sweep's unit list
/// from its fingerprint (it may throw std::invalid_argument for options it cannot read). Throws
/// core::InputError, one message naming the folder(s), when there is no unit, when the units belong
/// to more than one sweep (the fingerprints, what differs and a folder of each), when a unit is there
/// twice (its folders), or when units of the list are missing (their indices and ids, the shards
/// that run them when the units agree on a shard count, and any unfinished attempt found).
std::vector<FoundUnit> collectSweep(
    const std::vector<std::filesystem::path>& dirs, const std::string& kind, const std::string& record_file,
    const std::function<std::vector<std::string>(const SweepFingerprint&)>& expected_ids);

/// The command a folder of units belongs to ("experiment", "bench"), read from the first unit record
/// found under `<dir>/runs/` or `<dir>/units/`; empty when there is none.
std::string sweepCommand(const std::filesystem::path& dir);

}  // namespace gmaponet::sweep
