# The paper's published numbers, compiled in from data/paper/ (re-configured when the file changes).
set(GMAPONET_PAPER_REFERENCE ${PROJECT_SOURCE_DIR}/data/paper/g-maponet-2025.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GMAPONET_PAPER_REFERENCE})
file(READ ${GMAPONET_PAPER_REFERENCE} GMAPONET_PAPER_JSON)
configure_file(paper_reference_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/paper_reference_data.cpp @ONLY)

add_library(gmaponet_experiments
  bench.cpp
  bench_sweep.cpp
  leg.cpp
  delivery.cpp
  evaluate.cpp
  training.cpp
  paper_reference.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/paper_reference_data.cpp
  planner_factory.cpp
  study.cpp
  study_report.cpp
  study_runner.cpp
  study_stats.cpp
  routing.cpp
  sweep.cpp
)
add_library(gmaponet::experiments ALIAS gmaponet_experiments)
target_link_libraries(gmaponet_experiments PUBLIC gmaponet::core gmaponet::baselines gmaponet::logistics gmaponet::rl gmaponet::opt
  PRIVATE gmaponet::build_info)
gmaponet_warnings(gmaponet_experiments)
