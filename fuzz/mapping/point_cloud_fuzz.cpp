// Fuzzes the PLY and PCD readers: any input must parse or throw PointCloudError, nothing else.
#include <cstdint>
#include <string_view>

#include "mapping/point_cloud_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  morphnav::mapping::CloudReadOptions options;
  options.max_points = 1u << 20;  // keep allocations bounded
  for (bool drop : {false, true}) {
    options.drop_nonfinite = drop;
    try {
      (void)morphnav::mapping::parsePly(bytes, "fuzz.ply", options);
    } catch (const morphnav::mapping::PointCloudError&) {
    }
    try {
      (void)morphnav::mapping::parsePcd(bytes, "fuzz.pcd", options);
    } catch (const morphnav::mapping::PointCloudError&) {
    }
  }
  return 0;
}
