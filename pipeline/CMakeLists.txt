# The shared pipeline: planners by name (the one registry), the leg (plan -> time -> smooth ->
# validate -> export), the benchmark of planners over problems and its units, and the training and
# evaluation runners of learned policies.
add_library(gmaponet_pipeline
  bench.cpp
  bench_report.cpp
  bench_sweep.cpp
  evaluate.cpp
  leg.cpp
  planner_factory.cpp
  training.cpp
)
add_library(gmaponet::pipeline ALIAS gmaponet_pipeline)
target_link_libraries(gmaponet_pipeline PUBLIC gmaponet::core gmaponet::baselines gmaponet::opt gmaponet::rl gmaponet::sim
                                               gmaponet::sweep)
gmaponet_warnings(gmaponet_pipeline)
