add_library(gmaponet_baselines
  astar.cpp
)
add_library(gmaponet::baselines ALIAS gmaponet_baselines)
target_link_libraries(gmaponet_baselines PUBLIC gmaponet::core)
gmaponet_warnings(gmaponet_baselines)
