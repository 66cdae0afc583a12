// OctoMap insertion: a synthetic cloud gives the expected occupied and free voxels; depth
// frames back-project to the right places; .bt round trip.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <cmath>
#include <filesystem>

#include <octomap/OcTree.h>

#include "mapping/occupancy_map.hpp"

namespace morphnav::mapping {
namespace {

TEST(OctomapInsert, SingleRayMarksFreeVoxelsAndOneHit) {
  for (bool discretize : {false, true}) {
    OccupancyMap map(0.05);
    // Sensor in the centre of voxel (0, 0, 20); the point in the centre of voxel (20, 0, 20).
    const core::Vec3 origin(0.025, 0.025, 1.025);
    map.insertPointCloud({{1.025f, 0.025f, 1.025f}}, origin, {6.0, discretize, false});
    const MapStats s = map.stats();
    EXPECT_EQ(s.occupied_voxels, 1u);
    EXPECT_EQ(s.free_voxels, 20u);  // voxels 0..19 along the ray
    EXPECT_EQ(map.occupiedAt({1.03, 0.03, 1.03}), true);
    EXPECT_EQ(map.occupiedAt({0.5, 0.03, 1.03}), false);
    EXPECT_EQ(map.occupiedAt({0.5, 0.5, 1.03}), std::nullopt);
  }
}

TEST(OctomapInsert, PointsBeyondMaxRangeOnlyClear) {
  OccupancyMap map(0.1);
  map.insertPointCloud({{5.05f, 0.05f, 0.05f}}, {0.05, 0.05, 0.05}, {2.0, false, false});
  EXPECT_EQ(map.stats().occupied_voxels, 0u);
  EXPECT_EQ(map.occupiedAt({1.05, 0.05, 0.05}), false);
  EXPECT_EQ(map.occupiedAt({3.05, 0.05, 0.05}), std::nullopt);
}

TEST(OctomapInsert, DepthFrameOfAWallLandsOnTheWall) {
  // Camera at (0, 0, 1) looking along +x (optical z = world x, optical x = -world y,
  // optical y = -world z); a wall 2 m ahead: depth(u, v) = 2 exactly for a plane x = 2.
  DepthFrame f;
  f.intrinsics = {64, 48, 40.0, 40.0, 31.5, 23.5};
  f.depth_m.assign(64 * 48, 2.0f);
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  f.camera_pose = {{0, 0, 1}, core::Quat(r)};
  const PointCloud pts = depthFrameToPoints(f);
  ASSERT_EQ(pts.size(), 64u * 48u);
  for (const auto& p : pts)
    EXPECT_NEAR(p.x(), 2.0f, 1e-5f);
  // Pixel (0, 0) sees up-left: +y, +z.
  EXPECT_NEAR(pts[0].y(), 2.0 * 31.5 / 40.0, 1e-5);
  EXPECT_NEAR(pts[0].z(), 1.0 + 2.0 * 23.5 / 40.0, 1e-5);
  OccupancyMap map(0.05);
  f.depth_m[5] = std::nanf("");
  EXPECT_EQ(map.insertDepthFrame(f), 64u * 48u - 1u);
  EXPECT_EQ(map.occupiedAt({2.01, 0.0, 1.0}), true);
  EXPECT_EQ(map.occupiedAt({1.0, 0.0, 1.0}), false);
}

TEST(OctomapInsert, BtRoundTrip) {
  const core::Aabb area{{0, 0, 0}, {2, 2, 2}};
  const world::World w(area, 0.0, {world::Solid::box({1, 1, 0.5}, {0.5, 0.5, 1.0})});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  const auto path = std::filesystem::temp_directory_path() / "morphnav_roundtrip.bt";
  map.saveBt(path);
  const OccupancyMap back = OccupancyMap::loadBt(path);
  EXPECT_EQ(back.stats().occupied_voxels, map.stats().occupied_voxels);
  EXPECT_DOUBLE_EQ(back.resolution(), 0.05);
  std::filesystem::remove(path);
  EXPECT_THROW(OccupancyMap::loadBt(path), std::runtime_error);
}

TEST(OctomapInsert, DeepGarbageAfterAValidHeaderIsRefusedNotRecursedInto) {
  // Every child of every node says "inner node" (bits 11): OctoMap's own reader recurses once
  // per node and overflowed the stack (SIGSEGV) on such a file.
  const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.05\ndata\n";
  const auto path = std::filesystem::temp_directory_path() / "morphnav_deep_garbage.bt";
  {
    std::ofstream f(path, std::ios::binary);
    f << header << std::string(2'000'000, '\xFF');
  }
  try {
    (void)OccupancyMap::loadBt(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("deeper than 16 levels"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(OctomapInsert, BtTreeCheckAgreesWithOctomapsWriter) {
  // A real tree written by OctoMap passes, byte for byte; cut short or extended, it does not.
  const core::Aabb area{{0, 0, 0}, {2, 2, 2}};
  const world::World w(area, 0.0, {world::Solid::box({1, 1, 0.5}, {0.5, 0.5, 1.0})});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  std::ostringstream out;
  ASSERT_TRUE(static_cast<bool>(map.tree().writeBinaryData(out)));
  const std::string data = out.str();
  EXPECT_EQ(checkBtTree(data), "");
  EXPECT_NE(checkBtTree(data.substr(0, data.size() - 2)).find("truncated"), std::string::npos);
  EXPECT_NE(checkBtTree(data + "xx").find("after the end"), std::string::npos);
  EXPECT_NE(checkBtTree("").find("no tree data"), std::string::npos);
}

}  // namespace
}  // namespace morphnav::mapping
