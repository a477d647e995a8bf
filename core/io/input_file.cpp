#include "core/io/input_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.hpp"
#include "core/resource_limits.hpp"

namespace gmaponet::core::io {

std::string readInputFile(const std::string& path, std::uint64_t bytes_per_byte) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "is a folder, not a file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) {
    const std::string problem = memoryLimitProblem(static_cast<double>(size) * static_cast<double>(bytes_per_byte),
                                                   "reading this " + formatBytes(static_cast<double>(size)) + " file");
    if (!problem.empty()) throw InputError(path, "", problem);
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "read error");
  return buffer.str();
}

}  // namespace gmaponet::core::io
