// morphnav: autonomy stack for ground-aerial morphing robots. See README.md and `morphnav --help`.

#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "core/logging.hpp"

namespace {

int runMain(int argc, char** argv) {
  using namespace morphnav;
  CLI::App app{"morphnav: navigation for ground-aerial morphing robots (drive, morph, fly)"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off (logs go to stderr)")
      ->capture_default_str();

  int exit_code = cli::kExitOk;
  cli::registerProfileCommand(app, exit_code);
  cli::registerMapCommand(app, exit_code);
  cli::registerBenchCommand(app, exit_code);
  cli::registerPlanGroundCommand(app, exit_code);
  cli::registerPlanCommand(app, exit_code);
  cli::registerSimCommand(app, exit_code);
  cli::registerSlamCommand(app, exit_code);
  cli::registerDemoCommand(app, exit_code);
  cli::registerSlamExportCommand(app, exit_code);
  cli::registerSlamEvalCommand(app, exit_code);
  cli::registerViewCommand(app, exit_code);
  cli::registerLogInfoCommand(app, exit_code);

  app.parse_complete_callback([&] {
    if (!core::setLogLevel(log_level)) {
      throw CLI::ValidationError("--log-level", "unknown level '" + log_level + "'");
    }
  });
  // Name an unknown subcommand (CLI11 would only say that one is required).
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--log-level") {
      ++i;
      continue;
    }
    if (a.empty() || a[0] == '-') continue;
    bool known = false;
    std::string names;
    for (const auto* c : app.get_subcommands({})) {
      known = known || c->get_name() == a;
      names += (names.empty() ? "" : ", ") + c->get_name();
    }
    if (!known) {
      std::cerr << "error: unknown subcommand '" << a << "' (subcommands: " << names << ")\n";
      return cli::kExitBadInput;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return cli::kExitBadInput;
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return runMain(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "internal error: unknown exception\n";
  }
  return morphnav::cli::kExitRuntimeFault;
}
