# The paper study: presets of Tables 1-3 and Figures 9-10, the runs over seeds, their statistics,
# the paper's published numbers and claims, and the report.
# The paper's published numbers, compiled in from data/paper/ (re-configured when the file changes).
set(GMAPONET_PAPER_REFERENCE ${PROJECT_SOURCE_DIR}/data/paper/g-maponet-2025.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GMAPONET_PAPER_REFERENCE})
file(READ ${GMAPONET_PAPER_REFERENCE} GMAPONET_PAPER_JSON)
configure_file(paper_reference_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/paper_reference_data.cpp @ONLY)

add_library(gmaponet_study
  paper_reference.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/paper_reference_data.cpp
  study.cpp
  claims_report.cpp
  episode_diagnostic.cpp
  study_report.cpp
  study_runner.cpp
  study_stats.cpp
)
add_library(gmaponet::study ALIAS gmaponet_study)
target_link_libraries(gmaponet_study PUBLIC gmaponet::pipeline gmaponet::sweep gmaponet::rl gmaponet::baselines
                                            gmaponet::core)
gmaponet_warnings(gmaponet_study)
