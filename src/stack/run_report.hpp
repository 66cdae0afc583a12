#pragma once
// report.html of a run directory (one run) or of the demo (both policies side by side): the
// data of web/report/DATA_FORMAT.md, from the RunResult and what its RunRecorder kept.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stack/sim_runner.hpp"

namespace morphnav::stack {

/// One entry of DATA_FORMAT.md's `runs`.
nlohmann::json reportRunJson(const RunResult& r);
/// {format, title, generated_by, runs}.
nlohmann::json reportJson(const std::string& title, const std::vector<const RunResult*>& runs);
/// Writes report.html; false when this build has no page bundle (see bridge/html_report.hpp).
bool writeReport(const std::filesystem::path& path, const std::string& title,
                 const std::vector<const RunResult*>& runs);

}  // namespace morphnav::stack
