# Fuzz targets, one per parser (see fuzz/README.md).
#
# Every target is built twice:
#  - <name>_replay (always, any compiler): the target with a small main() that feeds it files, so that
#    CTest replays the seed corpus and the regression corpus in the normal build;
#  - <name> (only with -DGMAPONET_BUILD_FUZZERS=ON and clang): the libFuzzer binary with ASan + UBSan.

set(GMAPONET_FUZZ_TARGETS
  movingai_map movingai_scen movingai_3dmap movingai_3dscen octomap_bt
  scenario_json delivery_json trajectory_json cvrplib_vrp cvrplib_sol solomon cli_options)

function(gmaponet_fuzz_libs name out)
  if(name MATCHES "^(delivery_json|cvrplib_vrp|cvrplib_sol|solomon)$")
    set(${out} gmaponet::logistics PARENT_SCOPE)
  else()
    set(${out} gmaponet::core PARENT_SCOPE)
  endif()
endfunction()

# Real files of data/ each target also replays in CTest (patterns relative to GMAPONET_DATA_DIR).
set(GMAPONET_FUZZ_DATA_movingai_map "movingai/2d/*.map")
set(GMAPONET_FUZZ_DATA_movingai_scen "movingai/2d/*.scen")
set(GMAPONET_FUZZ_DATA_movingai_3dmap "movingai/3d/*.3dmap")
set(GMAPONET_FUZZ_DATA_movingai_3dscen "movingai/3d/*.3dscen")
set(GMAPONET_FUZZ_DATA_cvrplib_vrp "vrp/cvrp/*.vrp")
set(GMAPONET_FUZZ_DATA_cvrplib_sol "vrp/cvrp/*.sol")
set(GMAPONET_FUZZ_DATA_solomon "vrp/solomon/*.txt")

foreach(name IN LISTS GMAPONET_FUZZ_TARGETS)
  gmaponet_fuzz_libs(${name} libs)
  add_executable(${name}_replay ${name}_fuzzer.cpp limits.cpp replay_main.cpp)
  target_link_libraries(${name}_replay PRIVATE ${libs})
  target_include_directories(${name}_replay PRIVATE ${PROJECT_SOURCE_DIR})
  gmaponet_warnings(${name}_replay)
  if(GMAPONET_BUILD_TESTS)
    # The seed corpus (real files and hand-written edge cases) and the regression corpus (one
    # reproducer per fixed finding).
    set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    if(DEFINED GMAPONET_FUZZ_DATA_${name})
      file(GLOB data_files "${GMAPONET_DATA_DIR}/${GMAPONET_FUZZ_DATA_${name}}")
      list(APPEND dirs ${data_files})
    endif()
    add_test(NAME FuzzReplay.${name} COMMAND ${name}_replay ${dirs})
    set_tests_properties(FuzzReplay.${name} PROPERTIES TIMEOUT 300 LABELS "fuzz_replay;parsers")
  endif()
  if(GMAPONET_BUILD_FUZZERS)
    add_executable(${name}_fuzzer ${name}_fuzzer.cpp limits.cpp)
    target_link_libraries(${name}_fuzzer PRIVATE ${libs})
    target_include_directories(${name}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    gmaponet_warnings(${name}_fuzzer)
  endif()
endforeach()

# Writes fuzz/corpus/ (not built by default; see the comment at the top of make_seeds.cpp).
add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE gmaponet::logistics)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
gmaponet_warnings(fuzz_make_seeds)
