// `morphnav-bench [NAME...] [--json]`: the benchmarks against peer libraries (Boost Graph, OMPL,
// OpenCV's RGB-D odometries), printed as ratios. A program of its own so that the product
// binary links neither the peers nor the test references the suites reuse; `morphnav bench`
// runs it.

#include <cstdio>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "bench/bench_result.hpp"
#include "bench/slam_bench.hpp"
#include "cli_common.hpp"

namespace {

using namespace morphnav;

const std::map<std::string, std::vector<bench::BenchResult> (*)()>& suites() {
  static const std::map<std::string, std::vector<bench::BenchResult> (*)()> s = {
      {"mapping", &bench::runMappingBench}, {"ground", &bench::runGroundBench},
      {"mmprm", &bench::runMmprmBench},     {"sim", &bench::runSimBench},
      {"mavlink", &bench::runMavlinkBench}, {"mcu", &bench::runMcuBench},
      {"slam", &bench::runSlamBench},       {"stack", &bench::runStackBench},
  };
  return s;
}

/// Milliseconds with three significant digits: the suites span nanoseconds to seconds.
std::string ms(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

int runBench(std::vector<std::string> names, bool json) {
  if (names.empty()) {
    for (const auto& [n, fn] : suites())
      names.push_back(n);
  }
  for (const auto& n : names) {
    if (suites().count(n)) continue;
    std::string known;
    for (const auto& [k, fn] : suites())
      known += (known.empty() ? "" : ", ") + k;
    throw cli::InputError("unknown benchmark '" + n + "' (available: " + known + ")");
  }
  nlohmann::json results = nlohmann::json::array();
  cli::Table table({"benchmark", "ours ms", "peer ms", "ratio", "peer"});
  for (const auto& n : names) {
    if (!json) std::cerr << "running " << n << " ...\n";
    for (const auto& r : suites().at(n)()) {
      const auto j = r.toJson();
      results.push_back(j);
      table.row({r.name, ms(r.ours_ms), r.peer_ms ? ms(*r.peer_ms) : "-",
                 j["ratio"].is_null() ? "-" : cli::fmt(j["ratio"].get<double>(), 2) + "x",
                 r.peer.empty() ? "-" : r.peer});
    }
  }
  if (json) {
    cli::printJson({{"results", results}});
  } else {
    table.print(std::cout);
    std::cout << "ratio = peer_ms / ours_ms (> 1: morphnav is faster)\n";
  }
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"morphnav-bench: benchmarks against peer libraries, as ratios"};
  std::vector<std::string> names;
  bool json = false;
  app.add_option("name", names,
                 "suites: mapping, ground, mmprm, sim, mavlink, mcu, slam, stack (default: all)");
  app.add_flag("--json", json, "print one JSON document on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  return cli::runGuarded([&] { return runBench(names, json); });
}
