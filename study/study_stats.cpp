#include "study/study_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/non_central_t.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace gmaponet::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void checkLevel(double level) {
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("confidence level must lie in (0, 1)");
}

}  // namespace

bool MeanInterval::defined() const {
  return n >= 2;
}

double studentTQuantile(double level, int dof) {
  checkLevel(level);
  if (dof < 1) throw std::invalid_argument("Student t needs at least one degree of freedom");
  const boost::math::students_t t(static_cast<double>(dof));
  return boost::math::quantile(t, 0.5 + 0.5 * level);
}

MeanInterval meanInterval(const std::vector<double>& values, double level) {
  checkLevel(level);
  if (values.empty()) throw std::invalid_argument("mean of an empty sample");
  MeanInterval m;
  m.n = static_cast<int>(values.size());
  m.mean = std::accumulate(values.begin(), values.end(), 0.0) / m.n;
  if (m.n < 2) {
    m.sd = kNaN;
    m.ci_low = m.ci_high = kNaN;
    return m;
  }
  double ss = 0.0;
  for (double v : values) ss += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(ss / (m.n - 1));
  const double half = studentTQuantile(level, m.n - 1) * m.sd / std::sqrt(static_cast<double>(m.n));
  m.ci_low = m.mean - half;
  m.ci_high = m.mean + half;
  return m;
}

double median(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("median of an empty sample");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

CensoredSummary summarizeCensored(const std::vector<std::optional<double>>& values, double limit, double level) {
  if (values.empty()) throw std::invalid_argument("summary of an empty sample");
  CensoredSummary s;
  s.runs = static_cast<int>(values.size());
  s.limit = limit;
  std::vector<double> restricted;
  std::vector<double> observed;
  for (const auto& v : values) {
    if (v) {
      if (*v > limit) throw std::invalid_argument("an observed value exceeds the censoring limit");
      observed.push_back(*v);
    } else {
      ++s.censored;
    }
    restricted.push_back(v ? *v : limit);
  }
  s.restricted = meanInterval(restricted, level);
  // Sorted, the censored runs come last (they exceed the limit, every observed value does not), so
  // the median is a function of observed values only when both middle positions are observed.
  const int n = s.runs;
  const int last_middle = n / 2;  // 0-based index of the upper middle value
  if (last_middle < static_cast<int>(observed.size())) s.median = median(restricted);
  return s;
}

Proportion clopperPearson(int successes, int trials, double level) {
  checkLevel(level);
  if (trials < 1 || successes < 0 || successes > trials) {
    throw std::invalid_argument("a proportion needs 0 <= successes <= trials and trials >= 1");
  }
  Proportion p;
  p.successes = successes;
  p.trials = trials;
  p.rate = static_cast<double>(successes) / trials;
  const double alpha = 1.0 - level;
  p.ci_low = successes == 0 ? 0.0
                            : boost::math::quantile(boost::math::beta_distribution<>(successes, trials - successes + 1),
                                                    alpha / 2);
  p.ci_high =
      successes == trials
          ? 1.0
          : boost::math::quantile(boost::math::beta_distribution<>(successes + 1, trials - successes), 1 - alpha / 2);
  return p;
}

Proportion wilsonScore(double rate, double trials, double z) {
  if (!(rate >= 0.0 && rate <= 1.0) || !(trials > 0.0) || !(z > 0.0)) {
    throw std::invalid_argument("a Wilson interval needs a rate in [0, 1], trials > 0 and z > 0");
  }
  Proportion p;
  p.rate = rate;
  const double z2n = z * z / trials;
  const double centre = (rate + 0.5 * z2n) / (1.0 + z2n);
  const double half = z / (1.0 + z2n) * std::sqrt(rate * (1.0 - rate) / trials + 0.25 * z2n / trials);
  p.ci_low = std::max(0.0, centre - half);  // exact bounds; max/min only absorb rounding
  p.ci_high = std::min(1.0, centre + half);
  return p;
}

Proportion wilson(int successes, int trials, double level) {
  checkLevel(level);
  if (trials < 1 || successes < 0 || successes > trials) {
    throw std::invalid_argument("a proportion needs 0 <= successes <= trials and trials >= 1");
  }
  const double z = boost::math::quantile(boost::math::normal(), 0.5 + 0.5 * level);
  Proportion p = wilsonScore(static_cast<double>(successes) / trials, trials, z);
  p.successes = successes;
  p.trials = trials;
  return p;
}

PooledProportion pooledProportion(const std::vector<int>& successes, const std::vector<int>& trials, double level) {
  checkLevel(level);
  if (successes.empty() || successes.size() != trials.size()) {
    throw std::invalid_argument("a pooled proportion needs one success count and one trial count per run");
  }
  PooledProportion out;
  out.runs = static_cast<int>(successes.size());
  for (std::size_t i = 0; i < successes.size(); ++i) {
    if (trials[i] < 1 || successes[i] < 0 || successes[i] > trials[i]) {
      throw std::invalid_argument("a proportion needs 0 <= successes <= trials and trials >= 1");
    }
    out.successes += successes[i];
    out.trials += trials[i];
  }
  const double n = out.trials;
  const double rate = out.successes / n;
  out.effective_n = n;
  double z = boost::math::quantile(boost::math::normal(), 0.5 + 0.5 * level);
  if (out.runs >= 2) {
    double ss = 0.0;
    for (std::size_t i = 0; i < successes.size(); ++i) {
      const double d = successes[i] - rate * trials[i];
      ss += d * d;
    }
    const double v = out.runs / (out.runs - 1.0) * ss / (n * n);
    if (v > 0.0) out.effective_n = std::min(n, rate * (1.0 - rate) / v);
    z = studentTQuantile(level, out.runs - 1);
  }
  out.interval = wilsonScore(rate, out.effective_n, z);
  out.interval.successes = out.successes;
  out.interval.trials = out.trials;
  return out;
}

std::string toString(Verdict v) {
  switch (v) {
    case Verdict::Reproduced:
      return "reproduced";
    case Verdict::Contradicted:
      return "contradicted";
    case Verdict::Inconclusive:
      return "inconclusive";
  }
  return "?";
}

Verdict verdictForPositive(double low, double high) {
  if (!std::isfinite(low) || !std::isfinite(high)) return Verdict::Inconclusive;
  if (low > 0.0) return Verdict::Reproduced;
  if (high < 0.0) return Verdict::Contradicted;
  return Verdict::Inconclusive;
}

bool PairedComparison::defined() const {
  return pairs >= 2 && std::isfinite(ci_low) && std::isfinite(ci_high);
}

PairedComparison comparePaired(const std::vector<std::vector<double>>& subject,
                               const std::vector<std::vector<double>>& baseline, double level) {
  if (subject.empty() || subject.size() != baseline.size()) {
    throw std::invalid_argument("a paired comparison needs the same NE list on both sides");
  }
  const std::size_t seeds = subject.front().size();
  for (std::size_t k = 0; k < subject.size(); ++k) {
    if (subject[k].size() != seeds || baseline[k].size() != seeds || seeds == 0) {
      throw std::invalid_argument("a paired comparison needs the same seeds on both sides");
    }
  }
  PairedComparison c;
  c.pairs = static_cast<int>(seeds);
  const double nes = static_cast<double>(subject.size());
  std::vector<double> per_seed(seeds, 0.0);
  bool normalisable = true;
  for (std::size_t k = 0; k < subject.size(); ++k) {
    const double bmean = std::accumulate(baseline[k].begin(), baseline[k].end(), 0.0) / seeds;
    const double smean = std::accumulate(subject[k].begin(), subject[k].end(), 0.0) / seeds;
    c.subject_mean += smean / nes;
    c.baseline_mean += bmean / nes;
    if (!(std::abs(bmean) > 0.0)) {
      normalisable = false;
      continue;
    }
    for (std::size_t s = 0; s < seeds; ++s) per_seed[s] += (subject[k][s] - baseline[k][s]) / std::abs(bmean) / nes;
  }
  if (!normalisable) {
    c.relative = c.ci_low = c.ci_high = c.sd = kNaN;
    return c;
  }
  const MeanInterval m = meanInterval(per_seed, level);
  c.relative = m.mean;
  c.sd = m.sd;
  c.ci_low = m.ci_low;
  c.ci_high = m.ci_high;
  return c;
}

Verdict verdictFor(const PairedComparison& c, bool lower_is_better) {
  if (!c.defined()) return Verdict::Inconclusive;
  return lower_is_better ? verdictForPositive(-c.ci_high, -c.ci_low) : verdictForPositive(c.ci_low, c.ci_high);
}

Verdict combineVerdicts(const std::vector<Verdict>& parts) {
  if (parts.empty()) return Verdict::Inconclusive;
  if (std::any_of(parts.begin(), parts.end(), [](Verdict v) { return v == Verdict::Contradicted; }))
    return Verdict::Contradicted;
  if (std::all_of(parts.begin(), parts.end(), [](Verdict v) { return v == Verdict::Reproduced; }))
    return Verdict::Reproduced;
  return Verdict::Inconclusive;
}

std::string toString(Magnitude m) {
  switch (m) {
    case Magnitude::Consistent:
      return "consistent";
    case Magnitude::Smaller:
      return "smaller";
    case Magnitude::Larger:
      return "larger";
    case Magnitude::Undefined:
      return "n/a";
  }
  return "?";
}

Magnitude magnitudeVerdict(double low, double high, double claimed) {
  if (!std::isfinite(low) || !std::isfinite(high) || !std::isfinite(claimed) || claimed == 0.0)
    return Magnitude::Undefined;
  // Along the claimed direction: the interval [low, high] becomes [lo, hi] and the claim |claimed|.
  const double sign = claimed > 0.0 ? 1.0 : -1.0;
  const double lo = sign > 0.0 ? low : -high;
  const double hi = sign > 0.0 ? high : -low;
  const double size = std::abs(claimed);
  if (hi < size) return Magnitude::Smaller;
  if (lo > size) return Magnitude::Larger;
  return Magnitude::Consistent;
}

Equivalence tost(double mean, double sd, int n, double margin, double alpha) {
  if (!(margin > 0.0)) throw std::invalid_argument("an equivalence margin must be positive");
  if (!(alpha > 0.0 && alpha < 0.5)) throw std::invalid_argument("a TOST level must lie in (0, 0.5)");
  Equivalence e;
  e.margin = margin;
  if (n < 2 || !std::isfinite(sd) || !std::isfinite(mean)) {
    e.p_value = e.ci_low = e.ci_high = kNaN;
    return e;
  }
  const double dof = n - 1.0;
  const double se = sd / std::sqrt(static_cast<double>(n));
  const boost::math::students_t t(dof);
  const double half = boost::math::quantile(t, 1.0 - alpha) * se;
  e.ci_low = mean - half;
  e.ci_high = mean + half;
  if (se == 0.0) {
    e.p_value = std::abs(mean) < margin ? 0.0 : 1.0;
  } else {
    const double p_lower = boost::math::cdf(boost::math::complement(t, (mean + margin) / se));  // H0: mean <= -margin
    const double p_upper = boost::math::cdf(t, (mean - margin) / se);                           // H0: mean >= +margin
    e.p_value = std::max(p_lower, p_upper);
  }
  e.equivalent = e.p_value < alpha;
  return e;
}

double pairedTPower(double effect, double sd, int n, double alpha) {
  if (n < 2 || !(sd > 0.0) || !std::isfinite(sd)) throw std::invalid_argument("power needs n >= 2 and sd > 0");
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("a test level must lie in (0, 1)");
  const double dof = n - 1.0;
  const double crit = boost::math::quantile(boost::math::students_t(dof), 1.0 - alpha / 2.0);
  const double lambda = effect * std::sqrt(static_cast<double>(n)) / sd;
  const boost::math::non_central_t nct(dof, lambda);
  return boost::math::cdf(boost::math::complement(nct, crit)) + boost::math::cdf(nct, -crit);
}

double minimumDetectableEffect(double sd, int n, double alpha, double power) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("a test level must lie in (0, 1)");
  if (!(power > 0.0 && power < 1.0)) throw std::invalid_argument("a power must lie in (0, 1)");
  if (n < 2 || !(sd >= 0.0) || !std::isfinite(sd)) return kNaN;
  if (sd == 0.0) return 0.0;  // identical differences: any non-zero effect is detected
  // Power rises monotonically with the effect; bisect on the noncentrality λ = effect·√n / sd.
  const double root_n = std::sqrt(static_cast<double>(n));
  double lo = 0.0;
  double hi = 1.0;
  while (pairedTPower(hi * sd / root_n, sd, n, alpha) < power) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (pairedTPower(mid * sd / root_n, sd, n, alpha) < power ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * sd / root_n;
}

std::optional<int> pairsNeeded(double sd, double target, int min_n, int max_n, double alpha, double power) {
  if (!(target > 0.0)) throw std::invalid_argument("a target effect must be positive");
  if (min_n < 2 || max_n < min_n) throw std::invalid_argument("pairs needed: 2 <= min_n <= max_n");
  if (!(sd >= 0.0) || !std::isfinite(sd)) return std::nullopt;
  for (int n = min_n; n <= max_n; ++n)
    if (minimumDetectableEffect(sd, n, alpha, power) <= target) return n;
  return std::nullopt;
}

}  // namespace gmaponet::study
