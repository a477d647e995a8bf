add_library(gmaponet_core
  builtin_scenarios.cpp
  coarse_grid.cpp
  continuous_collision.cpp
  data_root.cpp
  geometry.cpp
  grid_moves.cpp
  moving_obstacle.cpp
  objective.cpp
  output_files.cpp
  planner.cpp
  procedural.cpp
  resource_limits.cpp
  reachability.cpp
  scenario.cpp
  stop_request.cpp
  trajectory.cpp
  uav.cpp
  separation.cpp
  validator.cpp
  voxel_grid.cpp
  world.cpp
  export/flight_formats.cpp
  export/flight_track.cpp
  export/geo_frame.cpp
  io/input_file.cpp
  io/json_reader.cpp
  io/movingai.cpp
  io/octomap_io.cpp
  io/option_values.cpp
  io/path_io.cpp
  io/scenario_json.cpp
)
add_library(gmaponet::core ALIAS gmaponet_core)
target_include_directories(gmaponet_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gmaponet_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE gmaponet::dep::octomap gmaponet::dep::geographiclib)
target_compile_features(gmaponet_core PUBLIC cxx_std_17)
set_target_properties(gmaponet_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
gmaponet_warnings(gmaponet_core)

# Where the program finds its shipped data (core/data_root.hpp): the installed folder relative to the
# installed executable (the install layout of the top-level CMakeLists.txt), then this source tree.
if(IS_ABSOLUTE "${GMAPONET_INSTALL_DATA_DIR}")
  set(_gmaponet_data_from_bin "${GMAPONET_INSTALL_DATA_DIR}")
else()
  file(RELATIVE_PATH _gmaponet_data_from_bin "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${GMAPONET_INSTALL_DATA_DIR}")
endif()
set_source_files_properties(data_root.cpp PROPERTIES COMPILE_DEFINITIONS
  "GMAPONET_INSTALL_DATA_FROM_BIN=\"${_gmaponet_data_from_bin}\";GMAPONET_SOURCE_TREE=\"${PROJECT_SOURCE_DIR}\"")

# The code version (git commit) recorded in sweep fingerprints: regenerated at every build, rewritten
# only when it changes (cmake/GmaponetBuildInfo.cmake).
set(GMAPONET_BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(gmaponet_build_info_file
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${GMAPONET_BUILD_INFO_CPP}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/GmaponetBuildInfo.cmake
  BYPRODUCTS ${GMAPONET_BUILD_INFO_CPP}
  COMMENT "Code version for sweep fingerprints")
add_library(gmaponet_build_info STATIC ${GMAPONET_BUILD_INFO_CPP})
add_library(gmaponet::build_info ALIAS gmaponet_build_info)
add_dependencies(gmaponet_build_info gmaponet_build_info_file)
target_include_directories(gmaponet_build_info PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(gmaponet_build_info PROPERTIES POSITION_INDEPENDENT_CODE ON)
