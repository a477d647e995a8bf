# G-MAPONet: environment, observation, encoders (MLP, GAT, MHA, GAT+MHA), GRPO, trainer, checkpoints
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
  trainer.cpp
)
add_library(gmaponet::rl ALIAS gmaponet_rl)
target_link_libraries(gmaponet_rl PUBLIC gmaponet::core PRIVATE torch)
gmaponet_warnings(gmaponet_rl)
