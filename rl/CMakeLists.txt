# G-MAPONet: environment, observation, encoders (MLP, GAT, MHA, GAT+MHA, Self, Inter, Pos), the rollout
# collector, return and advantage estimators, one class per training method in algorithms/ (GRPO,
# group GRPO, PPO, TRPO, A3C, DQN), the trainer, checkpoints and the trained policy as a
# core::Planner. Torch types stay inside this folder.
add_library(gmaponet_rl
  adam_state.cpp
  advantages.cpp
  algorithms/a3c.cpp
  algorithms/actor_critic.cpp
  algorithms/algorithm.cpp
  algorithms/dqn.cpp
  algorithms/group_grpo.cpp
  algorithms/grpo.cpp
  algorithms/ppo.cpp
  algorithms/registry.cpp
  algorithms/trpo.cpp
  clipped_update.cpp
  environment.cpp
  episode_source.cpp
  geodesic.cpp
  metrics.cpp
  networks.cpp
  observation.cpp
  policy.cpp
  policy_config.cpp
  policy_planner.cpp
  policy_step.cpp
  replay_buffer.cpp
  rollout.cpp
  trainer.cpp
  value_function.cpp
)
add_library(gmaponet::rl ALIAS gmaponet_rl)
target_link_libraries(gmaponet_rl PUBLIC gmaponet::core gmaponet::traffic PRIVATE torch)
gmaponet_warnings(gmaponet_rl)
