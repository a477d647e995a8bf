#pragma once
/// @file Solomon VRPTW instances (Solomon 1987, Operations Research 35(2)): a name line, a VEHICLE block
/// (NUMBER, CAPACITY), then a CUSTOMER table with one row per node, "CUST NO. XCOORD. YCOORD. DEMAND
/// READY TIME DUE DATE SERVICE TIME", node 0 being the depot.
///
/// Times equal distances (unit speed). Distance convention: the exact VRPTW literature, whose optima
/// the shipped `.sol` files carry (C101 = 827.3, R101 = 1637.7), truncates every Euclidean edge to one
/// decimal and uses the truncated value as both cost and travel time; `Exact` keeps double precision
/// (the convention of most heuristic papers).

#include <string>
#include <utility>
#include <vector>

#include "logistics/vrp.hpp"

namespace gmaponet::logistics {

enum class SolomonDistance {
  TruncatedOneDecimal,  ///< ⌊10 · d⌋ / 10, cost and travel time
  Exact,
};

struct SolomonInstance {
  std::string name;
  int vehicles = 0;    ///< the fleet size the file states (reported; the router does not bound it)
  VrpProblem problem;  ///< windows [ready, due], service times, coordinates; speed 1
};

/// Throws core::InputError naming the file and the line for anything malformed, including a customer
/// whose window no vehicle can keep even serving it alone ("line N: customer K: …").
SolomonInstance readSolomon(const std::string& path, SolomonDistance distances = SolomonDistance::TruncatedOneDecimal);
/// The same on text in memory; `source` names it in errors.
SolomonInstance parseSolomon(const std::string& text, const std::string& source,
                             SolomonDistance distances = SolomonDistance::TruncatedOneDecimal);

}  // namespace gmaponet::logistics
