# What the movers really do and what the UAV knows of them: seeded stochastic traffic, sensing
# (broadcasts, sensing radius), prediction, independent seeds. Depends on core only, so that rl/
# trains in the same closed loop the simulator flies (rl::EpisodeSource::closed_loop).
add_library(gmaponet_traffic
  intent.cpp
  prediction.cpp
  calibration.cpp
  risk.cpp
  sensing.cpp
  traffic.cpp
)
add_library(gmaponet::traffic ALIAS gmaponet_traffic)
target_link_libraries(gmaponet_traffic PUBLIC gmaponet::core)
gmaponet_warnings(gmaponet_traffic)
