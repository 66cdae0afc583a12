#pragma once
// report.html: one self-contained page (the bundled web/report page, three.js and uPlot
// included, nothing fetched when viewing) with the run data inlined as
// `window.MORPHNAV_REPORT` (web/report/DATA_FORMAT.md).

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace morphnav::bridge {

/// False when this build has no page bundle (Node.js or web/report/node_modules were missing
/// when it was configured); writeHtmlReport then writes nothing.
bool htmlReportAvailable();
/// Why not, when htmlReportAvailable() is false.
std::string htmlReportUnavailableReason();
/// The page as a string (`</` inside the data escaped so that it cannot close the script).
std::string htmlReport(const std::string& title, const nlohmann::json& data);
/// Writes `path`; false (nothing written) without a bundle. Throws std::runtime_error when the
/// file cannot be written.
bool writeHtmlReport(const std::filesystem::path& path, const std::string& title,
                     const nlohmann::json& data);

}  // namespace morphnav::bridge
