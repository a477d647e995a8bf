# Closed-loop flight under uncertainty: stochastic traffic, sensing, the one prediction model, the
# planners in the loop, the flight itself, the hindsight optimum and the campaign over families.
add_library(gmaponet_sim
  campaign.cpp
  flight.cpp
  hindsight.cpp
  pilots.cpp
  policy_pilot.cpp
  prediction.cpp
  sensing.cpp
  traffic.cpp
)
add_library(gmaponet::sim ALIAS gmaponet_sim)
target_link_libraries(gmaponet_sim PUBLIC gmaponet::core gmaponet::baselines gmaponet::rl nlohmann_json::nlohmann_json)
gmaponet_warnings(gmaponet_sim)
