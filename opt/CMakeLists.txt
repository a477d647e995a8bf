add_library(gmaponet_opt
  corridor.cpp
  ipopt_smoother.cpp
  mover_motion.cpp
  nlopt_smoother.cpp
  smoother.cpp
  trajectory_nlp.cpp
)
add_library(gmaponet::opt ALIAS gmaponet_opt)
target_link_libraries(gmaponet_opt
  PUBLIC gmaponet::core
  PRIVATE gmaponet::dep::ipopt NLopt::nlopt)
gmaponet_warnings(gmaponet_opt)
