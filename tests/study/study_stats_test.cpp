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

}  // namespace
}  // namespace gmaponet::study
