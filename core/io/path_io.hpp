#pragma once
/// @file Coarse paths (a PlanResult) as CSV and JSON.

#include <string>

#include <nlohmann/json.hpp>

#include "core/planner.hpp"

namespace gmaponet::core::io {

/// "index,x_m,y_m,z_m,t_s" — one row per waypoint; t_s empty for untimed planners.
std::string pathCsv(const PlanResult& result);
/// {"status", "length_m", "waypoints_m": [[x,y,z]…], "times_s": […], "cells": [[x,y,z]…], "counters": {…}}
nlohmann::json pathJson(const PlanResult& result);

}  // namespace gmaponet::core::io
