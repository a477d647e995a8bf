#pragma once
/// @file The paper's published numbers (Tables 1–3) and quantitative claims, from
/// data/paper/g-maponet-2025.json (compiled in, so the CLI needs no data folder at run time).

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/study.hpp"

namespace gmaponet::study {

/// One row of a paper table: the metrics it prints for an algorithm at an NE (0: no training, APF).
struct PaperRow {
  std::string table;  ///< "table1", "table2", "table3"
  std::string algorithm;
  int ne = 0;
  std::optional<double> nce, ar, frv, oasr;
  std::optional<bool> pptc;  ///< ✓ true, × false
};

/// A comparison a claim makes: subject against baseline, the metric averaged over the paper's NE list.
struct ClaimComparison {
  std::string subject;
  std::string baseline;
  std::vector<int> ne;  ///< paper NE values
};

/// A completion statement: the algorithm completes (or fails) the task at the paper's NE.
struct ClaimCompletion {
  std::string algorithm;
  int ne = 0;
  bool completes = true;
};

/// One quantitative claim of the paper. Its verdict needs every comparison (or completion) to hold.
struct Claim {
  std::string id;
  std::string table;  ///< the preset whose runs it is judged on
  std::string where;  ///< where in the paper it is made
  std::string text;
  Metric metric = Metric::Nce;
  bool lower_is_better = false;
  std::optional<double> paper_relative;  ///< the paper's relative difference (e.g. −0.1914)
  std::vector<ClaimComparison> comparisons;
  std::vector<ClaimCompletion> completion;
};

struct PaperReference {
  std::string citation;
  std::string doi;
  std::string transcription;  ///< how the tables were read from the text
  std::vector<std::string> notes;
  std::vector<PaperRow> rows;
  std::vector<Claim> claims;

  /// The paper's value of a metric, if the table prints one (PPTC as 1 / 0).
  std::optional<double> value(const std::string& table, const std::string& algorithm, int ne, Metric m) const;
};

/// Throws std::invalid_argument naming the field.
PaperReference parsePaperReference(const nlohmann::json& j);
/// The embedded reference (parsed once).
const PaperReference& paperReference();

}  // namespace gmaponet::study
