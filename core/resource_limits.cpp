#include "core/resource_limits.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "core/error.hpp"

namespace gmaponet::core {

namespace {

// A positive integer from the environment, or `fallback`.
std::uint64_t fromEnvironment(const char* name, std::uint64_t fallback, std::uint64_t scale) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v == 0 || v > UINT64_MAX / scale) return fallback;
  return static_cast<std::uint64_t>(v) * scale;
}

std::mutex& limitsMutex() {
  static std::mutex m;
  return m;
}

ResourceLimits& limitsStorage() {
  static ResourceLimits limits = [] {
    ResourceLimits l;
    l.max_grid_cells = fromEnvironment("GMAPONET_MAX_GRID_CELLS", l.max_grid_cells, 1);
    l.max_memory_bytes = fromEnvironment("GMAPONET_MAX_MEMORY_MB", l.max_memory_bytes, std::uint64_t{1} << 20);
    return l;
  }();
  return limits;
}

std::string formatCount(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, v < 1e6 ? "%.0f" : "%.3g", v);
  return buf;
}

}  // namespace

ResourceLimits resourceLimits() {
  const std::lock_guard<std::mutex> lock(limitsMutex());
  return limitsStorage();
}

void setResourceLimits(const ResourceLimits& limits) {
  const std::lock_guard<std::mutex> lock(limitsMutex());
  limitsStorage() = limits;
}

std::string formatBytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

std::string memoryLimitProblem(double bytes, const std::string& what) {
  const ResourceLimits l = resourceLimits();
  if (bytes <= static_cast<double>(l.max_memory_bytes)) return {};
  return what + " needs about " + formatBytes(bytes) + ", above the memory limit of " +
         formatBytes(static_cast<double>(l.max_memory_bytes)) + " (set GMAPONET_MAX_MEMORY_MB to raise it)";
}

std::string gridLimitProblem(std::int64_t nx, std::int64_t ny, std::int64_t nz, bool with_terrain) {
  if (nx <= 0 || ny <= 0 || nz <= 0) return {};
  const ResourceLimits l = resourceLimits();
  // Doubles: the product of three int64 values may overflow any integer type.
  const double cells = static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz);
  const double bytes =
      cells * kGridBytesPerCell +
      (with_terrain ? static_cast<double>(nx) * static_cast<double>(ny) * kTerrainBytesPerColumn : 0.0);
  const std::string grid = "a " + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz) + " grid (" +
                           formatCount(cells) + " cells, " + formatBytes(bytes) + " to load)";
  if (cells > static_cast<double>(l.max_grid_cells)) {
    return grid + " is above the limit of " + std::to_string(l.max_grid_cells) +
           " cells (set GMAPONET_MAX_GRID_CELLS to raise it)";
  }
  return memoryLimitProblem(bytes, grid);
}

void checkGridLimits(std::int64_t nx, std::int64_t ny, std::int64_t nz, const std::string& source,
                     const std::string& field, bool with_terrain) {
  const std::string problem = gridLimitProblem(nx, ny, nz, with_terrain);
  if (!problem.empty()) throw InputError(source, field, problem);
}

}  // namespace gmaponet::core
