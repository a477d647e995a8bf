#pragma once
/// @file Statistics of the paper study: means with Student-t confidence intervals over seeds,
/// medians, NCE censored at NE, exact binomial and Wilson intervals of proportions (pooled over the
/// episodes of several runs), paired comparisons and claim verdicts.
/// Pure functions over numbers; no I/O.

#include <optional>
#include <string>
#include <vector>

namespace gmaponet::study {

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

/// The Wilson score interval of a proportion `rate` observed over `trials` (which may be an
/// effective, non-integer count) with critical value `z`: (p + z²/2n ± z·√(p(1 − p)/n + z²/4n²)) /
/// (1 + z²/n). It lies in [0, 1] for every rate in [0, 1]. Throws std::invalid_argument unless
/// 0 ≤ rate ≤ 1, trials > 0 and z > 0.
Proportion wilsonScore(double rate, double trials, double z);
/// Wilson's interval of k successes in n independent trials at the normal critical value.
Proportion wilson(int successes, int trials, double level = 0.95);

/// A proportion over episodes that come in runs (clusters): every run (seed) evaluates its own
/// policy on its own episodes, so episodes of one run are not independent and the runs are the
/// replicates. The rate is pooled over all episodes (Σk / Σn); the interval is Wilson's at the
/// effective sample size n_eff = min(Σn, p(1 − p) / v), v the between-run (ratio-estimator) variance
/// of the pooled rate, v = R/(R − 1) · Σ(k_i − p n_i)² / (Σn)² over R runs — Kish's design effect,
/// never below 1 — with the critical value of Student t on R − 1 degrees of freedom (Korn and
/// Graubard 1998, Survey Methodology 24(2)). One run, or runs that agree with a rate of 0 or 1, give
/// Wilson over the episodes (normal critical value for one run). The interval stays in [0, 1].
struct PooledProportion {
  int runs = 0;
  int successes = 0;         ///< Σk
  int trials = 0;            ///< Σn
  double effective_n = 0.0;  ///< n_eff ≤ trials
  Proportion interval;       ///< rate = Σk / Σn and its interval
};
/// `successes[i]` of `trials[i]` in run i. Throws std::invalid_argument on an empty sample,
/// mismatched sizes, or a run without 0 ≤ k ≤ n, n ≥ 1.
PooledProportion pooledProportion(const std::vector<int>& successes, const std::vector<int>& trials,
                                  double level = 0.95);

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
  double sd = 0.0;             ///< sample standard deviation of the per-seed relative differences (NaN below 2 pairs)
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

/// Whether a claimed effect size survives our interval of that effect.
enum class Magnitude {
  Consistent,  ///< the claimed effect lies inside our interval
  Smaller,     ///< our interval lies wholly below the claimed effect, measured along the claimed direction
  Larger,      ///< our interval lies wholly beyond the claimed effect, along the claimed direction
  Undefined,   ///< no interval, or a claimed effect of zero (no direction to measure along)
};
std::string toString(Magnitude m);

/// Magnitude verdict of a claimed effect `claimed` (signed, e.g. −0.80 for "80 % lower") against our
/// interval [low, high] of the same effect. Along the claimed direction (the sign of `claimed`) our
/// interval is smaller when every value in it is less than |claimed| in that direction (this
/// includes intervals on the other side of zero), larger when every value exceeds it.
Magnitude magnitudeVerdict(double low, double high, double claimed);

/// Two one-sided tests (TOST; Schuirmann 1987, J. Pharmacokinet. Biopharm. 15(6)) of a mean
/// difference against the equivalence margin ±`margin`: H0 mean ≤ −margin and H0 mean ≥ +margin,
/// each a one-sided Student-t test on n − 1 degrees of freedom at level α. Equivalence is shown when
/// both are rejected, i.e. when the (1 − 2α) interval lies inside (−margin, +margin).
struct Equivalence {
  double margin = 0.0;   ///< the equivalence margin (same units as the difference)
  double p_value = 1.0;  ///< the larger of the two one-sided p-values (NaN when undefined)
  double ci_low = 0.0;   ///< the (1 − 2α) interval of the mean difference
  double ci_high = 0.0;
  bool equivalent = false;  ///< p_value < α
};
/// `mean`, `sd` (sample standard deviation) of `n` paired differences. Throws std::invalid_argument
/// unless margin > 0 and α in (0, 0.5); fewer than two pairs or an undefined sd give p = NaN, not
/// equivalent.
Equivalence tost(double mean, double sd, int n, double margin, double alpha = 0.05);

/// Power of the two-sided paired (one-sample) Student-t test at level α with `n` pairs to detect a
/// true mean difference `effect` when the differences have standard deviation `sd`: exact, from the
/// noncentral t distribution with n − 1 degrees of freedom and noncentrality effect·√n / sd,
/// P(|T'| > t(1 − α/2, n − 1)). Throws std::invalid_argument unless n ≥ 2, sd > 0, α in (0, 1).
double pairedTPower(double effect, double sd, int n, double alpha = 0.05);

/// Minimum detectable effect of that test: the |effect| at which its power is `power`, solved on the
/// exact noncentral t power (not the normal approximation). 0 when sd = 0; NaN when sd is not a
/// finite non-negative number or n < 2. Throws std::invalid_argument unless α and power lie in (0, 1).
double minimumDetectableEffect(double sd, int n, double alpha = 0.05, double power = 0.8);

/// The fewest pairs n in [min_n, max_n] whose minimum detectable effect (at the same sd, α and power)
/// is at most `target` (> 0); empty when even max_n pairs do not reach it or sd is undefined.
std::optional<int> pairsNeeded(double sd, double target, int min_n, int max_n, double alpha = 0.05, double power = 0.8);

}  // namespace gmaponet::study
