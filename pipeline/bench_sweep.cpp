#include "pipeline/bench_sweep.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/error.hpp"
#include "core/output_files.hpp"

namespace gmaponet::pipeline {

namespace fs = std::filesystem;

namespace {

constexpr const char* kUnitFile = "unit.json";

fs::path listFile(const fs::path& dir, const sweep::SweepFingerprint& sweep) {
  return dir / "units" / (".list-" + sweep.hash() + ".json");
}

// The rows of a finished unit of this sweep in `folder`; empty when absent or another sweep's.
std::optional<std::vector<BenchRow>> loadUnit(const fs::path& folder, const sweep::SweepFingerprint& sweep,
                                              const std::string& id) {
  const fs::path file = folder / kUnitFile;
  if (!fs::is_regular_file(file)) return std::nullopt;
  try {
    std::ifstream in(file);
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!(sweep::SweepFingerprint::fromJson(j.at("sweep")) == sweep) || j.at("unit").at("id") != id)
      return std::nullopt;
    std::vector<BenchRow> rows;
    for (const auto& r : j.at("rows")) rows.push_back(benchRowFromJson(r));
    return rows;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: run the unit again
  }
}

}  // namespace

sweep::SweepFingerprint benchFingerprint(const nlohmann::json& cli_options, const std::vector<BenchProblem>& problems,
                                         const BenchSettings& settings, const std::vector<BenchUnit>& units) {
  std::string ids;
  for (const BenchUnit& u : units) ids += u.id + "\n";
  return sweep::SweepFingerprint::of("bench", {{"cli", cli_options},
                                               {"planners", settings.planners},
                                               {"repeats", settings.repeats},
                                               {"smoother", settings.smoother},
                                               {"problems", problems.size()},
                                               {"problems_digest", benchProblemsDigest(problems)},
                                               {"units", units.size()},
                                               {"units_digest", sweep::fnv1aHex(ids)}});
}

BenchSweepRun runBenchSweep(const std::vector<BenchProblem>& problems, const BenchSettings& settings,
                            const std::vector<BenchUnit>& units, const sweep::SweepFingerprint& sweep,
                            const sweep::Shard& shard, const fs::path& dir, const BenchProgress& progress) {
  nlohmann::json ids = nlohmann::json::array();
  for (const BenchUnit& u : units) ids.push_back(u.id);
  if (!fs::exists(listFile(dir, sweep)))
    core::writeFileAtomic(listFile(dir, sweep), nlohmann::json{{"sweep", sweep.hash()}, {"ids", ids}}.dump() + "\n");
  BenchSweepRun out;
  std::vector<BenchUnit> todo;
  std::map<std::string, std::size_t> index_of;
  for (std::size_t i : sweep::shardUnits(units.size(), shard)) {
    ++out.units;
    if (auto rows = loadUnit(dir / "units" / units[i].id, sweep, units[i].id)) {
      out.rows.insert(out.rows.end(), rows->begin(), rows->end());
    } else {
      todo.push_back(units[i]);
      index_of[units[i].id] = i;
    }
  }
  const auto commit = [&](const BenchUnit& unit, const std::vector<BenchRow>& rows) {
    const fs::path folder = dir / "units" / unit.id;
    const fs::path staging = sweep::stagingFolder(folder);
    fs::remove_all(staging);
    nlohmann::json record = {{"rows", nlohmann::json::array()}};
    for (const BenchRow& r : rows) record["rows"].push_back(benchRowToJson(r));
    sweep::UnitStamp{sweep, index_of.at(unit.id), unit.id, shard}.addTo(record);
    core::writeFileAtomic(staging / kUnitFile, record.dump(1) + "\n");
    sweep::commitUnitFolder(staging, folder);
    ++out.executed;
  };
  const std::size_t reused = out.units - todo.size();
  std::vector<BenchRow> fresh = runBenchUnits(problems, settings, todo, progress, commit);
  out.finished = reused + out.executed;
  out.rows.insert(out.rows.end(), fresh.begin(), fresh.end());
  orderBenchRows(out.rows, settings.planners);
  return out;
}

std::vector<BenchRow> mergeBench(const std::vector<fs::path>& dirs, sweep::SweepFingerprint* sweep_out) {
  const std::vector<sweep::FoundUnit> units = sweep::collectSweep(
      dirs, "units", kUnitFile, [&](const sweep::SweepFingerprint& sweep) -> std::vector<std::string> {
        if (sweep.command != "bench")
          throw std::invalid_argument("the units are a '" + sweep.command + "' sweep, not a bench");
        for (const fs::path& dir : dirs) {
          if (!fs::is_regular_file(listFile(dir, sweep))) continue;
          std::ifstream in(listFile(dir, sweep));
          try {
            return nlohmann::json::parse(in).at("ids").get<std::vector<std::string>>();
          } catch (const nlohmann::json::exception& e) {
            throw std::invalid_argument(listFile(dir, sweep).string() + ": " + e.what());
          }
        }
        throw std::invalid_argument("no unit list " + listFile(dirs.front(), sweep).filename().string() +
                                    " in any folder's units/ (every shard writes it)");
      });
  std::vector<BenchRow> rows;
  for (const sweep::FoundUnit& u : units) {
    try {
      for (const auto& r : u.record.at("rows")) rows.push_back(benchRowFromJson(r));
    } catch (const std::exception& e) {
      throw core::InputError((u.folder / kUnitFile).string(), "rows", e.what());
    }
  }
  const sweep::SweepFingerprint& sweep = units.front().stamp.sweep;
  orderBenchRows(rows, sweep.options.at("planners").get<std::vector<std::string>>());
  if (sweep_out) *sweep_out = sweep;
  return rows;
}

void writeBenchReport(const std::vector<BenchRow>& rows, const fs::path& dir) {
  core::writeFileAtomic(dir / "bench.csv", benchCsv(rows));
  core::writeFileAtomic(dir / "summary.json", benchSummaryJson(rows).dump(2) + "\n");
}

}  // namespace gmaponet::pipeline
