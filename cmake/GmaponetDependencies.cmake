# Every third-party dependency, found once and exposed as an imported target so that folders link
# targets, never raw variables. All packages come from Debian 12 (installed by scripts/setup.sh).

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# GeographicLib ships only a find-module; use the library directly.
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
find_library(GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib REQUIRED)
add_library(gmaponet_dep_geographiclib INTERFACE IMPORTED GLOBAL)
target_include_directories(gmaponet_dep_geographiclib SYSTEM INTERFACE ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(gmaponet_dep_geographiclib INTERFACE ${GEOGRAPHICLIB_LIBRARY})
add_library(gmaponet::dep::geographiclib ALIAS gmaponet_dep_geographiclib)

find_package(octomap REQUIRED)
add_library(gmaponet_dep_octomap INTERFACE IMPORTED GLOBAL)
target_include_directories(gmaponet_dep_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(gmaponet_dep_octomap INTERFACE ${OCTOMAP_LIBRARIES})
add_library(gmaponet::dep::octomap ALIAS gmaponet_dep_octomap)

if(NOT GMAPONET_PARSERS_ONLY)
# OMPL 1.5.2 exports variables, no target. Boost serialization/filesystem/system are needed at link time.
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
add_library(gmaponet_dep_ompl INTERFACE IMPORTED GLOBAL)
target_include_directories(gmaponet_dep_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(gmaponet_dep_ompl INTERFACE ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem
                      Boost::system)
add_library(gmaponet::dep::ompl ALIAS gmaponet_dep_ompl)

# Ipopt 3.11.9: flags from pkg-config (it adds -DHAVE_CSTDDEF, without which the headers do not compile).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET GLOBAL ipopt)
add_library(gmaponet::dep::ipopt ALIAS PkgConfig::IPOPT)

find_package(NLopt REQUIRED)

find_package(dynamicEDT3D REQUIRED)
add_library(gmaponet_dep_dynamicedt3d INTERFACE IMPORTED GLOBAL)
target_include_directories(gmaponet_dep_dynamicedt3d SYSTEM INTERFACE ${DYNAMICEDT3D_INCLUDE_DIRS})
target_link_libraries(gmaponet_dep_dynamicedt3d INTERFACE ${DYNAMICEDT3D_LIBRARIES} gmaponet::dep::octomap)
add_library(gmaponet::dep::dynamicedt3d ALIAS gmaponet_dep_dynamicedt3d)

# LibTorch 1.13.1 (CPU). Its config appends to CMAKE_CXX_FLAGS; we keep only the imported target.
set(_gmaponet_saved_cxx_flags "${CMAKE_CXX_FLAGS}")
find_package(Torch REQUIRED)
set(CMAKE_CXX_FLAGS "${_gmaponet_saved_cxx_flags}")
endif()  # NOT GMAPONET_PARSERS_ONLY

if(GMAPONET_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GMAPONET_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
