#pragma once
/// @file Values of command-line options that carry structure: cells "x,y[,z]" and grid sizes
/// "WxH[xD]". In core so that the fuzz targets and the tests reach them without the executable.

#include <array>
#include <string>

#include "core/geometry.hpp"

namespace gmaponet::core::io {

/// Parses "x,y" or "x,y,z" (decimal integers, nothing else) into a cell; throws InputError
/// ("command line", option, ...) quoting at most a short excerpt of the text.
Cell parseCellOption(const std::string& text, const std::string& option);

/// Parses "WxH" or "WxHxD" into {nx, ny, nz} (nz = 1 for WxH); throws InputError like parseCellOption.
/// Only the syntax is judged here; the sizes are judged by whoever builds the grid.
std::array<int, 3> parseGridSizeOption(const std::string& text, const std::string& option);

}  // namespace gmaponet::core::io
