# G-MAPONet: environment, observation, encoders (MLP, GAT, MHA, GAT+MHA, Self, Inter, Pos), GRPO and
# the PPO, TRPO, A3C and DQN baselines, trainer, checkpoints
# and the trained policy as a core::Planner. Torch types stay inside this folder.
add_library(gmaponet_rl
  environment.cpp
  episode_source.cpp
  geodesic.cpp
  metrics.cpp
  networks.cpp
  observation.cpp
  policy.cpp
  policy_config.cpp
  policy_planner.cpp
  replay_buffer.cpp
  trainer.cpp
)
add_library(gmaponet::rl ALIAS gmaponet_rl)
target_link_libraries(gmaponet_rl PUBLIC gmaponet::core PRIVATE torch)
gmaponet_warnings(gmaponet_rl)
