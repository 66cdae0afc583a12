// `morphnav bench mapping|sim|mavlink|mcu`: the Google Benchmark suites of bench/ (linked in as
// object libraries), run in this process and reported as BenchResult rows. Where a benchmark
// has a peer benchmark (ours against dynamicEDT3D), the pair is one row with a ratio.

#include <benchmark/benchmark.h>

#include <map>

#include "bench/bench_result.hpp"

namespace morphnav::bench {

namespace {

/// Collects every iteration run (not aggregates): name, ms per iteration, counters.
class Collector final : public benchmark::BenchmarkReporter {
 public:
  struct Row {
    double ms = 0.0;
    nlohmann::json counters = nlohmann::json::object();
    std::string error;
  };
  std::vector<std::pair<std::string, Row>> rows;
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      Row row;
      // GetAdjustedRealTime is in the run's unit; the multiplier is units per second.
      row.ms = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e3;
      for (const auto& [k, c] : r.counters)
        row.counters[k] = c.value;
      if (r.error_occurred) row.error = r.error_message;
      rows.emplace_back(r.benchmark_name(), std::move(row));
    }
  }
};

struct Peer {
  std::string ours, peer, peer_name;
};

std::vector<BenchResult> runSuite(const std::string& filter, const std::vector<Peer>& peers) {
  static bool initialized = [] {
    int argc = 1;
    char name[] = "morphnav-bench";
    char* argv[] = {name, nullptr};
    benchmark::Initialize(&argc, argv);
    return true;
  }();
  (void)initialized;
  Collector c;
  benchmark::RunSpecifiedBenchmarks(&c, filter);
  std::map<std::string, Collector::Row> by_name(c.rows.begin(), c.rows.end());
  std::vector<BenchResult> out;
  std::map<std::string, bool> used;
  for (const auto& p : peers) {
    if (!by_name.count(p.ours) || !by_name.count(p.peer)) continue;
    BenchResult r;
    r.name = p.ours;
    r.ours_ms = by_name[p.ours].ms;
    r.peer = p.peer_name;
    r.peer_ms = by_name[p.peer].ms;
    r.extra = by_name[p.ours].counters;
    for (const auto& [k, v] : by_name[p.peer].counters.items())
      r.extra["peer_" + k] = v;
    out.push_back(std::move(r));
    used[p.ours] = used[p.peer] = true;
  }
  for (const auto& [name, row] : c.rows) {
    if (used.count(name)) continue;
    BenchResult r;
    r.name = name;
    r.ours_ms = row.ms;
    r.extra = row.counters;
    if (!row.error.empty()) r.extra["error"] = row.error;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

// The filters name each suite's benchmarks (bench/<suite>/*.cpp); a benchmark added there must
// be added here to be part of `morphnav bench`.
std::vector<BenchResult> runMappingBench() {
  return runSuite(
      "^BM_(DepthFrameInsert|CostmapBuild|CostmapIncremental|EsdfBuild|EsdfQuery|"
      "SegmentClear|WorldRaycast)",
      {{"BM_EsdfBuildOurs/res_cm:5", "BM_EsdfBuildDynamicEDT3D",
        "dynamicEDT3D (Debian), same 5 cm OctoMap"},
       {"BM_EsdfQueryOurs", "BM_EsdfQueryDynamicEDT3D", "dynamicEDT3D (Debian)"}});
}
std::vector<BenchResult> runSimBench() {
  return runSuite("^BM_(CastArenaMission|StepHover|RgbdFrame)", {});
}
std::vector<BenchResult> runMavlinkBench() {
  return runSuite(
      "^BM_(ParseUnsigned|ParseSignedVerified|ParseGarbage|EncodeLocalPosition|"
      "EncodeOdometrySigned)",
      {});
}
std::vector<BenchResult> runMcuBench() {
  return runSuite("^BM_(EncodeStatusFrame|DecodeStatusStream|Crc16|CobsEncode)", {});
}

}  // namespace morphnav::bench
