# Closed-loop flight under uncertainty.
# gmaponet_traffic: what the movers really do and what the UAV knows of them -- stochastic traffic,
# sensing, the one constant-velocity prediction model. It depends on core only, so that rl/ can train
# in the same closed loop the simulator flies (rl::EpisodeSource::closed_loop).
add_library(gmaponet_traffic
  prediction.cpp
  sensing.cpp
  traffic.cpp
)
add_library(gmaponet::traffic ALIAS gmaponet_traffic)
target_link_libraries(gmaponet_traffic PUBLIC gmaponet::core)
gmaponet_warnings(gmaponet_traffic)

# gmaponet_sim: the planners in the loop, the flight itself, the hindsight optimum and the campaign
# over families.
add_library(gmaponet_sim
  campaign.cpp
  flight.cpp
  hindsight.cpp
  pilots.cpp
  policy_pilot.cpp
)
add_library(gmaponet::sim ALIAS gmaponet_sim)
target_link_libraries(gmaponet_sim PUBLIC gmaponet::traffic gmaponet::core gmaponet::baselines gmaponet::rl
                                          nlohmann_json::nlohmann_json)
gmaponet_warnings(gmaponet_sim)
