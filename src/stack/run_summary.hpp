#pragma once
// summary.json (fields of DESIGN.md: goals, energy_j, collisions, transitions, sim_time_s,
// wall_time_s, outcome) and the run directory (summary.json + trajectory.csv).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "stack/sim_runner.hpp"

namespace morphnav::stack {

nlohmann::json summaryJson(const RunResult& r);
/// Writes summary.json and trajectory.csv into `dir` (created). Throws std::runtime_error.
void writeRunDirectory(const RunResult& r, const std::filesystem::path& dir);

}  // namespace morphnav::stack
