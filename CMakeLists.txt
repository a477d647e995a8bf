cmake_minimum_required(VERSION 3.18)
project(gmaponet VERSION 0.1.0 DESCRIPTION "Learned + optimised path planning for logistics UAVs" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GMAPONET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GMAPONET_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GmaponetDependencies)
include(GmaponetWarnings)

# Benchmark data (Moving AI, OctoMap, CVRPLIB; copied from ../shared/data with its provenance in
# data/README.md); tests and benchmarks read it from here.
set(GMAPONET_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "External benchmark data folder")

add_subdirectory(core)
add_subdirectory(baselines)
add_subdirectory(opt)
add_subdirectory(rl)
add_subdirectory(logistics)
add_subdirectory(experiments)
add_subdirectory(cli)

if(GMAPONET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(GMAPONET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
