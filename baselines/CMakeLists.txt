add_library(gmaponet_baselines
  apf.cpp
  astar.cpp
  ompl_benchmark_log.cpp
  ompl_planner.cpp
  timed_path.cpp
)
add_library(gmaponet::baselines ALIAS gmaponet_baselines)
target_link_libraries(gmaponet_baselines PUBLIC gmaponet::core PRIVATE gmaponet::dep::ompl)
gmaponet_warnings(gmaponet_baselines)
