#pragma once
// `morphnav slam-export`: a simulated RGB-D + IMU sequence with ground truth in TUM format,
// also used by `morphnav bench slam` to make its sequences.

#include <cstdint>
#include <string>

namespace morphnav::cli {

struct SlamExportOptions {
  std::string scenario;
  std::string out;
  int frames = 0;  ///< 0: the whole route
  double rate_hz = 0.0;
  int width = 0, height = 0;  ///< 0: the profile's
  std::uint64_t seed = 1;
  std::string blank;  ///< "A:B"
  bool json = false;
  bool quiet = false;  ///< print nothing (callers that report themselves)
};

/// Renders and writes the sequence; the exit code (0 done, 1 the route failed). Throws
/// InputError / DatasetError / core::ConfigError for bad input.
int runSlamExport(const SlamExportOptions& opt);

}  // namespace morphnav::cli
