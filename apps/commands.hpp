#pragma once
// Subcommand registration: each cmd_<name>.cpp adds one subcommand to the app and stores its
// exit code in `exit_code` when it runs.

#include <CLI/CLI.hpp>

namespace morphnav::cli {

void registerProfileCommand(CLI::App& app, int& exit_code);
void registerMapCommand(CLI::App& app, int& exit_code);
void registerBenchCommand(CLI::App& app, int& exit_code);
void registerPlanGroundCommand(CLI::App& app, int& exit_code);
void registerPlanCommand(CLI::App& app, int& exit_code);
void registerSimCommand(CLI::App& app, int& exit_code);
void registerSlamCommand(CLI::App& app, int& exit_code);
void registerDemoCommand(CLI::App& app, int& exit_code);
void registerSlamExportCommand(CLI::App& app, int& exit_code);
void registerSlamEvalCommand(CLI::App& app, int& exit_code);
void registerViewCommand(CLI::App& app, int& exit_code);
void registerLogInfoCommand(CLI::App& app, int& exit_code);

}  // namespace morphnav::cli
