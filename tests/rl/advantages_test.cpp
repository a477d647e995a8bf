// The return and advantage estimators (rl/advantages.hpp) and the KL estimators of the clipped
// update (rl/clipped_update.hpp) against values computed by hand.
//
// The episode used throughout: rewards r = (1, 0, 2), values V(s_0..s_3) = (0.5, 0.25, 1, 3),
// γ = 0.5, λ = 0.5. TD errors (eq 5), bootstrapping from V(s_3) = 3 at the step limit:
//   δ_2 = 2 + 0.5·3 − 1 = 2.5,  δ_1 = 0 + 0.5·1 − 0.25 = 0.25,  δ_0 = 1 + 0.5·0.25 − 0.5 = 0.625;
// and with V(s_3) = 0 when the episode ended on the goal or a collision: δ_2 = 2 − 1 = 1.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rl/advantages.hpp"
#include "rl/clipped_update.hpp"

namespace gmaponet::rl {
namespace {

const std::vector<float> kRewards = {1.0F, 0.0F, 2.0F};
const std::vector<float> kValues = {0.5F, 0.25F, 1.0F, 3.0F};

Trajectory episode(bool terminal) {
  return {kRewards.data(), kValues.data(), 3, terminal};
}

void expectAll(const std::vector<double>& actual, const std::vector<double>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(actual[k], expected[k], 1e-12) << "entry " << k;
}

TEST(Advantages, GaeFollowsEquations5And6) {
  // A_t = δ_t + γλ A_{t+1}, γλ = 0.25: A_2 = 2.5, A_1 = 0.25 + 0.25·2.5, A_0 = 0.625 + 0.25·0.875.
  expectAll(gaeAdvantages(episode(false), 0.5, 0.5), {0.84375, 0.875, 2.5});
  // Terminal: A_2 = 1, A_1 = 0.25 + 0.25·1 = 0.5, A_0 = 0.625 + 0.25·0.5 = 0.75.
  expectAll(gaeAdvantages(episode(true), 0.5, 0.5), {0.75, 0.5, 1.0});
  // λ = 0: the TD errors themselves.
  expectAll(gaeAdvantages(episode(false), 0.5, 0.0), {0.625, 0.25, 2.5});
}

TEST(Advantages, TdTargetsFollowEquation13) {
  // y_t = r_t + γ V(s_{t+1}).
  expectAll(tdTargets(episode(false), 0.5), {1.125, 0.5, 3.5});
  expectAll(tdTargets(episode(true), 0.5), {1.125, 0.5, 2.0});
}

TEST(Advantages, LambdaReturnsAreAdvantagePlusValueAndTheMonteCarloReturnAtLambdaOne) {
  const Trajectory e = episode(false);
  expectAll(lambdaReturns(e, gaeAdvantages(e, 0.5, 0.5)), {1.34375, 1.125, 3.5});
  // λ = 1, terminal: the discounted return G_2 = 2, G_1 = 0 + 0.5·2 = 1, G_0 = 1 + 0.5·1 = 1.5.
  const Trajectory t = episode(true);
  expectAll(lambdaReturns(t, gaeAdvantages(t, 0.5, 1.0)), {1.5, 1.0, 2.0});
  EXPECT_THROW(lambdaReturns(t, {1.0}), std::invalid_argument);
}

TEST(Advantages, NStepReturnsBootstrapFromTheValueNStepsAhead) {
  // n = 2: R_0 = 1 + 0.5·0 + 0.25·V(s_2) = 1.25; R_1 = 0 + 0.5·2 + 0.25·V(s_3) = 1.75;
  // R_2 = 2 + 0.5·V(s_3) = 3.5 (the episode ends first).
  expectAll(nStepReturns(episode(false), 0.5, 2), {1.25, 1.75, 3.5});
  // Terminal: no bootstrap past the end: R_1 = 0 + 0.5·2 = 1, R_2 = 2.
  expectAll(nStepReturns(episode(true), 0.5, 2), {1.25, 1.0, 2.0});
  // n = 1 is the TD(0) target; n ≥ T on a terminal episode the Monte Carlo return.
  expectAll(nStepReturns(episode(false), 0.5, 1), tdTargets(episode(false), 0.5));
  expectAll(nStepReturns(episode(true), 0.5, 10), {1.5, 1.0, 2.0});
  EXPECT_THROW(nStepReturns(episode(true), 0.5, 0), std::invalid_argument);
}

TEST(Advantages, NormalisationFollowsEquation7) {
  // (1, 2, 3, 4): mean 2.5, sample standard deviation sqrt(5/3).
  const torch::Tensor a = torch::tensor({1.0F, 2.0F, 3.0F, 4.0F});
  const torch::Tensor n = normalizedAdvantages(a, 0.0);
  const double sd = std::sqrt(5.0 / 3.0);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(n[k].item<double>(), (k + 1 - 2.5) / sd, 1e-6);
  // C keeps a single advantage (standard deviation 0) finite: it becomes 0.
  EXPECT_EQ(normalizedAdvantages(torch::tensor({5.0F}), 1e-8)[0].item<double>(), 0.0);
  // C enters the denominator: (A − mean) / (sd + C).
  EXPECT_NEAR(normalizedAdvantages(a, 1.0)[3].item<double>(), 1.5 / (sd + 1.0), 1e-6);
}

TEST(Advantages, GroupReturnsAreNormalisedWithinTheirGroup) {
  // Groups of 3: (1, 3, 5) has mean 3 and sample sd 2; the last group (10) is alone: sd 0, and a
  // tiny C keeps its 0 / C at 0.
  expectAll(groupNormalizedReturns({1.0, 3.0, 5.0, 10.0}, 3, 1e-300), {-1.0, 0.0, 1.0, 0.0});
  expectAll(groupNormalizedReturns({1.0, 3.0, 5.0, 10.0}, 3, 1.0), {-2.0 / 3.0, 0.0, 2.0 / 3.0, 0.0});
  EXPECT_THROW(groupNormalizedReturns({1.0}, 0, 1.0), std::invalid_argument);
}

TEST(Advantages, BadTrajectoriesAreRejected) {
  Trajectory empty = episode(false);
  empty.steps = 0;
  EXPECT_THROW(gaeAdvantages(empty, 0.5, 0.5), std::invalid_argument);
  Trajectory no_values = episode(false);
  no_values.values = nullptr;
  EXPECT_THROW(tdTargets(no_values, 0.5), std::invalid_argument);
}

TEST(KlEstimators, K3AndTheMeanKlMatchHandValues) {
  // k3(log r) = exp(−log r) + log r − 1: 0 at r = 1, 1/2 + ln 2 − 1 at r = 2, 2 − ln 2 − 1 at r = 1/2.
  const double ln2 = std::log(2.0);
  const torch::Tensor k3 = k3Estimate(torch::tensor({0.0, ln2, -ln2}, torch::kFloat64));
  EXPECT_NEAR(k3[0].item<double>(), 0.0, 1e-15);
  EXPECT_NEAR(k3[1].item<double>(), 0.5 + ln2 - 1.0, 1e-15);
  EXPECT_NEAR(k3[2].item<double>(), 1.0 - ln2, 1e-15);
  // KL((1/2, 1/2) ‖ (1/4, 3/4)) = ½ ln 2 + ½ ln(2/3) = ½ ln(4/3); the mean over two equal rows.
  const torch::Tensor old_lp = torch::log(torch::tensor({{0.5, 0.5}, {0.5, 0.5}}, torch::kFloat64));
  const torch::Tensor new_lp = torch::log(torch::tensor({{0.25, 0.75}, {0.25, 0.75}}, torch::kFloat64));
  EXPECT_NEAR(meanKl(old_lp, new_lp).item<double>(), 0.5 * std::log(4.0 / 3.0), 1e-15);
  EXPECT_NEAR(meanKl(old_lp, old_lp).item<double>(), 0.0, 1e-15);
}

}  // namespace
}  // namespace gmaponet::rl
