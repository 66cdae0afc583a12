#pragma once
// summary.json (fields of DESIGN.md: goals, energy_j, collisions, transitions, sim_time_s,
// wall_time_s, outcome) and the run directory (summary.json, trajectory.csv, and slam.csv with the
// SLAM pose).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "stack/sim_runner.hpp"

namespace morphnav::stack {

nlohmann::json summaryJson(const RunResult& r);
/// [{t, from, to, reason}] of the executive's transitions (summary.json and report.html).
nlohmann::json transitionsJson(const std::vector<Transition>& log);
/// {ground, air, transition} energies, J.
nlohmann::json modeEnergyJson(double ground, double air, double transition);
/// summary.json's flight_tracking block (FlightTracking).
nlohmann::json flightTrackingJson(const FlightTracking& f);
/// Creates `dir` and checks that it can be written, before a run (its log.mcap is written while
/// the run goes). Throws std::runtime_error naming the problem.
void prepareRunDirectory(const std::filesystem::path& dir);
/// Writes summary.json, trajectory.csv, (SLAM runs) slam.csv and report.html (when this build
/// has the page) into `dir` (created). Throws std::runtime_error.
void writeRunDirectory(const RunResult& r, const std::filesystem::path& dir);

}  // namespace morphnav::stack
