#pragma once
/// @file Aggregation of a study's runs: per (table, algorithm, NE, metric) statistics over seeds beside
/// the paper's numbers, a verdict per claim, and the files results.csv, results.md and claims.md.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "study/paper_reference.hpp"
#include "study/study.hpp"
#include "study/study_runner.hpp"
#include "study/study_stats.hpp"

namespace gmaponet::study {

/// How a result's interval was computed.
enum class IntervalKind {
  StudentT,        ///< mean ± t · s / √n over the runs
  ClopperPearson,  ///< exact binomial interval of a proportion (PPTC, one 0/1 outcome per run)
  /// Wilson's interval of a proportion over the evaluation episodes of all runs (OASR, success) at
  /// the effective sample size of the between-seed spread (study_stats.hpp pooledProportion).
  WilsonDesignEffect,
};
/// "student-t", "clopper-pearson", "wilson-deff": the interval column of results.csv.
std::string toString(IntervalKind k);

/// One row of results.csv: a metric of an algorithm at an NE of a table, over the study's seeds.
struct ResultRow {
  std::string table;
  std::string env;
  std::string observation;
  std::string algorithm;
  int ne = 0;  ///< 0 for APF
  Metric metric = Metric::Nce;
  int runs = 0;
  int not_converged = 0;  ///< NCE: runs censored at NE (0 for the other metrics)
  IntervalKind interval = IntervalKind::StudentT;
  double mean = 0.0;             ///< with censored runs, the restricted mean: a lower bound (mean_is_lower_bound)
  double ci_low = 0.0;           ///< NaN when undefined (fewer than two runs)
  double ci_high = 0.0;          ///< NaN when undefined or unbounded (censored runs)
  std::optional<double> median;  ///< empty: the median is censored (> NE)
  std::optional<double> paper;   ///< the paper's value for this cell, where it prints one

  bool meanIsLowerBound() const { return not_converged > 0; }
};

/// Statistics of every table cell of the study. Rows of runs that are missing are skipped; a cell
/// needs at least one run.
std::vector<ResultRow> aggregateResults(const StudySpec& spec, const std::vector<RunRow>& runs);

/// One comparison (or completion statement) of a claim, as measured.
struct ClaimPart {
  std::string description;  ///< "gmaponet vs ppo, NE 100/300/500"
  Verdict verdict = Verdict::Inconclusive;
  int pairs = 0;          ///< seeds compared (runs, for a completion statement)
  double estimate = 0.0;  ///< relative difference, or the completion rate
  double ci_low = 0.0;
  double ci_high = 0.0;
  int censored = 0;      ///< NCE: runs of either side censored at NE
  bool relative = true;  ///< estimate is a relative difference (else a completion rate)
  double sd = 0.0;       ///< relative parts: standard deviation of the per-seed relative differences
  /// The paper's relative difference for this comparison: the claim's own number for a claim of one
  /// comparison, else the same statistic computed from the paper's table (mean over the claim's NE of
  /// (subject − baseline) / |baseline|); empty where the paper prints no numbers (Figures 9–10).
  std::optional<double> paper;
  Magnitude magnitude = Magnitude::Undefined;  ///< the paper's effect against our interval
  /// The claim states this size itself (a claim of one comparison with a percentage), so a
  /// magnitude of smaller or larger settles it; a size read from the paper's tables only informs.
  bool size_claimed = false;
  /// Relative parts: two one-sided tests at the metric's margin (equivalenceMargin).
  std::optional<Equivalence> equivalence;
  double mde = 0.0;  ///< relative parts: minimum detectable |effect| at 80 % power with `pairs` seeds (NaN: undefined)
  /// Seeds (within kMinSeeds..kMaxSeeds) at which this part is expected to be resolved: for a
  /// comparison the fewest whose minimum detectable effect is at most half the paper's |effect| (the
  /// equivalence margin where the paper gives none); for a completion statement the fewest at which
  /// the observed rate's exact interval would exclude 1/2. Empty: not within kMaxSeeds.
  std::optional<int> seeds_needed;
  /// Equivalence within the margin is shown and the paper's |effect| (if any) exceeds the margin, so
  /// "no effect larger than the margin" refutes the claimed difference.
  bool equivalenceRefutes() const;
  /// Settled: the direction is resolved, the claimed size is excluded (magnitude smaller / larger
  /// with size_claimed), or equivalenceRefutes(). Otherwise the part is open.
  bool settled() const;
};

/// The seed range the power analysis plans within.
inline constexpr int kMinSeeds = 20;
inline constexpr int kMaxSeeds = 30;
/// The test level of every interval and verdict (two-sided), and the power of the planning.
inline constexpr double kAlpha = 0.05;
inline constexpr double kPower = 0.8;

/// The equivalence margin of a metric, as a relative difference: ±10 % for NCE, AR, FRV and success,
/// ±5 % for OASR and SPL (rates close to 1, where 5 % is already a large change); 0 for PPTC (no
/// relative comparison).
double equivalenceMargin(Metric m);

/// A claim's verdict from paired comparisons over seeds.
struct ClaimResult {
  Claim claim;
  Verdict verdict = Verdict::Inconclusive;
  std::vector<ClaimPart> parts;
  std::optional<bool> paper_value_inside;  ///< the paper's relative value lies in our interval (single comparisons)
  std::string note;
  /// Open: the verdict is inconclusive and no part refutes the claim, by a claimed size our interval
  /// excludes from above (smaller) or by equivalence within the margin.
  bool open() const;
  /// For an open claim, the seeds at which every open part is expected to be resolved (the largest
  /// seeds_needed over them); empty when some part needs more than kMaxSeeds.
  std::optional<int> seedsToClose() const;
};

/// Verdicts of the paper's claims whose table the study ran. A comparison pairs seeds that both
/// sides ran; relative differences are taken against |mean baseline| at each NE and averaged over
/// the claim's NE before the Student-t interval over seeds (study_stats.hpp). NCE of a censored run
/// counts as NE (the restricted value; the part says how many were censored). A completion
/// statement holds when the exact binomial interval of the completion rate lies above one half
/// (completes) or below it (fails); an interval on the other side contradicts it.
std::vector<ClaimResult> evaluateClaims(const StudySpec& spec, const std::vector<RunRow>& runs,
                                        const PaperReference& paper = paperReference());

/// results.csv: the columns table, env, observation, algorithm, ne, metric, mean, ci_low, ci_high,
/// median, runs, not_converged, paper, interval. A censored mean is written ">=x", a censored median
/// ">NE", and an unbounded or undefined interval end is left empty.
std::string resultsCsv(const std::vector<ResultRow>& rows);
/// results.md: each table in the paper's layout, ours beside the paper's numbers.
std::string resultsMarkdown(const StudySpec& spec, const std::vector<ResultRow>& rows,
                            const PaperReference& paper = paperReference());
/// claims.md: one verdict per claim (reproduced, contradicted or inconclusive) with its intervals.
std::string claimsMarkdown(const StudySpec& spec, const std::vector<ClaimResult>& claims,
                           const PaperReference& paper = paperReference());

/// Writes runs.csv, results.csv, results.md and claims.md into `out`, staged together
/// (core::OutputSet). A non-empty `incomplete` (a study stopped before its end) heads results.md and
/// claims.md as a quoted line, so a partial result set says so.
void writeStudyReport(const StudySpec& spec, const std::vector<RunRow>& runs, const std::filesystem::path& out,
                      const std::string& incomplete = "");

}  // namespace gmaponet::study
