// The relaxed start (opt/warm_start.hpp) and what it buys Ipopt: the relaxed positions solve the
// turn-free part of the NLP, which on the serpentine benchmark is the whole problem (its turn rows
// do not bind at the optimum), so the start must reach Ipopt's optimum on its own; and Ipopt's
// iteration count from it is a regression guard (measured, not a timing).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench/serpentine_problem.hpp"
#include "opt/ipopt_smoother.hpp"
#include "opt/trajectory_nlp.hpp"
#include "opt/warm_start.hpp"

namespace gmaponet {
namespace {

double relative(double a, double b) {
  return std::abs(a - b) / std::max(1.0, std::abs(b));
}

TEST(RelaxedStart, ReachesIpoptsOptimumInsideTheBoundsWithoutRaisingTheObjective) {
  const bench::SerpentineProblem p = bench::serpentine(50);
  opt::SmootherSettings coarse;
  coarse.warm_start = opt::WarmStart::Coarse;
  const opt::NlpBuild from_coarse = opt::buildTrajectoryNlp(p.scenario.world, p.scenario.uav, p.query, coarse);
  const opt::NlpBuild relaxed = opt::buildTrajectoryNlp(p.scenario.world, p.scenario.uav, p.query, {});
  ASSERT_TRUE(from_coarse.nlp && relaxed.nlp);
  EXPECT_FALSE(from_coarse.nlp->relaxedStart());
  EXPECT_TRUE(relaxed.nlp->relaxedStart());
  const opt::TrajectoryNlp& nlp = *relaxed.nlp;
  const std::vector<double>& x = nlp.startPoint();
  for (int i = 0; i < nlp.variableCount(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    EXPECT_GE(x[u], nlp.lowerBounds()[u]) << i;
    EXPECT_LE(x[u], nlp.upperBounds()[u]) << i;
  }
  // The relaxed start is feasible for every row (the turn rows included) here …
  EXPECT_LE(nlp.maxViolation(x.data()), 1e-9);
  // … and as good as Ipopt's optimum (eq 32 plus smoothness), far below the coarse start.
  const opt::SmoothResult r = opt::IpoptSmoother().smooth(p.scenario.world, p.scenario.uav, p.query);
  ASSERT_TRUE(r.usable()) << r.brief();
  const double optimum = r.after.total() + r.smoothness_after;
  EXPECT_LT(relative(nlp.objective(x.data()), optimum), 1e-6) << nlp.objective(x.data()) << " vs " << optimum;
  EXPECT_GT(from_coarse.nlp->objective(from_coarse.nlp->startPoint().data()), 1.3 * optimum);

  // relaxStart never raises the objective and keeps speeds (and anything but positions) as they were.
  std::vector<double> y = from_coarse.nlp->startPoint();
  const opt::RelaxReport one = opt::relaxStart(*from_coarse.nlp, y, 1, 1e-3);
  EXPECT_EQ(one.iterations, 1);
  EXPECT_LE(one.objective_after, one.objective_before);
  const int first_speed = from_coarse.nlp->layout().firstSpeedIndex();
  for (int i = first_speed; i < from_coarse.nlp->variableCount(); ++i) {
    EXPECT_EQ(y[static_cast<std::size_t>(i)], from_coarse.nlp->startPoint()[static_cast<std::size_t>(i)]);
  }
}

// The relaxed start's regression guard: from the relaxed start Ipopt needs at most 4 iterations
// at every benchmark size (measured: 3 at 10, 50, 100 and 500 waypoints, where the coarse start needs
// 9 / 12 / 14 / 15), reaching the coarse start's F.
TEST(RelaxedStart, IpoptNeedsAtMostTheMeasuredIterationsAtEveryBenchmarkSize) {
  opt::SmootherSettings coarse;
  coarse.warm_start = opt::WarmStart::Coarse;
  for (int n : {10, 50, 100, 500}) {
    const bench::SerpentineProblem p = bench::serpentine(n);
    const opt::SmoothResult r = opt::IpoptSmoother().smooth(p.scenario.world, p.scenario.uav, p.query);
    ASSERT_TRUE(r.usable()) << n << ": " << r.brief();
    EXPECT_LE(r.iterations, 4) << n;
    const opt::SmoothResult c = opt::IpoptSmoother(coarse).smooth(p.scenario.world, p.scenario.uav, p.query);
    ASSERT_TRUE(c.usable()) << n << ": " << c.brief();
    EXPECT_GE(c.iterations, 2 * r.iterations) << n;
    EXPECT_LT(relative(r.after.total(), c.after.total()), 1e-6) << n;
  }
}

}  // namespace
}  // namespace gmaponet
