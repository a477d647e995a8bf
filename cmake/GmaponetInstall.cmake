# `cmake --install BUILD --prefix P` and `cpack -G DEB` (docs/install.md).
#
#   P/bin/gmaponet
#   P/share/gmaponet/models/gmaponet-3d/   the shipped policy: the default of every --policy
#
# That is all the program reads without being told a path. The built-in scenarios (paper-2d,
# paper-3d, paper-flight, paper-flight-coarse) and the paper's published numbers (data/paper/) are
# compiled into the binary, and the benchmark sets of data/ (Moving AI, OctoMap, CVRPLIB, Solomon)
# are read only from paths given on the command line (--scen, --map, --cvrp, --vrptw, ...), so they
# stay in the source tree and are not installed.

# Installing and packaging copy what is built and never build: `make install` and cpack's preinstall
# step do not depend on `all`, so the Package test's cpack cannot relink the program while other
# tests run it. Build first (scripts/setup.sh, cmake --build).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

install(TARGETS gmaponet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/gmaponet-3d DESTINATION ${GMAPONET_INSTALL_DATA_DIR}/models)

# The .deb: package gmaponet, version of project(), files under /usr, runtime dependencies from
# dpkg-shlibdeps (dpkg-dev, a dependency of build-essential in scripts/setup.sh).
set(CPACK_PACKAGE_NAME gmaponet)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "gmaponet maintainers <gmaponet@invalid>" CACHE STRING "Maintainer field of the .deb")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # gmaponet_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Debian's libtorch calls whichever libblas.so.3 is selected; OpenBLAS makes it ~15x faster than the
# reference BLAS the plain dependency would bring (scripts/setup.sh).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS libopenblas0-openmp)
if(GMAPONET_BUILD_PYTHON)
  # The Python module (under lib/python3.X/dist-packages) imports NumPy; the program does not need it.
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libopenblas0-openmp, python3, python3-numpy")
endif()
set(CPACK_PACKAGE_DESCRIPTION
    "A learned planner (G-MAPONet: a GRPO-trained policy with graph and multi-head attention) with A*, APF and \
OMPL baselines, trajectory optimisation (Ipopt, NLopt), delivery routing and closed-loop flights among moving \
traffic. Ships the trained policy.")
include(CPack)
