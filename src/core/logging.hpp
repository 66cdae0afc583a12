#pragma once
// Logging: spdlog, always to stderr (stdout is reserved for tables and --json documents).

#include <memory>
#include <string_view>

#include <spdlog/spdlog.h>

namespace morphnav::core {

/// The process-wide morphnav logger (created on first use, writes to stderr).
std::shared_ptr<spdlog::logger> logger();

/// Parses "trace|debug|info|warn|error|off"; returns false (level unchanged) for anything else.
bool setLogLevel(std::string_view level);

}  // namespace morphnav::core
