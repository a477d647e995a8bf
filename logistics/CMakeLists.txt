add_library(gmaponet_logistics
  crossover.cpp
  cvrplib.cpp
  delivery.cpp
  hgs.cpp
  local_search.cpp
  local_search_moves.cpp
  local_search_swap_star.cpp
  mtvrptwr.cpp
  multi_trip.cpp
  route_segment.cpp
  router.cpp
  solomon.cpp
  split.cpp
  text_input.cpp
  vrp.cpp
)
add_library(gmaponet::logistics ALIAS gmaponet_logistics)
target_link_libraries(gmaponet_logistics PUBLIC gmaponet::core)
gmaponet_warnings(gmaponet_logistics)
