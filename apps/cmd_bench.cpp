// `morphnav bench [NAME...] [--json]`: runs `morphnav-bench`, the benchmarks against peer
// libraries, built beside this binary. A separate program so that `morphnav` itself links no
// benchmark peer (OMPL, Boost Graph) and no test code.

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "cli_common.hpp"
#include "commands.hpp"

namespace morphnav::cli {

void registerBenchCommand(CLI::App& app, int& exit_code) {
  auto names = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("bench", "benchmarks against peer libraries, as ratios");
  cmd->add_option("name", *names,
                  "suites: mapping, ground, mmprm, sim, mavlink, mcu, slam, stack (default: all)");
  cmd->add_flag("--json", *json, "print one JSON document on stdout");
  cmd->callback([names, json, &exit_code] {
    exit_code = runGuarded([&]() -> int {
      std::error_code ec;
      const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
      const auto tool = self.parent_path() / "morphnav-bench";
      if (ec || !std::filesystem::exists(tool))
        throw std::runtime_error(
            "morphnav-bench is not built next to this binary (" + tool.string() +
            "): it needs OMPL, Boost Graph and OpenCV contrib at configure time "
            "(scripts/bootstrap.sh installs them), then: cmake --build build/release --target "
            "morphnav_bench");
      std::vector<std::string> args = {tool.string()};
      args.insert(args.end(), names->begin(), names->end());
      if (*json) args.emplace_back("--json");
      std::vector<char*> argv;
      for (auto& a : args)
        argv.push_back(a.data());
      argv.push_back(nullptr);
      std::fflush(nullptr);
      ::execv(tool.c_str(), argv.data());
      throw std::runtime_error("cannot run " + tool.string() + ": " + std::strerror(errno));
    });
  });
}

}  // namespace morphnav::cli
