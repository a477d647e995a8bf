#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "study/study_stats.hpp"

namespace gmaponet::study {
namespace {

// Two-sided 95 % quantiles of Student's t from the standard tables (e.g. NIST/SEMATECH e-Handbook,
// Table 1.3.6.7.2), an independent reference for the Boost computation.
TEST(StudyStats, StudentTQuantilesMatchTheTables) {
  EXPECT_NEAR(studentTQuantile(0.95, 1), 12.706, 1e-3);
  EXPECT_NEAR(studentTQuantile(0.95, 4), 2.776, 1e-3);
  EXPECT_NEAR(studentTQuantile(0.95, 9), 2.262, 1e-3);
  EXPECT_NEAR(studentTQuantile(0.95, 30), 2.042, 1e-3);
  EXPECT_NEAR(studentTQuantile(0.99, 9), 3.250, 1e-3);
  EXPECT_THROW(studentTQuantile(0.95, 0), std::invalid_argument);
}

TEST(StudyStats, MeanIntervalOnKnownData) {
  // 1..5: mean 3, s = sqrt(2.5), half width t(4) s / sqrt(5) = 2.7764451 * 0.7071068.
  const MeanInterval m = meanInterval({1, 2, 3, 4, 5});
  EXPECT_EQ(m.n, 5);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.sd, std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(m.ci_low, 3.0 - 1.963243, 1e-5);
  EXPECT_NEAR(m.ci_high, 3.0 + 1.963243, 1e-5);
  const MeanInterval same = meanInterval({7, 7, 7});
  EXPECT_DOUBLE_EQ(same.ci_low, 7.0);
  EXPECT_DOUBLE_EQ(same.ci_high, 7.0);
  const MeanInterval one = meanInterval({4});
  EXPECT_FALSE(one.defined());
  EXPECT_TRUE(std::isnan(one.ci_low));
  EXPECT_THROW(meanInterval({}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(median({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
}

TEST(StudyStats, CensoredNceIsABoundAndItsMedianIsExactOnlyWhileFewerThanHalfAreCensored) {
  // Five runs at NE 50, two never converged: restricted values 10, 20, 50, 30, 50.
  const CensoredSummary two = summarizeCensored({10.0, 20.0, std::nullopt, 30.0, std::nullopt}, 50);
  EXPECT_EQ(two.runs, 5);
  EXPECT_EQ(two.censored, 2);
  EXPECT_FALSE(two.exact());
  EXPECT_DOUBLE_EQ(two.restricted.mean, 32.0);  // a lower bound of the true mean
  ASSERT_TRUE(two.median.has_value());
  EXPECT_DOUBLE_EQ(*two.median, 30.0);
  // Three of five censored: the median is one of the censored runs, "> NE".
  const CensoredSummary three = summarizeCensored({10.0, std::nullopt, std::nullopt, 30.0, std::nullopt}, 50);
  EXPECT_EQ(three.censored, 3);
  EXPECT_FALSE(three.median.has_value());
  // Even count: both middle values must be observed.
  EXPECT_FALSE(summarizeCensored({10.0, std::nullopt, 20.0, std::nullopt}, 50).median.has_value());
  const CensoredSummary one_of_four = summarizeCensored({10.0, std::nullopt, 20.0, 30.0}, 50);
  ASSERT_TRUE(one_of_four.median.has_value());
  EXPECT_DOUBLE_EQ(*one_of_four.median, 25.0);
  const CensoredSummary none = summarizeCensored({10.0, 20.0}, 50);
  EXPECT_TRUE(none.exact());
  EXPECT_DOUBLE_EQ(*none.median, 15.0);
  EXPECT_THROW(summarizeCensored({60.0}, 50), std::invalid_argument);  // an NCE beyond NE is impossible
}

TEST(StudyStats, ClopperPearsonMatchesPublishedValues) {
  // 8 of 10: [0.4439, 0.9748]; 0 of 10: [0, 0.3085]; 10 of 10: [0.6915, 1].
  const Proportion p = clopperPearson(8, 10);
  EXPECT_DOUBLE_EQ(p.rate, 0.8);
  EXPECT_NEAR(p.ci_low, 0.4439, 1e-4);
  EXPECT_NEAR(p.ci_high, 0.9748, 1e-4);
  EXPECT_DOUBLE_EQ(clopperPearson(0, 10).ci_low, 0.0);
  EXPECT_NEAR(clopperPearson(0, 10).ci_high, 0.3085, 1e-4);
  EXPECT_NEAR(clopperPearson(10, 10).ci_low, 0.6915, 1e-4);
  EXPECT_DOUBLE_EQ(clopperPearson(10, 10).ci_high, 1.0);
  EXPECT_THROW(clopperPearson(3, 2), std::invalid_argument);
}

TEST(StudyStats, WilsonMatchesPublishedValues) {
  // Wilson score intervals at z = 1.96 (Newcombe 1998, Statistics in Medicine 17, method 3):
  // 8 of 10: [0.4902, 0.9433]; 0 of 10: [0, 0.2775]; 10 of 10: [0.7225, 1].
  const Proportion p = wilson(8, 10);
  EXPECT_DOUBLE_EQ(p.rate, 0.8);
  EXPECT_NEAR(p.ci_low, 0.4902, 1e-4);
  EXPECT_NEAR(p.ci_high, 0.9433, 1e-4);
  EXPECT_DOUBLE_EQ(wilson(0, 10).ci_low, 0.0);
  EXPECT_NEAR(wilson(0, 10).ci_high, 0.2775, 1e-4);
  EXPECT_NEAR(wilson(10, 10).ci_low, 0.7225, 1e-4);
  EXPECT_DOUBLE_EQ(wilson(10, 10).ci_high, 1.0);
  EXPECT_THROW(wilson(11, 10), std::invalid_argument);
  EXPECT_THROW(wilsonScore(0.5, 0.0, 1.96), std::invalid_argument);
}

TEST(StudyStats, PooledProportionWidensWithTheSpreadBetweenSeedsAndStaysInTheUnitInterval) {
  const double t3 = 3.182446305284263;  // Student t, 3 degrees of freedom, 95 %
  // Seeds that all-or-nothing disagree: 20/20, 0/20, 20/20, 0/20. Pooled rate 1/2; the between-seed
  // variance 4/3 · 4 · 10² / 80² = 1/12 leaves n_eff = (1/4) / (1/12) = 3 of the 80 episodes.
  const PooledProportion split = pooledProportion({20, 0, 20, 0}, {20, 20, 20, 20});
  EXPECT_EQ(split.trials, 80);
  EXPECT_DOUBLE_EQ(split.interval.rate, 0.5);
  EXPECT_NEAR(split.effective_n, 3.0, 1e-12);
  EXPECT_NEAR(split.interval.ci_low, wilsonScore(0.5, 3.0, t3).ci_low, 1e-12);
  EXPECT_NEAR(split.interval.ci_low, 0.060830, 1e-6);  // by hand: (0.5 + t²/6 ∓ t·√(1/12 + t²/36)) / (1 + t²/3)
  EXPECT_NEAR(split.interval.ci_high, 0.939170, 1e-6);
  // Wilson over the 80 episodes as if independent would claim [0.39, 0.61].
  EXPECT_GT(wilson(40, 80).ci_low, 0.39);

  // Near 1: 20/20, 20/20, 20/20, 10/20. Student t over the four rates gives 0.875 ± 0.398, past 1;
  // pooled: Σ(k − p n)² = 3 · 2.5² + 7.5² = 75, v = 4/3 · 75 / 6400, n_eff = 0.875 · 0.125 / v = 7.
  const PooledProportion high = pooledProportion({20, 20, 20, 10}, {20, 20, 20, 20});
  EXPECT_GT(meanInterval({1.0, 1.0, 1.0, 0.5}).ci_high, 1.0);
  EXPECT_NEAR(high.effective_n, 7.0, 1e-9);
  EXPECT_NEAR(high.interval.ci_low, 0.315850, 1e-6);
  EXPECT_NEAR(high.interval.ci_high, 0.990666, 1e-6);

  // Seeds that agree add no spread: n_eff is every episode (the design effect is never below 1),
  // at Student t's critical value; one seed is Wilson over its episodes.
  const PooledProportion same = pooledProportion({20, 20, 20, 20}, {20, 20, 20, 20});
  EXPECT_DOUBLE_EQ(same.effective_n, 80.0);
  EXPECT_DOUBLE_EQ(same.interval.ci_high, 1.0);
  EXPECT_NEAR(same.interval.ci_low, wilsonScore(1.0, 80.0, t3).ci_low, 1e-12);
  const PooledProportion one = pooledProportion({8}, {10});
  EXPECT_NEAR(one.interval.ci_low, wilson(8, 10).ci_low, 1e-12);
  EXPECT_NEAR(one.interval.ci_high, wilson(8, 10).ci_high, 1e-12);
  // Binomial-looking spread (10/20 and 12/20 and 8/20): n_eff capped at the 60 episodes.
  EXPECT_DOUBLE_EQ(pooledProportion({10, 12, 8}, {20, 20, 20}).effective_n, 60.0);
  EXPECT_THROW(pooledProportion({}, {}), std::invalid_argument);
  EXPECT_THROW(pooledProportion({3}, {2}), std::invalid_argument);
  EXPECT_THROW(pooledProportion({1, 2}, {2}), std::invalid_argument);
}

TEST(StudyStats, PairedVerdictsOnAClearWinAClearLossAndAnOverlap) {
  const std::vector<double> fast = {10, 12, 11, 13, 9};
  const std::vector<double> slow = {50, 52, 48, 51, 49};
  const std::vector<double> mixed_a = {10, 50, 30, 20, 40};
  const std::vector<double> mixed_b = {30, 20, 40, 50, 10};
  // NCE: lower is better.
  const PairedComparison win = comparePaired({fast}, {slow});
  EXPECT_NEAR(win.relative, (-40 - 40 - 37 - 38 - 40) / 5.0 / 50.0, 1e-12);
  EXPECT_LT(win.ci_high, 0.0);
  EXPECT_EQ(verdictFor(win, true), Verdict::Reproduced);
  EXPECT_EQ(verdictFor(comparePaired({slow}, {fast}), true), Verdict::Contradicted);
  EXPECT_EQ(verdictFor(comparePaired({mixed_a}, {mixed_b}), true), Verdict::Inconclusive);
  // AR: higher is better, the same numbers read the other way.
  EXPECT_EQ(verdictFor(win, false), Verdict::Contradicted);
  // Over several NE the per-seed relative differences are averaged before the interval.
  const PairedComparison two = comparePaired({fast, slow}, {slow, fast});
  EXPECT_EQ(two.pairs, 5);
  // Baseline means 50 (slow) and 11 (fast); the mean of slow − fast is 39.
  EXPECT_NEAR(two.relative, (-39.0 / 50.0 + 39.0 / 11.0) / 2.0, 1e-12);
  EXPECT_EQ(verdictFor(comparePaired({fast}, {fast}), true), Verdict::Inconclusive);  // zero-width at zero
  const PairedComparison single = comparePaired({{3.0}}, {{4.0}});
  EXPECT_FALSE(single.defined());
  EXPECT_EQ(verdictFor(single, true), Verdict::Inconclusive);
  EXPECT_THROW(comparePaired({fast}, {{1, 2}}), std::invalid_argument);
}

TEST(StudyStats, ClaimsOfSeveralComparisonsNeedEveryOne) {
  using V = Verdict;
  EXPECT_EQ(combineVerdicts({V::Reproduced, V::Reproduced}), V::Reproduced);
  EXPECT_EQ(combineVerdicts({V::Reproduced, V::Inconclusive}), V::Inconclusive);
  EXPECT_EQ(combineVerdicts({V::Reproduced, V::Contradicted, V::Inconclusive}), V::Contradicted);
  EXPECT_EQ(combineVerdicts({}), V::Inconclusive);
  EXPECT_EQ(toString(V::Reproduced), "reproduced");
  EXPECT_EQ(toString(V::Contradicted), "contradicted");
  EXPECT_EQ(toString(V::Inconclusive), "inconclusive");
}

// Magnitude verdicts on constructed intervals: the claimed effect inside, beyond the interval
// (larger), short of it (smaller), in both claimed directions.
TEST(StudyStats, MagnitudeVerdicts) {
  // A claimed 20 % reduction inside our [-30 %, -10 %].
  EXPECT_EQ(magnitudeVerdict(-0.30, -0.10, -0.20), Magnitude::Consistent);
  // A claimed 80 % reduction against our [-3.9 %, +8.5 %]: our effect is far smaller in size.
  EXPECT_EQ(magnitudeVerdict(-0.039, 0.085, -0.80), Magnitude::Smaller);
  // A claimed +1 % against our [+10.6 %, +41.8 %]: ours is larger (outside above).
  EXPECT_EQ(magnitudeVerdict(0.106, 0.418, 0.01), Magnitude::Larger);
  // A claimed 10 % reduction against our [-50 %, -20 %]: larger along the claimed (downward) direction.
  EXPECT_EQ(magnitudeVerdict(-0.50, -0.20, -0.10), Magnitude::Larger);
  // A claimed +50 % against our [-30 %, -10 %] (the other side of zero): smaller.
  EXPECT_EQ(magnitudeVerdict(-0.30, -0.10, 0.50), Magnitude::Smaller);
  // A claimed +16 % against our [+20 %, +30 %]: outside above, larger; against [+5 %, +15 %]: smaller.
  EXPECT_EQ(magnitudeVerdict(0.20, 0.30, 0.16), Magnitude::Larger);
  EXPECT_EQ(magnitudeVerdict(0.05, 0.15, 0.16), Magnitude::Smaller);
  // The bounds belong to the interval.
  EXPECT_EQ(magnitudeVerdict(0.16, 0.30, 0.16), Magnitude::Consistent);
  EXPECT_EQ(magnitudeVerdict(std::nan(""), 0.3, 0.16), Magnitude::Undefined);
  EXPECT_EQ(magnitudeVerdict(-0.1, 0.3, 0.0), Magnitude::Undefined);
  EXPECT_EQ(toString(Magnitude::Smaller), "smaller");
}

// The paired differences d = {0.15, -0.05, 0.35, -0.25, 0.25, -0.15, 0.05, 0.45, -0.35, 0.05}, by hand:
// n = 10, mean 0.5 / 10 = 0.05, deviations ±0.1, ±0.3, ±0.2, ±0.4, 0, 0, so Σ(d − mean)² = 0.6,
// s² = 0.6 / 9 = 1/15, s = 0.258199, standard error s / √10 = 0.0816497.
const std::vector<double> kDifferences = {0.15, -0.05, 0.35, -0.25, 0.25, -0.15, 0.05, 0.45, -0.35, 0.05};

TEST(StudyStats, EquivalenceByTwoOneSidedTests) {
  const MeanInterval m = meanInterval(kDifferences);
  ASSERT_NEAR(m.mean, 0.05, 1e-12);
  ASSERT_NEAR(m.sd, std::sqrt(1.0 / 15.0), 1e-12);
  // Margin 0.3: t = (0.05 + 0.3) / 0.0816497 = 4.287 and (0.05 − 0.3) / 0.0816497 = −3.062 on 9
  // degrees of freedom; the larger one-sided p-value is P(T9 < −3.062) = 0.00677. The 90 % interval
  // 0.05 ± t(0.95, 9) · 0.0816497 = 0.05 ± 1.8331 · 0.0816497 = [−0.0997, 0.1997] lies inside ±0.3.
  const Equivalence wide = tost(m.mean, m.sd, m.n, 0.3);
  EXPECT_TRUE(wide.equivalent);
  EXPECT_NEAR(wide.p_value, 0.00677, 5e-5);
  EXPECT_NEAR(wide.ci_low, 0.05 - 1.833113 * 0.0816497, 1e-5);
  EXPECT_NEAR(wide.ci_high, 0.05 + 1.833113 * 0.0816497, 1e-5);
  // Margin 0.1: (0.05 − 0.1) / 0.0816497 = −0.612, P(T9 < −0.612) = 0.278: not equivalent.
  const Equivalence narrow = tost(m.mean, m.sd, m.n, 0.1);
  EXPECT_FALSE(narrow.equivalent);
  EXPECT_NEAR(narrow.p_value, 0.2777, 5e-4);
  // A mean of 0.5 with the same spread is not equivalent within ±0.3 (its 90 % interval [0.35, 0.65]
  // lies outside).
  EXPECT_FALSE(tost(0.5, m.sd, m.n, 0.3).equivalent);
  EXPECT_TRUE(std::isnan(tost(0.0, std::nan(""), 1, 0.1).p_value));
  EXPECT_THROW(tost(0.0, 1.0, 5, 0.0), std::invalid_argument);
}

TEST(StudyStats, PowerOfThePairedTestAgainstAHandComputation) {
  // The same differences: s = 0.258199, n = 10. The two-sided 5 % test rejects when
  // |mean| / (s / √10) > t(0.975, 9) = 2.262157. Its power at a true effect δ is
  // P(|T'| > 2.262157), T' noncentral t with 9 degrees of freedom and noncentrality δ√10 / s.
  // Reference point: at δ = s (Cohen's d = 1) the power is 0.8031 (the standard tables; R's
  // power.t.test(n = 10, delta = 1, type = "one.sample") gives 0.8030969).
  // The 80 % point by hand, normal approximation with the t correction:
  //   MDE ≈ (t(0.975, 9) + t(0.80, 9)) · s / √10 = (2.262157 + 0.883404) · 0.0816497 = 0.256836.
  // The exact noncentral-t solution is noncentrality 3.14963, MDE = 3.14963 · 0.0816497 = 0.257166
  // (d = 0.99600), 0.1 % above the approximation.
  const MeanInterval m = meanInterval(kDifferences);
  EXPECT_NEAR(pairedTPower(m.sd, m.sd, m.n), 0.80310, 5e-5);
  const double mde = minimumDetectableEffect(m.sd, m.n);
  EXPECT_NEAR(mde, 0.257166, 2e-5);
  EXPECT_NEAR(mde, 0.256836, 1e-3);  // the hand approximation
  EXPECT_NEAR(pairedTPower(mde, m.sd, m.n), 0.8, 1e-9);
  EXPECT_NEAR(pairedTPower(-mde, m.sd, m.n), 0.8, 1e-9);  // two-sided: symmetric
  EXPECT_NEAR(pairedTPower(0.0, m.sd, m.n), 0.05, 1e-9);  // the test's level at no effect
  EXPECT_DOUBLE_EQ(minimumDetectableEffect(0.0, 10), 0.0);
  EXPECT_TRUE(std::isnan(minimumDetectableEffect(0.3, 1)));
  // Seeds needed, d_n = MDE / s at n pairs: d_15 = 0.77802, d_16 = 0.74947, d_24 = 0.59718,
  // d_25 = 0.58403, d_30 = 0.52924. A target of 0.2 (half a claimed 40 %) needs d ≤ 0.7746: 16
  // pairs, raised to the minimum of 20; a target of 0.152 needs d ≤ 0.58869: 25; 0.13 (d ≤ 0.50349)
  // is beyond 30.
  EXPECT_EQ(pairsNeeded(m.sd, 0.2, 2, 30), std::optional<int>(16));
  EXPECT_EQ(pairsNeeded(m.sd, 0.2, 20, 30), std::optional<int>(20));
  EXPECT_EQ(pairsNeeded(m.sd, 0.152, 20, 30), std::optional<int>(25));
  EXPECT_EQ(pairsNeeded(m.sd, 0.13, 20, 30), std::nullopt);
  EXPECT_NEAR(minimumDetectableEffect(1.0, 25), 0.58403, 1e-4);
}

}  // namespace
}  // namespace gmaponet::study
