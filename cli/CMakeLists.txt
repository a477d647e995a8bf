add_executable(gmaponet
  main.cpp
  cmd_bench.cpp
  cmd_eval.cpp
  cmd_experiment.cpp
  cmd_export.cpp
  cmd_plan.cpp
  cmd_route.cpp
  cmd_solve.cpp
  cmd_train.cpp
  flight_output.cpp
  planner_options.cpp
  progress.cpp
  rl_env_options.cpp
  scenario_source.cpp
)
target_link_libraries(gmaponet PRIVATE gmaponet::experiments CLI11::CLI11)
gmaponet_warnings(gmaponet)
