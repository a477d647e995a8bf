cmake_minimum_required(VERSION 3.18)
project(gmaponet VERSION 0.1.0 DESCRIPTION "Learned + optimised path planning for logistics UAVs" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GMAPONET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GMAPONET_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
# Hostile-input builds (fuzz/README.md): only the parsers' libraries (core, logistics), their tests and
# the fuzz replays, so that no planner, solver or LibTorch dependency is needed.
option(GMAPONET_PARSERS_ONLY "Build only core, logistics, their tests and the fuzz replays" OFF)
# The Python module (python/, docs/python.md): needs pybind11 and a Python with its development
# headers. Debian's interpreter is preferred, the one python3-pybind11, python3-numpy and
# python3-pytest are installed for (scripts/setup.sh). On by default when pybind11 is found. It
# makes every library position-independent (below): a tree built without it rebuilds in full, and
# the planners run as fast as without it (docs/results/python.md measures the two builds).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module and the Python tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
set(GMAPONET_PYTHON_DEFAULT OFF)
if(pybind11_FOUND)
  set(GMAPONET_PYTHON_DEFAULT ON)
endif()
option(GMAPONET_BUILD_PYTHON "Build the Python module gmaponet (pybind11; default: on when pybind11 is found)"
       ${GMAPONET_PYTHON_DEFAULT})
option(GMAPONET_SANITIZE "Instrument our targets with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GMAPONET_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang; implies the two above)" OFF)
if(GMAPONET_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GMAPONET_BUILD_FUZZERS needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  set(GMAPONET_PARSERS_ONLY ON)
  set(GMAPONET_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(GMAPONET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GMAPONET_PARSERS_ONLY)
  set(GMAPONET_BUILD_BENCHMARKS OFF)
  set(GMAPONET_BUILD_PYTHON OFF)
endif()
if(GMAPONET_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "GMAPONET_BUILD_PYTHON needs pybind11 and Python 3 headers (Debian: python3-pybind11, python3-dev)")
endif()
if(GMAPONET_BUILD_PYTHON)
  # The module is a shared object linking the static libraries: they must be position-independent
  # (code built as executables are, the compiler's default PIE, refers to the C and C++ libraries'
  # data and to thread-local storage in ways a shared object cannot).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
# Install layout: <prefix>/bin/gmaponet and its shipped data under <prefix>/share/gmaponet
# (cmake/GmaponetInstall.cmake; the program finds the data from its own location, core/data_root.hpp).
include(GNUInstallDirs)
set(GMAPONET_INSTALL_DATA_DIR "${CMAKE_INSTALL_DATADIR}/gmaponet")
include(GmaponetDependencies)
include(GmaponetWarnings)

# Benchmark data (Moving AI, OctoMap, CVRPLIB; copied unchanged from its public sources, provenance in
# data/README.md); tests and benchmarks read it from here.
set(GMAPONET_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "External benchmark data folder")

# Folders are layers, lowest first (docs/layers.txt declares which folder may include which; the
# Layers test checks every #include against it).
add_subdirectory(core)
add_subdirectory(logistics)
if(NOT GMAPONET_PARSERS_ONLY)
  add_subdirectory(traffic)
  add_subdirectory(baselines)
  add_subdirectory(opt)
  add_subdirectory(rl)
  add_subdirectory(sim)
  add_subdirectory(sweep)
  add_subdirectory(pipeline)
  add_subdirectory(study)
  add_subdirectory(delivery)
  add_subdirectory(cli)
  if(GMAPONET_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
endif()

if(NOT GMAPONET_PARSERS_ONLY)
  include(GmaponetInstall)
endif()

if(GMAPONET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(GMAPONET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
