#include "sweep/sweep.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <system_error>

#include "core/build_info.hpp"
#include "core/error.hpp"

namespace gmaponet::sweep {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxShards = 100000;
// Units named in one message at most (the count says how many more).
constexpr std::size_t kNamedUnits = 8;

std::size_t parseCount(const std::string& text, const std::string& whole) {
  if (text.empty() || text.size() > 6 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    throw std::invalid_argument("expected I/N with whole numbers 0 <= I < N, got '" + whole + "'");
  return static_cast<std::size_t>(std::stoul(text));
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < kNamedUnits; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > kNamedUnits) out += " and " + std::to_string(names.size() - kNamedUnits) + " more";
  return out;
}

// Folders holding a unit record: <dir>/<kind>/<name>/<record_file>, hidden (unfinished) ones skipped.
std::vector<fs::path> unitFolders(const fs::path& dir, const std::string& kind, const std::string& record_file) {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path root = dir / kind;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.' || !entry.is_directory()) continue;
    if (fs::is_regular_file(entry.path() / record_file)) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The option keys (and the other fields) two fingerprints disagree on.
std::string difference(const SweepFingerprint& a, const SweepFingerprint& b) {
  std::vector<std::string> fields;
  if (a.command != b.command) fields.push_back("command (" + a.command + " vs " + b.command + ")");
  if (a.code_version != b.code_version)
    fields.push_back("code_version (" + a.code_version + " vs " + b.code_version + ")");
  if (a.options != b.options) {
    std::set<std::string> keys;
    if (a.options.is_object()) {
      for (auto it = a.options.begin(); it != a.options.end(); ++it) keys.insert(it.key());
    }
    if (b.options.is_object()) {
      for (auto it = b.options.begin(); it != b.options.end(); ++it) keys.insert(it.key());
    }
    for (const auto& k : keys) {
      if (!a.options.is_object() || !b.options.is_object() ||
          a.options.value(k, nlohmann::json()) != b.options.value(k, nlohmann::json()))
        fields.push_back("options." + k);
    }
  }
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? ", " : "") + fields[i];
  return out;
}

}  // namespace

std::string Shard::toString() const {
  return std::to_string(index) + "/" + std::to_string(count);
}

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw std::invalid_argument("expected I/N with whole numbers 0 <= I < N, got '" + text + "'");
  Shard s;
  s.index = parseCount(text.substr(0, slash), text);
  s.count = parseCount(text.substr(slash + 1), text);
  if (s.count < 1 || s.count > kMaxShards)
    throw std::invalid_argument("the shard count N must be 1.." + std::to_string(kMaxShards) + ", got '" + text + "'");
  if (s.index >= s.count)
    throw std::invalid_argument(
        "the shard index I must be 0..N-1 (shards count from 0, as Slurm's array task ids do), got '" + text + "'");
  return s;
}

std::vector<std::size_t> shardUnits(std::size_t total, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = shard.index; i < total; i += shard.count) out.push_back(i);
  return out;
}

SweepFingerprint SweepFingerprint::of(std::string command, nlohmann::json options) {
  return {std::move(command), std::move(options), core::codeVersion()};
}

std::string fnv1aHex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string SweepFingerprint::hash() const {
  return fnv1aHex(nlohmann::json{{"command", command}, {"options", options}, {"code_version", code_version}}.dump());
}

nlohmann::json SweepFingerprint::toJson() const {
  return {{"fingerprint", hash()}, {"command", command}, {"options", options}, {"code_version", code_version}};
}

SweepFingerprint SweepFingerprint::fromJson(const nlohmann::json& j) {
  try {
    SweepFingerprint f{j.at("command").get<std::string>(), j.at("options"), j.at("code_version").get<std::string>()};
    if (j.at("fingerprint").get<std::string>() != f.hash())
      throw std::invalid_argument("sweep.fingerprint does not match its fields (edited by hand?)");
    return f;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("sweep: ") + e.what());
  }
}

void UnitStamp::addTo(nlohmann::json& record) const {
  record["sweep"] = sweep.toJson();
  record["unit"] = {{"index", index}, {"id", id}};
  record["shard"] = shard.toString();
}

fs::path stagingFolder(const fs::path& unit_folder) {
  return unit_folder.parent_path() / ("." + unit_folder.filename().string() + ".partial");
}

void commitUnitFolder(const fs::path& staging, const fs::path& unit_folder) {
  std::error_code ec;
  fs::remove_all(unit_folder, ec);
  if (ec) throw std::runtime_error(unit_folder.string() + ": cannot remove the incomplete folder: " + ec.message());
  fs::rename(staging, unit_folder, ec);
  if (ec)
    throw std::runtime_error(unit_folder.string() + ": cannot move the finished unit into place: " + ec.message());
}

std::vector<FoundUnit> collectSweep(
    const std::vector<fs::path>& dirs, const std::string& kind, const std::string& record_file,
    const std::function<std::vector<std::string>(const SweepFingerprint&)>& expected_ids) {
  const std::string where = dirs.empty() ? std::string("merge") : dirs.front().string();
  std::vector<FoundUnit> found;
  for (const fs::path& dir : dirs) {
    if (!fs::is_directory(dir)) throw core::InputError(dir.string(), "", "not a folder");
    for (const fs::path& folder : unitFolders(dir, kind, record_file)) {
      const fs::path file = folder / record_file;
      FoundUnit u;
      u.folder = folder;
      try {
        std::ifstream in(file);
        u.record = nlohmann::json::parse(in);
        if (!u.record.contains("sweep"))
          throw std::invalid_argument("no sweep fingerprint (written before sweeps were sharded?)");
        u.stamp.sweep = SweepFingerprint::fromJson(u.record.at("sweep"));
        u.stamp.index = u.record.at("unit").at("index").get<std::size_t>();
        u.stamp.id = u.record.at("unit").at("id").get<std::string>();
        u.stamp.shard = parseShard(u.record.at("shard").get<std::string>());
      } catch (const std::exception& e) {
        throw core::InputError(file.string(), "", std::string("not a unit record of a sweep: ") + e.what());
      }
      found.push_back(std::move(u));
    }
  }
  if (found.empty()) {
    std::string list;
    for (const auto& d : dirs) list += (list.empty() ? "" : ", ") + (d / kind).string();
    throw core::InputError(where, "", "no finished unit found in " + list);
  }

  // One sweep.
  std::map<std::string, std::vector<const FoundUnit*>> by_sweep;
  for (const FoundUnit& u : found) by_sweep[u.stamp.sweep.hash()].push_back(&u);
  if (by_sweep.size() > 1) {
    const FoundUnit& first = *by_sweep.begin()->second.front();
    std::string parts;
    for (const auto& [hash, units] : by_sweep) {
      parts += (parts.empty() ? "" : "; ") + hash + " (" + std::to_string(units.size()) + " units, e.g. " +
               units.front()->folder.string() + ")";
    }
    std::string differs;
    for (const auto& [hash, units] : by_sweep) {
      if (units.front() == &first) continue;
      differs = difference(first.stamp.sweep, units.front()->stamp.sweep);
      break;
    }
    throw core::InputError(
        where, "",
        "units of " + std::to_string(by_sweep.size()) + " different sweeps: " + parts + "; they differ in " + differs);
  }
  const SweepFingerprint& sweep = found.front().stamp.sweep;
  std::vector<std::string> ids;
  try {
    ids = expected_ids(sweep);
  } catch (const std::invalid_argument& e) {
    throw core::InputError(found.front().folder.string(), "sweep.options", e.what());
  }

  // Each unit once, at its place in the list.
  std::map<std::string, std::size_t> position;
  for (std::size_t i = 0; i < ids.size(); ++i) position[ids[i]] = i;
  std::vector<std::vector<const FoundUnit*>> at(ids.size());
  std::vector<std::string> strays;
  for (const FoundUnit& u : found) {
    const auto it = position.find(u.stamp.id);
    if (it == position.end() || it->second != u.stamp.index) {
      strays.push_back(u.folder.string() + " (unit " + std::to_string(u.stamp.index) + " " + u.stamp.id + ")");
      continue;
    }
    at[it->second].push_back(&u);
  }
  if (!strays.empty()) throw core::InputError(where, "", "units not in the sweep's unit list: " + joinNames(strays));
  std::vector<std::string> twice;
  for (const auto& units : at) {
    if (units.size() < 2) continue;
    std::string folders;
    for (const FoundUnit* u : units) folders += (folders.empty() ? "" : " and ") + u->folder.string();
    twice.push_back(units.front()->stamp.id + " in " + folders);
  }
  if (!twice.empty()) throw core::InputError(where, "", "units found more than once: " + joinNames(twice));
  std::vector<std::string> missing;
  std::set<std::size_t> counts;
  for (const FoundUnit& u : found) counts.insert(u.stamp.shard.count);
  std::set<std::size_t> missing_shards;
  std::vector<std::string> unfinished;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!at[i].empty()) continue;
    missing.push_back(std::to_string(i) + " " + ids[i]);
    if (counts.size() == 1) missing_shards.insert(i % *counts.begin());
    for (const fs::path& dir : dirs) {
      if (fs::exists(stagingFolder(dir / kind / ids[i])))
        unfinished.push_back(stagingFolder(dir / kind / ids[i]).string());
    }
  }
  if (!missing.empty()) {
    std::string msg =
        std::to_string(missing.size()) + " of " + std::to_string(ids.size()) + " units missing: " + joinNames(missing);
    if (!missing_shards.empty()) {
      std::string list;
      for (std::size_t s : missing_shards) list += (list.empty() ? "" : ",") + std::to_string(s);
      msg += "; they belong to shards " + list + " of " + std::to_string(*counts.begin()) +
             " (rerun those, e.g. sbatch --array=" + list + ")";
    }
    if (!unfinished.empty()) msg += "; unfinished attempts: " + joinNames(unfinished);
    throw core::InputError(where, "", msg);
  }
  std::vector<FoundUnit> ordered;
  ordered.reserve(ids.size());
  for (const auto& units : at) ordered.push_back(*units.front());
  return ordered;
}

std::string sweepCommand(const fs::path& dir) {
  if (!unitFolders(dir, "runs", "run.json").empty()) return "experiment";
  if (!unitFolders(dir, "units", "unit.json").empty()) return "bench";
  return "";
}

}  // namespace gmaponet::sweep
