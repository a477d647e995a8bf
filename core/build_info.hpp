#pragma once
/// @file The version of the code a binary was built from, for records that must not be mixed across
/// versions (sweep fingerprints, sweep/sweep.hpp).

namespace gmaponet::core {

/// "0.1.0+g<12-digit commit>" with "-dirty" when the tree had uncommitted changes at build time,
/// "0.1.0+unknown" outside a git checkout. Regenerated at every build (cmake/GmaponetBuildInfo.cmake).
const char* codeVersion();

}  // namespace gmaponet::core
