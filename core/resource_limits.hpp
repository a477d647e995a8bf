#pragma once
/// @file Resource limits checked before anything is allocated for an input: grid cells and memory.
///
/// Every path that builds a grid from outside data (Moving AI maps, OctoMap files, scenario and
/// delivery JSON, --procedural and --size) and every file reader asks here first, so that a header
/// declaring an enormous grid fails with exit 2 and a message that states the limit and how to raise
/// it, instead of allocating. The limits come from the environment when first used:
///   GMAPONET_MAX_GRID_CELLS  largest grid, cells (default 2^28 = 268 435 456)
///   GMAPONET_MAX_MEMORY_MB   largest memory estimate of one input, MiB (default 8192)

#include <cstddef>
#include <cstdint>
#include <string>

namespace gmaponet::core {

/// Bytes a loaded grid costs per cell: one occupancy byte (VoxelGrid).
inline constexpr std::uint64_t kGridBytesPerCell = 1;
/// Bytes a loaded grid costs per column when it has terrain (one double per (x, y)).
inline constexpr std::uint64_t kTerrainBytesPerColumn = 8;
/// A parsed JSON document (nlohmann::json) costs at most about this many bytes per byte of text.
inline constexpr std::uint64_t kJsonBytesPerTextByte = 32;

/// The limits in force.
struct ResourceLimits {
  std::uint64_t max_grid_cells = std::uint64_t{1} << 28;       ///< cells of one grid
  std::uint64_t max_memory_bytes = std::uint64_t{8192} << 20;  ///< memory estimate of one input, bytes
};

/// The limits in force: the defaults above, overridden once from GMAPONET_MAX_GRID_CELLS and
/// GMAPONET_MAX_MEMORY_MB (a malformed value keeps the default) or by setResourceLimits().
ResourceLimits resourceLimits();
/// Replaces the limits (tests and embedding programs).
void setResourceLimits(const ResourceLimits& limits);

/// Empty when an nx × ny × nz grid fits the limits (cells and memory, terrain included when
/// `with_terrain`), else one sentence saying what it would cost, the limit and how to raise it.
/// Negative or zero dimensions are not judged here (the caller reports them).
std::string gridLimitProblem(std::int64_t nx, std::int64_t ny, std::int64_t nz, bool with_terrain = false);

/// Throws core::InputError(source, field, gridLimitProblem(...)) when the grid does not fit.
void checkGridLimits(std::int64_t nx, std::int64_t ny, std::int64_t nz, const std::string& source,
                     const std::string& field, bool with_terrain = false);

/// Empty when an estimate of `bytes` for `what` fits max_memory_bytes, else the sentence to report.
std::string memoryLimitProblem(double bytes, const std::string& what);

/// "1.5 GiB"-style size for messages.
std::string formatBytes(double bytes);

}  // namespace gmaponet::core
