// Training in the closed loop: rl::GridEnv on closed-loop episodes is the flight of
// `gmaponet fly` -- the same realised traffic, the same sensing and prediction, the same observation.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rl/environment.hpp"
#include "rl/episode_source.hpp"
#include "rl/observation.hpp"
#include "rl/policy.hpp"
#include "rl/trainer.hpp"
#include "sim/flight.hpp"
#include "sim/policy_pilot.hpp"
#include "tests/sim/sim_test_util.hpp"
#include "tests/test_util.hpp"

namespace gmaponet::sim {
namespace {

using core::Cell;

std::string shippedPolicy() {
  return std::string(GMAPONET_SOURCE_DIR) + "/models/gmaponet-3d";
}

// An untrained policy of the paper observation (its greedy moves are arbitrary but deterministic,
// which is all the comparison with the simulator needs).
rl::Policy untrainedPaperPolicy() {
  rl::TrainerSettings s = rl::TrainerSettings::preset("gmaponet");
  s.env.observation.mode = rl::ObservationMode::Paper;
  rl::EpisodeSource src;
  src.kind = rl::EpisodeSource::Kind::Procedural;
  src.procedural.nx = 8;
  src.procedural.ny = 8;
  src.procedural.nz = 3;
  src.procedural.moving = 2;
  return rl::Trainer(s, src).policy();
}

std::shared_ptr<const rl::EpisodeMap> closedLoopMap(const std::shared_ptr<const core::Scenario>& sc,
                                                    core::Connectivity conn, const traffic::Traffic& traffic,
                                                    double sensing_radius_cells,
                                                    const traffic::PredictionSettings& prediction = {
                                                        traffic::PredictionModel::ConstantVelocity},
                                                    std::shared_ptr<const traffic::Calibration> calibration = {}) {
  const std::shared_ptr<const core::World> world(sc, &sc->world);
  auto map = std::make_shared<rl::EpisodeMap>(*rl::makeEpisodeMap(world, sc->start, sc->goal, conn));
  auto loop = std::make_shared<rl::ClosedLoopEpisode>();
  loop->traffic = traffic;
  loop->sensing.radius_cells = sensing_radius_cells;
  loop->prediction = prediction;
  loop->calibration = std::move(calibration);
  map->closed_loop = loop;
  return map;
}

FlightEnd asFlightEnd(rl::StepEvent e) {
  switch (e) {
    case rl::StepEvent::Goal:
      return FlightEnd::Goal;
    case rl::StepEvent::StaticCollision:
      return FlightEnd::StaticCollision;
    case rl::StepEvent::LeftMap:
      return FlightEnd::LeftMap;
    case rl::StepEvent::MoverCollision:
      return FlightEnd::MoverCollision;
    default:
      return FlightEnd::StepLimit;
  }
}

// A closed-loop rollout of a policy is its flight through `gmaponet fly` (PolicyPilot): every cell,
// the end, and the shield's vetoes -- in both observation modes, with silent movers and deviation,
// with the constant-velocity prediction and with the calibrated one.
TEST(ClosedLoopTraining, TheEnvironmentFliesWhatTheSimulatorFlies) {
  const std::vector<rl::Policy> policies{rl::Policy::load(shippedPolicy()), untrainedPaperPolicy()};
  int flights = 0;
  int mover_collisions = 0;
  int vetoes = 0;
  for (const rl::Policy& policy : policies) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const auto sc = std::make_shared<const core::Scenario>(test::proceduralScenario(14, 14, 5, 24, 40 + seed));
      for (traffic::PredictionModel model : {traffic::PredictionModel::ConstantVelocity, traffic::PredictionModel::Safe}) {
      FlightSettings fs;
      fs.sensing.radius_cells = 3.0;
      fs.prediction.model = model;
      const int steps = fs.maxStepsFor(sc->world.grid());
      const auto deviation = traffic::DeviationSettings::fromLevel(1.0, 0.5);
      const traffic::Traffic traffic = traffic::simulateTraffic(sc->world, deviation, steps, seed);
      const auto calibration = std::make_shared<const traffic::Calibration>(
          traffic::calibrate(sc->world, deviation, fs.prediction, fs.sensing.conformance_tolerance_cells, steps, seed));
      const auto map = closedLoopMap(sc, policy.config().connectivity, traffic, fs.sensing.radius_cells, fs.prediction,
                                     calibration);
      Mission mission{sc->name, &sc->world, sc->start, sc->goal};
      mission.calibration = calibration.get();
      for (bool shield : {false, true}) {
        const std::string where = rl::toString(policy.config().env.observation.mode) + " seed " + std::to_string(seed) +
                                  (shield ? " shield " : " ") + traffic::toString(model);
        rl::RolloutOptions options;
        options.shield = shield;
        const rl::PolicyRollout r = policy.rollout(map, options);
        PolicyPilot pilot(policy, shield);
        const FlightResult f = fly(mission, traffic, pilot, fs, 1);
        EXPECT_EQ(r.cells, f.cells) << where;
        EXPECT_EQ(asFlightEnd(r.end), f.end) << where;
        EXPECT_EQ(r.shield_overrides, f.vetoes) << where;
        ++flights;
        mover_collisions += f.end == FlightEnd::MoverCollision ? 1 : 0;
        vetoes += f.vetoes;
      }
      }
    }
  }
  EXPECT_EQ(flights, 32);
  // Not vacuous: some flights hit a mover, and the shield vetoed somewhere.
  EXPECT_GT(mover_collisions, 0);
  EXPECT_GT(vetoes, 0);
}

// Every observation (and shield check) of a closed-loop episode up to step k is the same whatever
// the movers do after k; the observation after the change does differ.
TEST(ClosedLoopTraining, TheObservationNeverReadsTheMoversFuture) {
  const auto sc = std::make_shared<const core::Scenario>(test::proceduralScenario(12, 12, 4, 16, 21));
  rl::EnvSettings env;
  const rl::WindowSpec window(core::Connectivity::TwentySix, env.observation, env.hover);
  const int steps = env.maxStepsFor(sc->world.grid());
  const traffic::Traffic a =
      traffic::simulateTraffic(sc->world, traffic::DeviationSettings::fromLevel(1.0, 0.3), steps, 5);
  const traffic::Traffic other =
      traffic::simulateTraffic(sc->world, traffic::DeviationSettings::fromLevel(1.0, 0.3), steps, 6);
  int changes_seen = 0;
  for (rl::ObservationMode mode : {rl::ObservationMode::Full, rl::ObservationMode::Paper}) {
    env.observation.mode = mode;
    for (int cut : {0, 1, 3}) {
      traffic::Traffic b = a;
      for (std::size_t i = 0; i < b.movers.size(); ++i) {
        for (int k = cut + 1; k <= steps; ++k)
          b.movers[i].positions_m[static_cast<std::size_t>(k + 1)] = other.movers[i].at(k);
      }
      const auto observations = [&](const traffic::Traffic& t) {
        rl::GridEnv e(env, window);
        e.reset(closedLoopMap(sc, core::Connectivity::TwentySix, t, 3.0));
        std::vector<std::vector<float>> out;
        for (int k = 0; k <= cut + 1 && !e.done(); ++k) {
          std::vector<float> nodes(static_cast<std::size_t>(window.nodeCount()) * rl::kNodeFeatures);
          std::vector<float> valid(static_cast<std::size_t>(window.nodeCount()));
          std::vector<float> global(rl::kGlobalFeatures);
          std::vector<std::uint8_t> mask(static_cast<std::size_t>(window.actionCount()));
          e.observe({nodes.data(), valid.data(), global.data(), mask.data()});
          for (int act = 0; act < window.actionCount(); ++act) nodes.push_back(e.actionHitsMover(act) ? 1.0f : 0.0f);
          nodes.insert(nodes.end(), global.begin(), global.end());
          out.push_back(nodes);
          // Fly towards the goal along the first statically legal move that shortens the distance
          // (the same moves for both traffics, whatever the movers do), hovering when there is none.
          int act = window.actionCount() - 1;
          for (int c = 0; c + 1 < window.actionCount(); ++c) {
            const core::Move& m = window.actionMove(c);
            const Cell to{e.agent().x + m.dx, e.agent().y + m.dy, e.agent().z + m.dz};
            if (mask[static_cast<std::size_t>(c)] && e.map().field.at(to) < e.map().field.at(e.agent())) {
              act = c;
              break;
            }
          }
          e.step(act);
        }
        return out;
      };
      const auto oa = observations(a);
      const auto ob = observations(b);
      const std::size_t common = std::min({oa.size(), ob.size(), static_cast<std::size_t>(cut) + 1});
      ASSERT_GE(common, 1u);
      for (std::size_t k = 0; k < common; ++k) {
        EXPECT_EQ(oa[k], ob[k]) << rl::toString(mode) << " cut " << cut << " step " << k;
      }
      const auto after = static_cast<std::size_t>(cut) + 1;
      if (oa.size() > after && ob.size() > after && oa[after] != ob[after]) ++changes_seen;
    }
  }
  EXPECT_GE(changes_seen, 4);  // the change was real: the step after the cut sees it
}

// Closed-loop sources give each episode fresh seeded traffic (also on a fixed map), keep it in the
// checkpoint, and a closed-loop training run is deterministic and resumes onto the straight run.
TEST(ClosedLoopTraining, SeededTrafficPerEpisodeAndResumableTraining) {
  rl::EnvSettings env;
  rl::EpisodeSource fixed;
  fixed.builtin = "paper-3d";
  fixed.closed_loop.enabled = true;
  const rl::EpisodeMaps fixed_maps(fixed, env);
  const auto m0 = fixed_maps.map(1, rl::MapStream::Training, 0);
  const auto m0again = fixed_maps.map(1, rl::MapStream::Training, 0);
  const auto m1 = fixed_maps.map(1, rl::MapStream::Training, 1);
  ASSERT_TRUE(m0->closed_loop && m1->closed_loop);
  ASSERT_FALSE(m0->closed_loop->traffic.movers.empty());
  EXPECT_EQ(m0->world, m1->world);  // the same fixed map
  EXPECT_EQ(m0->closed_loop->traffic.movers[0].positions_m, m0again->closed_loop->traffic.movers[0].positions_m);
  bool differs = false;
  for (std::size_t i = 0; i < m0->closed_loop->traffic.movers.size(); ++i) {
    differs =
        differs || m0->closed_loop->traffic.movers[i].positions_m != m1->closed_loop->traffic.movers[i].positions_m;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(rl::EpisodeMaps(rl::EpisodeSource{}, env).map(1, rl::MapStream::Training, 0)->closed_loop, nullptr);

  rl::EpisodeSource src;
  src.kind = rl::EpisodeSource::Kind::Procedural;
  src.procedural.nx = 8;
  src.procedural.ny = 8;
  src.procedural.nz = 3;
  src.procedural.moving = 4;
  src.closed_loop.enabled = true;
  src.closed_loop.deviation = 0.7;
  src.closed_loop.noncooperative_share = 0.5;
  src.closed_loop.sensing_radius_cells = 2.5;
  const rl::EpisodeSource back = rl::EpisodeSource::fromJson(src.toJson());
  EXPECT_TRUE(back.closed_loop.enabled);
  EXPECT_EQ(back.closed_loop.deviation, 0.7);
  EXPECT_EQ(back.closed_loop.noncooperative_share, 0.5);
  EXPECT_EQ(back.closed_loop.sensing_radius_cells, 2.5);
  EXPECT_EQ(src.describe(),
            "procedural 8x8x3 density 0.2 moving 4, closed loop deviation 0.7 noncooperative 0.5 sensing 2.5");
  EXPECT_TRUE(src.toJson().contains("closed_loop"));
  rl::EpisodeSource open = src;
  open.closed_loop.enabled = false;
  EXPECT_FALSE(open.toJson().contains("closed_loop"));  // open-loop sources keep the earlier form
  EXPECT_FALSE(rl::EpisodeSource::fromJson(open.toJson()).closed_loop.enabled);
  nlohmann::json bad = src.toJson();
  bad["closed_loop"]["deviation"] = 1.5;
  EXPECT_THROW(rl::EpisodeSource::fromJson(bad), std::invalid_argument);
  rl::EpisodeSource bad_radius = src;
  bad_radius.closed_loop.sensing_radius_cells = 1.0;
  EXPECT_THROW(rl::EpisodeMaps(bad_radius, env), std::invalid_argument);

  rl::TrainerSettings s = rl::TrainerSettings::preset("gmaponet");
  s.seed = 3;
  rl::Trainer straight(s, src);
  straight.train(32);
  rl::Trainer again(s, src);
  again.train(32);
  ASSERT_EQ(straight.records().size(), 32u);
  EXPECT_EQ(straight.records().back().episode_return, again.records().back().episode_return);
  EXPECT_TRUE(straight.parameterBytes().size() == again.parameterBytes().size());
  for (std::size_t i = 0; i < straight.parameterBytes().size(); ++i) {
    EXPECT_EQ(straight.parameterBytes()[i].bytes, again.parameterBytes()[i].bytes) << straight.parameterBytes()[i].name;
  }
  test::TempDir tmp;
  rl::Trainer first(s, src);
  first.train(16);
  first.save(tmp.file("half.pt"));
  rl::Trainer resumed = rl::Trainer::resume(tmp.file("half.pt"));
  EXPECT_TRUE(resumed.source().closed_loop.enabled);
  EXPECT_EQ(resumed.source().closed_loop.deviation, 0.7);
  resumed.train(32);
  for (std::size_t i = 0; i < straight.parameterBytes().size(); ++i) {
    EXPECT_EQ(straight.parameterBytes()[i].bytes, resumed.parameterBytes()[i].bytes)
        << straight.parameterBytes()[i].name;
  }
  // The same settings in the open loop train on other episodes: the traffic is what changed.
  rl::Trainer open_run(s, open);
  open_run.train(32);
  bool open_differs = false;
  for (std::size_t i = 0; i < 32; ++i) {
    open_differs = open_differs || open_run.records()[i].episode_return != straight.records()[i].episode_return;
  }
  EXPECT_TRUE(open_differs);
}

}  // namespace
}  // namespace gmaponet::sim
