#pragma once
/// @file The paper's environments, embedded so that the CLI runs with no input file.

#include <string>
#include <vector>

#include "core/scenario.hpp"

namespace gmaponet::core {

/// Names accepted by builtinScenario().
std::vector<std::string> builtinScenarioNames();

/// "paper-2d": 7 × 7 grid of 100 m cells, start top-left, goal bottom-right, static obstacles (Fig. 4).
/// "paper-3d": 6 × 6 × 4 grid of 100 m cells, start bottom-left, goal top-right, static and moving
///             obstacles (Fig. 5).
/// "paper-flight": 1000 m × 1000 m × 120 m flight area at 10 m resolution with building blocks and
///             two patrolling drones; start lower right, goal upper left (Section 3.2.3, Fig. 8).
/// Throws std::invalid_argument listing the valid names for an unknown one.
Scenario builtinScenario(const std::string& name);

}  // namespace gmaponet::core
