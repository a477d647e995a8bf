#include <gtest/gtest.h>

#include <iostream>

#include "study/episode_diagnostic.hpp"
#include "study/study.hpp"

namespace gmaponet::study {
namespace {

rl::EpisodeSource builtin(const std::string& name) {
  rl::EpisodeSource s;
  s.kind = rl::EpisodeSource::Kind::Builtin;
  s.builtin = name;
  return s;
}

void expectConsistent(const EpisodeDiagnostic& d) {
  // The optimum exists, exact A* finds it, and neither is shorter than the static shortest path.
  ASSERT_GT(d.optimal_steps, 0) << d.source;
  EXPECT_LE(d.optimal_steps, d.max_steps);
  EXPECT_TRUE(d.astar_training_solved);
  EXPECT_GE(d.astar_training_length_cells, d.geodesic_cells - 1e-9);
  EXPECT_GE(d.optimal_length_cells, d.geodesic_cells - 1e-9);
  if (d.optimal_hovers == 0) {
    EXPECT_NEAR(d.astar_training_length_cells, d.optimal_length_cells, 1e-6);
  }
  // A shortest-path field has no local minimum: every cell has a neighbour one move closer.
  EXPECT_EQ(d.geodesic.strict, 0);
  EXPECT_EQ(d.geodesic.non_strict, 0);
  EXPECT_EQ(d.geodesic_descent.end, rl::StepEvent::Goal);
  EXPECT_EQ(d.random.goal + d.random.collisions + d.random.step_limit, d.random.episodes);
  EXPECT_LE(d.aliasing.aliased_states, d.aliasing.states);
  EXPECT_LE(d.aliasing.observations, d.aliasing.states);
}

// The evidence of docs/results/study.md ("paper-3d under the paper observation"): the table is
// printed (ctest -R EpisodeDiagnostic -V).
TEST(EpisodeDiagnostic, Paper3dUnderThePaperAndTheFullObservation) {
  const rl::EnvSettings paper_env = studyEnvSettings(rl::ObservationMode::Paper);
  rl::EnvSettings wide_env = paper_env;
  wide_env.observation.radius_xy = 2;
  wide_env.observation.radius_z = 2;
  const EpisodeDiagnostic flat = diagnoseEpisode(builtin("paper-2d"), paper_env);
  const EpisodeDiagnostic paper = diagnoseEpisode(builtin("paper-3d"), paper_env);
  const EpisodeDiagnostic wide = diagnoseEpisode(builtin("paper-3d"), wide_env);
  const EpisodeDiagnostic full = diagnoseEpisode(builtin("paper-3d"), studyEnvSettings(rl::ObservationMode::Full));
  for (const auto* d : {&flat, &paper, &wide, &full}) expectConsistent(*d);
  std::cout << diagnosticMarkdown({flat, paper, wide, full});
  // Without movers the paper observation (which holds the cell's position) aliases nothing.
  EXPECT_EQ(flat.movers, 0);
  EXPECT_EQ(flat.aliasing.aliased_groups, 0);
  // The full observation carries the step (its step fraction): no two states share one.
  EXPECT_EQ(full.aliasing.observations, full.aliasing.states);
  EXPECT_EQ(full.aliasing.aliased_groups, 0);
  // The paper observation has no clock: with the movers out of sight, one cell at two steps looks the
  // same, and on paper-3d some such pairs need different actions — but none on the optimal episode.
  EXPECT_LT(paper.aliasing.observations, paper.aliasing.states);
  EXPECT_GT(paper.aliasing.aliased_groups, 0);
  EXPECT_EQ(paper.aliasing.optimal_path_aliased, 0);
  EXPECT_EQ(paper.optimal_steps, full.optimal_steps);  // one episode, whatever the observation
}

}  // namespace
}  // namespace gmaponet::study
