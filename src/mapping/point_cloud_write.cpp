// Point-cloud writers (tests, exports): PLY ascii / binary little-endian, PCD ascii / binary.
#include <fstream>

#include "mapping/point_cloud_io.hpp"

namespace morphnav::mapping {
namespace {

// The body both formats share: x y z per point, as text or as 3 little-endian floats.
void writePoints(std::ofstream& out, const std::filesystem::path& path, const PointCloud& pts,
                 bool binary) {
  for (const auto& p : pts) {
    if (binary) {
      out.write(reinterpret_cast<const char*>(p.data()), 12);
    } else {
      out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
  }
  if (!out) throw PointCloudError(path.string(), "write failed");
}

}  // namespace

void writePly(const std::filesystem::path& path, const PointCloud& pts, bool binary) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\nelement vertex "
      << pts.size() << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  writePoints(out, path, pts, binary);
}

void writePcd(const std::filesystem::path& path, const PointCloud& pts, bool binary) {
  std::ofstream out(path, std::ios::binary);
  out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
      << pts.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA "
      << (binary ? "binary" : "ascii") << "\n";
  writePoints(out, path, pts, binary);
}

}  // namespace morphnav::mapping
