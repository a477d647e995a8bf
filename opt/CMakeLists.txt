add_library(gmaponet_opt
  augmented_lagrangian.cpp
  corridor.cpp
  ipopt_smoother.cpp
  mover_motion.cpp
  nlopt_smoother.cpp
  nlp_builder.cpp
  nlp_term.cpp
  smoother.cpp
  smoothing_run.cpp
  terms/accel.cpp
  terms/energy.cpp
  terms/length_cap.cpp
  terms/mover_clearance.cpp
  terms/segment_time.cpp
  terms/smoothness.cpp
  terms/time_link.cpp
  terms/turn.cpp
  trajectory_nlp.cpp
  trajectory_nlp_build.cpp
  variable_layout.cpp
  warm_start.cpp
)
add_library(gmaponet::opt ALIAS gmaponet_opt)
target_link_libraries(gmaponet_opt
  PUBLIC gmaponet::core
  PRIVATE gmaponet::dep::ipopt NLopt::nlopt)
gmaponet_warnings(gmaponet_opt)
