#pragma once
/// @file Statistics of the paper study: means with Student-t confidence intervals over seeds,
/// medians, NCE censored at NE, exact binomial intervals, paired comparisons and claim verdicts.
/// Pure functions over numbers; no I/O.

#include <optional>
#include <string>
#include <vector>

namespace gmaponet::experiments {

/// Mean of independent runs with a two-sided Student-t confidence interval:
/// mean ± t(1 − α/2, n − 1) · s / √n, s the sample standard deviation. With fewer than two values
/// the interval is undefined (NaN bounds).
struct MeanInterval {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;  ///< sample standard deviation (n − 1 in the denominator)
  double ci_low = 0.0;
  double ci_high = 0.0;
  bool defined() const;  ///< n ≥ 2
};

/// The (1 + level)/2 quantile of Student's t with `dof` degrees of freedom (dof ≥ 1).
double studentTQuantile(double level, int dof);

/// Throws std::invalid_argument on an empty sample or a level outside (0, 1).
MeanInterval meanInterval(const std::vector<double>& values, double level = 0.95);

/// Median (mean of the two middle values for an even count). Throws on an empty sample.
double median(std::vector<double> values);

/// A sample censored from above at `limit`: a run that never converged within NE episodes has an
/// NCE "> NE", which is no number. Censored runs are the largest values, so the median is exact
/// while fewer than half of the runs are censored; the mean with censored runs counted as NE (the
/// restricted mean) is a lower bound of the true mean whenever any run is censored.
struct CensoredSummary {
  int runs = 0;
  int censored = 0;              ///< runs that did not converge
  double limit = 0.0;            ///< NE
  MeanInterval restricted;       ///< censored runs counted as `limit`
  std::optional<double> median;  ///< empty when the median lies among the censored runs (> limit)
  bool exact() const { return censored == 0; }
};

/// `values[i]` empty means run i was censored. Throws std::invalid_argument on an empty sample.
CensoredSummary summarizeCensored(const std::vector<std::optional<double>>& values, double limit, double level = 0.95);

/// A proportion k / n with the exact (Clopper–Pearson) two-sided interval.
struct Proportion {
  int successes = 0;
  int trials = 0;
  double rate = 0.0;
  double ci_low = 0.0;
  double ci_high = 0.0;
};
/// Throws std::invalid_argument unless 0 ≤ k ≤ n and n ≥ 1.
Proportion clopperPearson(int successes, int trials, double level = 0.95);

/// What a comparison says about a claim.
enum class Verdict {
  Reproduced,    ///< the interval lies wholly on the claimed side of no effect
  Contradicted,  ///< it lies wholly on the other side
  Inconclusive,  ///< it contains no effect, or there is too little data
};
std::string toString(Verdict v);

/// Verdict for a claim that an effect is positive, from the interval [low, high] of that effect.
/// Undefined (NaN) bounds give Inconclusive.
Verdict verdictForPositive(double low, double high);

/// Paired comparison over seeds of a subject against a baseline, effect = subject − baseline,
/// expressed relative to |mean baseline| (the paper's "x % lower / higher"). Pairs are seeds; the
/// interval is the Student-t interval of the per-seed differences. A claim over several NE averages
/// the per-seed relative differences over NE before the interval (so the interval is over seeds).
struct PairedComparison {
  int pairs = 0;
  double relative = 0.0;  ///< mean relative difference (subject − baseline) / |mean baseline|
  double ci_low = 0.0;    ///< its Student-t interval over seeds
  double ci_high = 0.0;
  double subject_mean = 0.0;   ///< averaged over the NE of the comparison
  double baseline_mean = 0.0;  ///< likewise
  bool defined() const;        ///< ≥ 2 pairs and a non-zero baseline mean at every NE
};

/// `subject[k][s]` and `baseline[k][s]`: the metric of seed s at the comparison's k-th NE (same
/// seeds, same order). Throws std::invalid_argument on mismatched shapes.
PairedComparison comparePaired(const std::vector<std::vector<double>>& subject,
                               const std::vector<std::vector<double>>& baseline, double level = 0.95);

/// Verdict of a paired comparison for a claim that the subject is better, where better is lower
/// (NCE) or higher (AR, FRV, OASR).
Verdict verdictFor(const PairedComparison& c, bool lower_is_better);

/// Verdict of a claim made of several comparisons that must all hold: reproduced when every one is,
/// contradicted when any one is, inconclusive otherwise.
Verdict combineVerdicts(const std::vector<Verdict>& parts);

}  // namespace gmaponet::experiments
