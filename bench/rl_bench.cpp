// G-MAPONet speed: training throughput (environment steps per second, rollouts + updates) and
// per-decision inference latency (one greedy forward pass, batch 1, as the planner runs it) for
// each encoder and each RL baseline on paper-3d and on 32x32x8 procedural maps with moving obstacles.
//
//   cmake --build build --target bench_rl && build/bench/bench_rl

#include <benchmark/benchmark.h>

#include <string>

#include "rl/episode_source.hpp"
#include "rl/policy.hpp"
#include "rl/trainer.hpp"

namespace {

using namespace gmaponet;

rl::EpisodeSource source(bool procedural) {
  rl::EpisodeSource s;
  if (!procedural) {
    s.kind = rl::EpisodeSource::Kind::Builtin;
    s.builtin = "paper-3d";
    return s;
  }
  s.kind = rl::EpisodeSource::Kind::Procedural;
  s.procedural.nx = 32;
  s.procedural.ny = 32;
  s.procedural.nz = 8;
  s.procedural.density = 0.2;
  s.procedural.moving = 8;
  return s;
}

// Every encoder of the paper's Experiments 1-2 (GRPO with it), then the RL baselines of Experiment 4.
const char* kAlgos[] = {"grpo",     "gat_grpo", "mha_grpo", "gmaponet", "self_grpo", "inter_grpo",
                        "pos_grpo", "ppo",      "trpo",     "a3c",      "dqn"};
constexpr int kAlgoCount = static_cast<int>(sizeof(kAlgos) / sizeof(kAlgos[0]));

// Arguments: algorithm index, procedural (0/1).
void BM_TrainThroughput(benchmark::State& state) {
  const rl::TrainerSettings s = rl::TrainerSettings::preset(kAlgos[state.range(0)]);
  const bool procedural = state.range(1) != 0;
  const int episodes = procedural ? 48 : 96;
  double steps = 0.0;
  double seconds = 0.0;
  for (auto _ : state) {
    rl::Trainer trainer(s, source(procedural));
    trainer.train(episodes);
    steps += static_cast<double>(trainer.envSteps());
    seconds += trainer.wallSeconds();
  }
  state.counters["env_steps_per_s"] = steps / seconds;
  state.SetLabel(s.algorithmName() + (procedural ? " procedural-32x32x8" : " paper-3d"));
}

void BM_DecisionLatency(benchmark::State& state) {
  const rl::TrainerSettings s = rl::TrainerSettings::preset(kAlgos[state.range(0)]);
  const bool procedural = state.range(1) != 0;
  const rl::Trainer trainer(s, source(procedural));  // untrained weights: same cost per decision
  const rl::Policy policy = trainer.policy();
  double decisions = 0.0;
  double ms = 0.0;
  std::uint64_t k = 0;
  for (auto _ : state) {
    const rl::PolicyRollout r = policy.rollout(trainer.maps().map(1, rl::MapStream::Evaluation, k++ % 8));
    decisions += r.steps;
    ms += r.decision_ms;
  }
  state.counters["decision_us"] = 1000.0 * ms / decisions;
  state.counters["decisions"] = decisions;
  state.SetLabel(s.algorithmName() + (procedural ? " procedural-32x32x8" : " paper-3d"));
}

void args(benchmark::internal::Benchmark* b) {
  for (int a = 0; a < kAlgoCount; ++a)
    for (int p = 0; p < 2; ++p) b->Args({a, p});
}

}  // namespace

BENCHMARK(BM_TrainThroughput)->Apply(args)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_DecisionLatency)->Apply(args)->Iterations(20)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
