#pragma once
// Benchmarks behind `morphnav bench NAME`: each compares morphnav with a peer library on the
// same input in the same process and reports ratios (peer_ms / ours_ms: > 1 means we are faster).

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace morphnav::bench {

struct BenchResult {
  std::string name;
  double ours_ms = 0.0;
  std::string peer;  ///< empty: no peer for this measurement
  std::optional<double> peer_ms;
  nlohmann::json extra = nlohmann::json::object();  ///< quality fields (costs, counts, ...)

  nlohmann::json toJson() const;
};

/// CPU time of the calling thread running `fn`, in ms: the minimum over `repeats` runs.
/// Thread CPU time, not wall time, so that other load on a shared machine does not distort the
/// ratio (cache contention still can). Benchmarks only; never in tests.
double timeMs(const std::function<void()>& fn, int repeats = 3);
/// Wall-clock time of `fn` in ms, the minimum over `repeats` runs: for work spread over threads,
/// where the calling thread's CPU time would undercount. Sensitive to other load.
double wallMs(const std::function<void()>& fn, int repeats = 3);

std::vector<BenchResult> runGroundBench();
std::vector<BenchResult> runMmprmBench();
/// The full stack's onboard CPU per camera frame on the demo mission (stack_bench.cpp).
std::vector<BenchResult> runStackBench();
/// The Google Benchmark suites of bench/ (gbench_suites.cpp); no peer except where noted.
std::vector<BenchResult> runMappingBench();  ///< peer: dynamicEDT3D
std::vector<BenchResult> runSimBench();
std::vector<BenchResult> runMavlinkBench();
std::vector<BenchResult> runMcuBench();

}  // namespace morphnav::bench
