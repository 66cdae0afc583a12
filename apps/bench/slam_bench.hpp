#pragma once
// `morphnav bench slam`: see slam_bench.cpp.

#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_result.hpp"

namespace morphnav::bench {

struct SlamBenchInput {
  std::string name;           ///< row name part, e.g. the scenario
  std::filesystem::path dir;  ///< a TUM-format sequence with camera.yaml and ground truth
  std::size_t max_frames = static_cast<std::size_t>(-1);  ///< frames used
};

/// Renders cast_arena and warehouse with slam-export's routes into a temporary directory and
/// runs runSlamBenchOn on them.
std::vector<BenchResult> runSlamBench();

/// Runs our SLAM and both OpenCV odometries on each sequence (two rows per sequence).
std::vector<BenchResult> runSlamBenchOn(const std::vector<SlamBenchInput>& inputs);

}  // namespace morphnav::bench
