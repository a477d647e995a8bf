#pragma once
/// @file Reading an input file whole, after checking its size against the memory limit.

#include <cstdint>
#include <string>

namespace gmaponet::core::io {

/// The bytes of `path`. Throws InputError naming the file when it cannot be opened or read, or when
/// `bytes_per_byte` × its size (what parsing it will cost) is above the memory limit
/// (core/resource_limits.hpp).
std::string readInputFile(const std::string& path, std::uint64_t bytes_per_byte = 1);

}  // namespace gmaponet::core::io
