#pragma once
// summary.json (fields of DESIGN.md: goals, energy_j, collisions, transitions, sim_time_s,
// wall_time_s, outcome) and the run directory (summary.json, trajectory.csv, and slam.csv with the
// SLAM pose).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "stack/sim_runner.hpp"

namespace morphnav::stack {

nlohmann::json summaryJson(const RunResult& r);
/// Writes summary.json, trajectory.csv and (SLAM runs) slam.csv into `dir` (created). Throws
/// std::runtime_error.
void writeRunDirectory(const RunResult& r, const std::filesystem::path& dir);

}  // namespace morphnav::stack
