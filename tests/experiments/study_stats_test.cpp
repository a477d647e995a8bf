#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "experiments/study_stats.hpp"

namespace gmaponet::experiments {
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
}  // namespace gmaponet::experiments
