#pragma once
// Point-cloud readers: PLY (ascii, binary little-endian) and PCD (ascii, binary).
//
// Own readers rather than PCL (not a dependency; hundreds of MB for two file formats) or a
// header-only PLY library (none packaged in Debian that also reads PCD): we need x, y, z only,
// and strict validation -- every malformed input (truncated data, wrong counts, unsupported
// types, non-finite points) is a PointCloudError naming the file and the reason, never a crash.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "mapping/occupancy_map.hpp"

namespace morphnav::mapping {

class PointCloudError : public std::runtime_error {
 public:
  PointCloudError(const std::string& file, const std::string& reason)
      : std::runtime_error(file + ": " + reason), file_(file), reason_(reason) {}
  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, reason_;
};

struct CloudReadOptions {
  /// Non-finite points (NaN/inf, as depth sensors write for "no return") are dropped instead of
  /// being an error.
  bool drop_nonfinite = false;
  std::size_t max_points = 50'000'000;  ///< larger declared counts are rejected
};

/// Reads by extension (.ply or .pcd). Throws PointCloudError.
PointCloud readPointCloudFile(const std::filesystem::path& path, const CloudReadOptions& = {});
/// Parse from memory; `name` is what errors call the file.
PointCloud parsePly(std::string_view data, const std::string& name, const CloudReadOptions& = {});
PointCloud parsePcd(std::string_view data, const std::string& name, const CloudReadOptions& = {});

/// Writers (tests, `morphnav map` exports): binary little-endian float PLY, ascii PCD.
void writePly(const std::filesystem::path& path, const PointCloud& points, bool binary = true);
void writePcd(const std::filesystem::path& path, const PointCloud& points, bool binary = false);

}  // namespace morphnav::mapping
