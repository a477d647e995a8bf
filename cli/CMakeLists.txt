add_executable(gmaponet
  main.cpp
  cmd_bench.cpp
  cmd_eval.cpp
  cmd_experiment.cpp
  cmd_merge.cpp
  cmd_export.cpp
  cmd_fly.cpp
  cmd_plan.cpp
  cmd_route.cpp
  cmd_solve.cpp
  cmd_train.cpp
  flight_output.cpp
  help_markdown.cpp
  planner_options.cpp
  progress.cpp
  rl_env_options.cpp
  scenario_source.cpp
  seed_options.cpp
)
target_link_libraries(gmaponet PRIVATE gmaponet::pipeline gmaponet::study gmaponet::delivery gmaponet::sim CLI11::CLI11)
gmaponet_warnings(gmaponet)
target_compile_definitions(gmaponet PRIVATE GMAPONET_VERSION="${PROJECT_VERSION}")
