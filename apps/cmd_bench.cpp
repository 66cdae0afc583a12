// `morphnav bench [NAME] [--json]`: benchmarks against peer libraries, printed as ratios.

#include <iostream>
#include <map>

#include "bench/bench_result.hpp"
#include "bench/slam_bench.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

namespace morphnav::cli {
namespace {

struct BenchArgs {
  std::string name;
  bool json = false;
};

const std::map<std::string, std::vector<bench::BenchResult> (*)()>& suites() {
  static const std::map<std::string, std::vector<bench::BenchResult> (*)()> s = {
      {"ground", &bench::runGroundBench},
      {"mmprm", &bench::runMmprmBench},
      {"slam", &bench::runSlamBench},
      {"stack", &bench::runStackBench},
  };
  return s;
}

int runBench(const BenchArgs& args) {
  std::vector<std::string> names;
  if (args.name.empty()) {
    for (const auto& [n, fn] : suites())
      names.push_back(n);
  } else if (suites().count(args.name)) {
    names.push_back(args.name);
  } else {
    std::string known;
    for (const auto& [n, fn] : suites())
      known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown benchmark '" + args.name + "' (available: " + known + ")");
  }
  nlohmann::json results = nlohmann::json::array();
  Table table({"benchmark", "ours ms", "peer ms", "ratio", "peer"});
  for (const auto& n : names) {
    if (!args.json) std::cerr << "running " << n << " ...\n";
    for (const auto& r : suites().at(n)()) {
      const auto j = r.toJson();
      results.push_back(j);
      table.row({r.name, fmt(r.ours_ms, 3), r.peer_ms ? fmt(*r.peer_ms, 3) : "-",
                 j["ratio"].is_null() ? "-" : fmt(j["ratio"].get<double>(), 2) + "x",
                 r.peer.empty() ? "-" : r.peer});
    }
  }
  if (args.json) {
    printJson({{"results", results}});
  } else {
    table.print(std::cout);
    std::cout << "ratio = peer_ms / ours_ms (> 1: morphnav is faster)\n";
  }
  return kExitOk;
}

}  // namespace

void registerBenchCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "Benchmarks against peer libraries, as ratios");
  cmd->add_option("name", args->name, "benchmark suite (default: all)");
  cmd->add_flag("--json", args->json, "print one JSON document on stdout");
  cmd->callback([args, &exit_code] { exit_code = runGuarded([&] { return runBench(*args); }); });
}

}  // namespace morphnav::cli
