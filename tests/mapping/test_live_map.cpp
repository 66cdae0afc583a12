// Live map: frames rendered from a known world of boxes (World::raycast) are inserted at known
// camera poses; the layers are compared with the scenario maps of the same world, with a full
// rebuild of the same occupancy, and the unknown-space policy is checked through the planners.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include <octomap/OcTree.h>

#include "live_map_frames.hpp"
#include "mapping/live_map.hpp"
#include "planning/grid_astar.hpp"
#include "planning/motion_validity.hpp"
#include "robot/robot_profile.hpp"

namespace morphnav::mapping {
namespace {

using core::Vec3;
using testing::cameraPose;
using testing::renderFrame;

constexpr double kRange = 6.0;
const core::Aabb kBounds{{-1, -4, 0}, {9, 4, 3}};

std::vector<world::Solid> baseSolids() {
  return {world::Solid::box({5.15, 0, 0.6}, {0.3, 4, 1.2}),      // wall across the way
          world::Solid::box({3.0, 1.8, 0.6}, {0.6, 0.6, 1.2})};  // pillar
}

world::Scenario scenarioOf(const std::vector<world::Solid>& solids) {
  world::Scenario sc;
  sc.world = world::World(kBounds, 0.0, solids);
  sc.robot = robot::builtinM4Profile();
  return sc;
}

std::vector<core::Pose3> poses() {
  return {cameraPose({0, 0, 0.5}, 0.0, 0.35), cameraPose({0, 0, 0.5}, 0.5, 0.35),
          cameraPose({0, 0, 0.5}, -0.5, 0.35), cameraPose({1.5, -1.5, 0.5}, 0.3, 0.3),
          cameraPose({0, 0, 0.5}, 0.0, 0.0)};
}

void insertAll(LiveMap& live, const world::World& w, int stride = 4) {
  for (const auto& p : poses())
    live.insertDepthFrame(renderFrame(w, p, stride, kRange), p, kRange);
}

bool lethalNear(const Costmap2D& cm, int i, int j, const std::function<bool(int, int)>& lethal) {
  for (int dj = -1; dj <= 1; ++dj) {
    for (int di = -1; di <= 1; ++di) {
      if (cm.inBounds(i + di, j + dj) && lethal(i + di, j + dj)) return true;
    }
  }
  return false;
}

void expectSameCostmap(const CostmapBuilder& a, const CostmapBuilder& b) {
  const Costmap2D &ca = a.costmap(), &cb = b.costmap();
  ASSERT_EQ(ca.cellCount(), cb.cellCount());
  ASSERT_EQ(ca.tracksUnseen(), cb.tracksUnseen());
  std::size_t cost_diff = 0, elev_diff = 0, dist_diff = 0, unseen_diff = 0;
  for (int y = 0; y < ca.sizeY(); ++y) {
    for (int x = 0; x < ca.sizeX(); ++x)
      unseen_diff += ca.unseen(x, y) != cb.unseen(x, y);
  }
  EXPECT_EQ(unseen_diff, 0u);
  for (std::size_t i = 0; i < ca.cellCount(); ++i) {
    cost_diff += ca.data()[i] != cb.data()[i];
    elev_diff += std::memcmp(&ca.elevationData()[i], &cb.elevationData()[i], sizeof(float)) != 0;
    dist_diff += a.obstacleDistance()[i] != b.obstacleDistance()[i];
  }
  EXPECT_EQ(cost_diff, 0u);
  EXPECT_EQ(elev_diff, 0u);
  EXPECT_EQ(dist_diff, 0u);
}

void expectSameField(const DistanceField& a, const DistanceField& b) {
  ASSERT_EQ(a.sizeX(), b.sizeX());
  ASSERT_EQ(a.sizeY(), b.sizeY());
  ASSERT_EQ(a.sizeZ(), b.sizeZ());
  const double res = a.resolution();
  const Vec3 origin = (a.bounds().min / res).array().floor().matrix() * res - Vec3::Constant(res);
  std::size_t diff = 0, checked = 0;
  for (int k = 0; k < a.sizeZ(); ++k) {
    for (int j = 0; j < a.sizeY(); ++j) {
      for (int i = 0; i < a.sizeX(); ++i) {
        const Vec3 c = origin + (Vec3(i, j, k) + Vec3::Constant(0.5)) * res;
        if (!a.bounds().contains(c)) continue;
        ++checked;
        diff += a.voxelDistance(c) != b.voxelDistance(c);
      }
    }
  }
  EXPECT_GT(checked, 100000u);
  EXPECT_EQ(diff, 0u) << "of " << checked << " voxels";
}

void expectSameSurfaces(const DrivableSurfaces& a, const DrivableSurfaces& b) {
  ASSERT_EQ(a.surfaces().size(), b.surfaces().size());
  for (std::size_t s = 0; s < a.surfaces().size(); ++s) {
    EXPECT_EQ(a.surfaces()[s].cells, b.surfaces()[s].cells);
    EXPECT_EQ(a.surfaces()[s].height, b.surfaces()[s].height);
  }
}

// A full rebuild of every layer from the live map's occupancy.
void expectEqualsFullRebuild(const LiveMap& live) {
  const LiveMapParams& p = live.params();
  // The live map's costmap parameters (its unknown policy, wall extension and distance cap).
  const CostmapParams cp = live.maps().costmap.params();
  EXPECT_EQ(cp.unknown_cost, p.unknown_cost);
  EXPECT_EQ(cp.unknown_obstacle_extension, p.unknown_obstacle_extension);
  CostmapBuilder full(p.bounds, p.ground_height, cp);
  full.build(live.maps().occupancy);
  expectSameCostmap(live.maps().costmap, full);
  expectSameSurfaces(*live.maps().surfaces,
                     DrivableSurfaces::extract(full, p.surface_min_clearance));
  expectSameField(*live.maps().distance_field,
                  DistanceField::fromMap(live.maps().occupancy, p.bounds, p.unknown_blocks_flight,
                                         p.distance_resolution, p.distance_max));
}

TEST(LiveMap, LethalCellsMatchScenarioMapsWhereSeen) {
  const world::Scenario sc = scenarioOf(baseSolids());
  const ScenarioMaps truth = buildScenarioMaps(sc, {false, false});
  LiveMap live(sc);
  insertAll(live, sc.world);
  const Costmap2D& cl = live.maps().costmap.costmap();
  const Costmap2D& ct = truth.costmap.costmap();
  ASSERT_EQ(cl.sizeX(), ct.sizeX());
  ASSERT_EQ(cl.sizeY(), ct.sizeY());
  const auto live_lethal = [&](int i, int j) { return cl.cost(i, j) == kLethalObstacle; };
  const auto true_lethal = [&](int i, int j) { return ct.cost(i, j) == kLethalObstacle; };
  std::size_t known = 0, lethal_known = 0, bad_live = 0, missed = 0;
  for (int j = 0; j < cl.sizeY(); ++j) {
    for (int i = 0; i < cl.sizeX(); ++i) {
      if (!live.maps().costmap.cellKnown(i, j)) continue;
      ++known;
      if (live_lethal(i, j)) {
        ++lethal_known;
        const bool bad = !lethalNear(ct, i, j, true_lethal);
        bad_live += bad;
        if (bad) ADD_FAILURE() << "live lethal at " << cl.mapToWorld(i, j).transpose();
      }
      if (true_lethal(i, j)) missed += !lethalNear(cl, i, j, live_lethal);
    }
  }
  EXPECT_GT(known, 5000u);
  EXPECT_GT(lethal_known, 100u);  // the wall's face and the pillar's
  EXPECT_EQ(bad_live, 0u) << "live lethal cells with no scenario lethal cell within one cell";
  EXPECT_EQ(missed, 0u) << "scenario lethal cells (seen) with no live lethal cell within one";
  // The wall's face, seen head on, is lethal exactly where the geometry fill puts it.
  int mx, my;
  ASSERT_TRUE(cl.worldToMap(5.02, 0.0, mx, my));
  EXPECT_EQ(cl.cost(mx, my), kLethalObstacle);
  EXPECT_EQ(ct.cost(mx, my), kLethalObstacle);
  // Seen ground in front of it is known free.
  ASSERT_TRUE(cl.worldToMap(2.0, 0.0, mx, my));
  EXPECT_TRUE(live.maps().costmap.cellKnown(mx, my));
  EXPECT_EQ(cl.cost(mx, my), kFreeSpace);
  EXPECT_FLOAT_EQ(cl.elevation(mx, my), 0.0f);
}

TEST(LiveMap, IncrementalUpdatesEqualFullRebuild) {
  const world::Scenario sc = scenarioOf(baseSolids());
  LiveMap live(sc);
  std::uint64_t rev = live.revision();
  int calls = 0;
  live.setChangeCallback([&](const core::Aabb&) { ++calls; });
  for (const auto& p : poses()) {
    const LiveMapUpdate u = live.insertDepthFrame(renderFrame(sc.world, p, 6, kRange), p, kRange);
    EXPECT_TRUE(u.changed);
    EXPECT_GT(u.voxels_changed, 0u);
    EXPECT_EQ(live.revision(), ++rev);
    expectEqualsFullRebuild(live);
  }
  EXPECT_EQ(calls, 5);
  // A frame seen again from the same pose changes far less (only log-odds near thresholds).
  const auto p = poses()[0];
  const LiveMapUpdate again = live.insertDepthFrame(renderFrame(sc.world, p, 6, kRange), p, kRange);
  EXPECT_LT(again.voxels_changed, again.voxels_updated / 20);
  expectEqualsFullRebuild(live);
}

TEST(LiveMap, FramesIntegratedThenFlushedOnceEqualOneUpdatePerFrame) {
  const world::Scenario sc = scenarioOf(baseSolids());
  LiveMap each(sc), batched(sc);
  int calls = 0;
  core::Aabb notified;
  batched.setChangeCallback([&](const core::Aabb& box) {
    ++calls;
    notified = box;
  });
  const std::uint64_t rev = batched.revision();
  EXPECT_FALSE(batched.flushLayers());  // nothing integrated yet
  for (const auto& p : poses()) {
    const auto pts = renderFrame(sc.world, p, 6, kRange);
    each.insertDepthFrame(pts, p, kRange);
    const LiveMapUpdate u = batched.integrateDepthFrame(pts, p, kRange);
    EXPECT_FALSE(u.changed);  // layers not touched yet
    EXPECT_GT(u.voxels_changed, 0u);
  }
  EXPECT_TRUE(batched.hasPendingChanges());
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(batched.revision(), rev);
  EXPECT_TRUE(batched.flushLayers());
  EXPECT_FALSE(batched.hasPendingChanges());
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(batched.revision(), rev + 1);
  EXPECT_TRUE(notified.contains(poses()[3].position));  // the union of every frame's change
  expectSameCostmap(batched.maps().costmap, each.maps().costmap);
  expectSameField(*batched.maps().distance_field, *each.maps().distance_field);
  expectEqualsFullRebuild(batched);
  EXPECT_FALSE(batched.flushLayers());
}

TEST(LiveMap, DistanceFieldWindowUpdateEqualsRebuild) {
  // Small changes in a large field: the update takes the windowed path.
  for (const bool unknown_occ : {false, true}) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0.5, 11.5), uy(0.5, 9.5), uz(0.2, 2.5);
    const core::Aabb area{{0, 0, 0}, {12, 10, 3}};
    OccupancyMap map(0.05);
    std::vector<world::Solid> solids;
    for (int i = 0; i < 8; ++i)
      solids.push_back(world::Solid::box({ux(rng), uy(rng), uz(rng)}, {0.5, 0.4, 0.6}));
    map.fillFromWorld(world::World(area, 0.0, solids), true);
    map.setUnknownIsFree(false);
    // Known free space over part of the map, so unknown blocks elsewhere.
    for (double x = 0.025; x < 6.0; x += 0.05)
      for (double y = 0.025; y < 10.0; y += 0.05)
        for (double z = 0.025; z < 2.0; z += 0.05)
          if (!map.occupiedAt({x, y, z}).has_value()) map.tree().updateNode(x, y, z, false);
    DistanceField field = DistanceField::fromMap(map, area, unknown_occ, 0.0, 0.5);
    for (int step = 0; step < 6; ++step) {
      const Vec3 c(ux(rng), uy(rng), uz(rng));
      const float occ = map.tree().getClampingThresMaxLog();
      for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
          map.tree().setNodeValue(c.x() + 0.05 * i, c.y() + 0.05 * j, c.z(),
                                  step % 2 ? -2.0f : occ);
      field.update(map, {c - Vec3(0.15, 0.15, 0.05), c + Vec3(0.15, 0.15, 0.05)});
      expectSameField(field, DistanceField::fromMap(map, area, unknown_occ, 0.0, 0.5));
    }
  }
  OccupancyMap map(0.05);
  DistanceField unbounded = DistanceField::fromMap(map, {{0, 0, 0}, {1, 1, 1}});
  EXPECT_THROW(unbounded.update(map, {{0, 0, 0}, {1, 1, 1}}), std::logic_error);
}

TEST(LiveMap, RemovedObstacleIsClearedWhenSeenFree) {
  std::vector<world::Solid> with = baseSolids();
  with.push_back(world::Solid::box({2.5, -1.0, 0.4}, {0.4, 0.4, 0.8}));
  const world::World before(kBounds, 0.0, with), after(kBounds, 0.0, baseSolids());
  LiveMap live(scenarioOf(with));
  const auto pose = cameraPose({0, 0, 0.5}, -0.3, 0.3);
  for (int i = 0; i < 2; ++i)
    live.insertDepthFrame(renderFrame(before, pose, 4, kRange), pose, kRange);
  const Costmap2D& cm = live.maps().costmap.costmap();
  int mx, my;
  ASSERT_TRUE(cm.worldToMap(2.32, -1.0, mx, my));  // the box's face towards the camera
  ASSERT_EQ(cm.cost(mx, my), kLethalObstacle);
  core::Aabb seen;
  live.setChangeCallback([&](const core::Aabb& r) { seen = r; });
  int frames = 0;
  while (cm.cost(mx, my) >= kInscribedInflatedObstacle && frames < 12) {
    live.insertDepthFrame(renderFrame(after, pose, 4, kRange), pose, kRange);
    ++frames;
  }
  EXPECT_LT(cm.cost(mx, my), kInscribedInflatedObstacle) << "after " << frames << " frames";
  EXPECT_TRUE(seen.contains({2.32, -1.0, 0.4}));
  // Its whole footprint: no lethal cell left, ground now seen there.
  for (double x = 2.325; x < 2.7; x += 0.05) {
    for (double y = -1.175; y < -0.8; y += 0.05) {
      ASSERT_TRUE(cm.worldToMap(x, y, mx, my));
      EXPECT_NE(cm.cost(mx, my), kLethalObstacle) << x << " " << y;
    }
  }
  EXPECT_EQ(live.maps().occupancy.occupiedAt({2.32, -1.0, 0.4}), std::optional<bool>(false));
  expectEqualsFullRebuild(live);
}

TEST(LiveMap, UnknownSpacePolicy) {
  const world::Scenario sc = scenarioOf(baseSolids());
  {
    LiveMap live(sc);  // nothing seen yet
    const Costmap2D& cm = live.maps().costmap.costmap();
    planning::GridAStar astar;  // default parameters: allow_unknown = false
    const auto r = astar.plan(cm, {0.0, 0.0}, {4.0, 0.0});
    ASSERT_TRUE(r.ok()) << planning::gridPlanStatusName(r.status);
    EXPECT_NEAR(r.cost, 4.0 * (1.0 + 3.0 * 128.0 / 252.0), 1e-6);
    ASSERT_TRUE(live.maps().surfaces.has_value());
    EXPECT_EQ(live.maps().surfaces->surfaceAt(2.0, 0.0), 0);
    // Flight: unknown is not free.
    const DistanceField& f = *live.maps().distance_field;
    EXPECT_EQ(f.distance({2.0, 0.0, 1.0}), 0.0);
    EXPECT_FALSE(f.segmentClear({1.5, 0, 0.8}, {2.5, 0, 0.8}, 0.3));
    // Once seen, the space in front of the camera is free for flight; behind it still not.
    const auto p = poses()[4];
    live.insertDepthFrame(renderFrame(sc.world, p, 4, kRange), p, kRange);
    const planning::AirMotionValidator air(*live.maps().distance_field, 0.3);
    EXPECT_TRUE(air.motionValid({1.5, 0, 0.8}, {2.5, 0, 0.8}));
    EXPECT_FALSE(air.motionValid({-0.8, 0, 1.0}, {-0.8, 1.0, 1.0}));
    // The ground planner still passes through unknown cells beside the known ones.
    const auto r2 = astar.plan(live.maps().costmap.costmap(), {0.0, 0.0}, {4.0, -3.5});
    EXPECT_TRUE(r2.ok()) << planning::gridPlanStatusName(r2.status);
  }
  {
    LiveMapParams p = LiveMapParams::fromScenario(sc);
    p.unknown_cost = kNoInformation;  // tracked: the planner's allow_unknown decides
    p.unknown_blocks_flight = false;
    LiveMap live(p);
    planning::GridAStar astar;
    EXPECT_FALSE(astar.plan(live.maps().costmap.costmap(), {0.0, 0.0}, {4.0, 0.0}).ok());
    planning::GridAStarParams allow;
    allow.allow_unknown = true;
    EXPECT_TRUE(
        planning::GridAStar(allow).plan(live.maps().costmap.costmap(), {0, 0}, {4, 0}).ok());
    EXPECT_TRUE(live.maps().distance_field->segmentClear({1.5, 0, 0.8}, {2.5, 0, 0.8}, 0.3));
  }
}

// The observation layer: near a known obstacle, only cells whose driving band a ray crossed free
// (or the robot stood on) are fit for the body; far from anything known, nothing is marked.
TEST(LiveMap, ObservationLayerMarksUnseenCellsNearKnownObstacles) {
  // A box ahead-left of a camera 0.3 m above the floor (inside the 0.05..0.40 m band).
  const world::Scenario sc = scenarioOf({world::Solid::box({1.1, 0.7, 0.6}, {0.6, 0.6, 1.2})});
  LiveMap live(sc);
  const Costmap2D& cm = live.maps().costmap.costmap();
  ASSERT_TRUE(cm.tracksUnseen());
  const auto unseen = [&](double x, double y) {
    int mx, my;
    EXPECT_TRUE(cm.worldToMap(x, y, mx, my));
    return cm.unseen(mx, my);
  };
  const auto known = [&](double x, double y) {
    int mx, my;
    EXPECT_TRUE(cm.worldToMap(x, y, mx, my));
    return live.maps().costmap.cellKnown(mx, my);
  };
  EXPECT_FALSE(unseen(0.2, 0.45));  // nothing known yet: nothing is near a known obstacle
  const auto cam = cameraPose({0, 0, 0.3}, 0.0, 0.0);
  live.insertDepthFrame(renderFrame(sc.world, cam, 4, kRange), cam, kRange);
  // 0.2 m ahead: the floor is below the view (seen from 0.54 m), but rays crossed the band.
  EXPECT_FALSE(known(0.2, 0.0));
  EXPECT_FALSE(unseen(0.2, 0.0));
  // Beside the camera (66 degrees, outside the 43-degree half view), 0.6 m from the box face.
  EXPECT_FALSE(known(0.2, 0.45));
  EXPECT_TRUE(unseen(0.2, 0.45));
  const auto cost = [&](double x, double y) {
    int mx, my;
    EXPECT_TRUE(cm.worldToMap(x, y, mx, my));
    return int(cm.cost(mx, my));
  };
  const int unseen_cost = live.maps().costmap.params().unseen_cost;
  EXPECT_GT(unseen_cost, int(live.params().unknown_cost));
  EXPECT_GE(cost(0.2, 0.45), unseen_cost);  // planned through only where nothing else goes
  EXPECT_LT(cost(0.2, 0.0), unseen_cost);
  // Behind the box, occluded, within 1 m of its seen faces.
  EXPECT_TRUE(unseen(1.6, 1.1));
  // Unknown but far from anything known (behind the camera): left to the planners.
  EXPECT_FALSE(known(-0.8, -2.0));
  EXPECT_FALSE(unseen(-0.8, -2.0));
  // Seen floor is known, never unseen.
  EXPECT_TRUE(known(2.0, -0.5));
  EXPECT_FALSE(unseen(2.0, -0.5));
  expectEqualsFullRebuild(live);
  // The robot standing there: its shrunk footprint is observed at once.
  live.markTraversed({0.2, 0.45, 0.0}, sc.robot.ugv, 0.05);
  EXPECT_FALSE(unseen(0.2, 0.45));
  EXPECT_LT(cost(0.2, 0.45), unseen_cost);
  EXPECT_TRUE(unseen(0.2, 0.45 + 0.5 * sc.robot.ugv.width));  // beyond the shrunk box
  // ... and stays so through later updates.
  const auto cam2 = cameraPose({0, 0, 0.3}, -0.3, 0.0);
  live.insertDepthFrame(renderFrame(sc.world, cam2, 4, kRange), cam2, kRange);
  EXPECT_FALSE(unseen(0.2, 0.45));
  // Off: no layer at all.
  LiveMapParams off = LiveMapParams::fromScenario(sc);
  off.track_unseen = false;
  EXPECT_FALSE(LiveMap(off).maps().costmap.costmap().tracksUnseen());
}

// A deferred distance field: untouched by flushes, equal to a rebuild once synced.
TEST(LiveMap, LazyDistanceFieldEqualsRebuildOnceSynced) {
  const world::Scenario sc = scenarioOf(baseSolids());
  LiveMapParams p = LiveMapParams::fromScenario(sc);
  p.lazy_distance_field = true;
  LiveMap live(p);
  const core::Vec3 probe(2.0, 0.0, 1.0);  // in view of every pose
  const double before = live.maps().distance_field->distance(probe);
  EXPECT_EQ(before, 0.0);  // unknown blocks flight
  for (const auto& cam : poses())
    live.insertDepthFrame(renderFrame(sc.world, cam, 6, kRange), cam, kRange);
  EXPECT_EQ(live.maps().distance_field->distance(probe), before);  // deferred
  EXPECT_TRUE(live.syncDistanceField());
  EXPECT_GT(live.maps().distance_field->distance(probe), 0.3);
  expectEqualsFullRebuild(live);
  EXPECT_FALSE(live.syncDistanceField());  // nothing pending
}

TEST(LiveMap, ReanchorRebuildsFromKeyframes) {
  const world::Scenario sc = scenarioOf(baseSolids());
  std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>> keyframes;
  LiveMap incremental(sc);
  for (const auto& p : poses()) {
    keyframes.emplace_back(p, renderFrame(sc.world, p, 6, kRange));
    incremental.insertDepthFrame(keyframes.back().second, p, kRange);
  }
  LiveMap live(sc);
  const std::uint64_t rev = live.revision();
  live.reanchor(keyframes, kRange);
  EXPECT_EQ(live.revision(), rev + 1);
  EXPECT_TRUE(live.lastChangedRegion().contains(kBounds.center()));
  expectSameCostmap(live.maps().costmap, incremental.maps().costmap);
  expectEqualsFullRebuild(live);
  // Corrected poses 0.5 m further in +y move the pillar's face with them.
  for (auto& [pose, pts] : keyframes)
    pose.position.y() += 0.5;
  live.reanchor(keyframes);
  const Costmap2D& cm = live.maps().costmap.costmap();
  int mx, my;
  ASSERT_TRUE(cm.worldToMap(2.72, 1.8, mx, my));  // the pillar's face, before: lethal
  EXPECT_EQ(incremental.maps().costmap.costmap().cost(mx, my), kLethalObstacle);
  ASSERT_TRUE(cm.worldToMap(2.72, 2.3, mx, my));
  EXPECT_EQ(cm.cost(mx, my), kLethalObstacle);
}

// The points of a frame in the map frame as LiveMap inserts them: each endpoint moved
// `push` further along its ray.
octomap::Pointcloud pushedCloud(const std::vector<Eigen::Vector3f>& pts, const core::Pose3& pose,
                                double push) {
  const Eigen::Matrix3d r = pose.orientation.normalized().toRotationMatrix();
  octomap::Pointcloud cloud;
  for (const auto& q : pts) {
    const Vec3 ray = r * q.cast<double>();
    const double len = ray.norm();
    const Vec3 p = pose.position + (len > 0.0 ? ray * (1.0 + push / len) : ray);
    cloud.push_back(float(p.x()), float(p.y()), float(p.z()));
  }
  return cloud;
}

int voxelClass(const octomap::OcTree& tree, const octomap::OcTreeKey& key) {
  const octomap::OcTreeNode* n = tree.search(key);
  return n ? (tree.isNodeOccupied(n) ? 2 : 1) : 0;
}

// Every voxel known to `a` (pruned leaves expanded to full depth) has the same log-odds in `b`,
// and `b` knows as many voxels. Returns the number of voxels.
std::size_t expectSameVoxels(const octomap::OcTree& a, const octomap::OcTree& b) {
  const auto count = [](const octomap::OcTree& t) {
    std::size_t n = 0;
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
      n += std::size_t(1) << (3 * (t.getTreeDepth() - it.getDepth()));
    return n;
  };
  std::size_t voxels = 0, diff = 0;
  for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it) {
    const int span = 1 << (a.getTreeDepth() - it.getDepth());
    const octomap::OcTreeKey corner = it.getIndexKey();
    for (int i = 0; i < span; ++i) {
      for (int j = 0; j < span; ++j) {
        for (int k = 0; k < span; ++k) {
          const octomap::OcTreeKey key(corner[0] + i, corner[1] + j, corner[2] + k);
          const octomap::OcTreeNode* n = b.search(key);
          ++voxels;
          diff += !n || n->getLogOdds() != it->getLogOdds();
        }
      }
    }
  }
  EXPECT_EQ(diff, 0u) << "of " << voxels << " voxels";
  EXPECT_EQ(count(b), voxels);
  return voxels;
}

// Same nodes in depth-first order: keys, depths, log-odds (inner nodes too) and leaf flags,
// so the same pruning.
void expectSameTree(const octomap::OcTree& a, const octomap::OcTree& b) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t diff = 0;
  auto ia = a.begin_tree(), ib = b.begin_tree();
  for (; ia != a.end_tree() && ib != b.end_tree(); ++ia, ++ib) {
    diff += ia.getKey() != ib.getKey() || ia.getDepth() != ib.getDepth() ||
            ia.isLeaf() != ib.isLeaf() || ia->getLogOdds() != ib->getLogOdds();
  }
  EXPECT_TRUE(ia == a.end_tree() && ib == b.end_tree());
  EXPECT_EQ(diff, 0u) << "of " << a.size() << " nodes";
}

TEST(LiveMap, InsertionEqualsOctomapInsertPointCloud) {
  // Frames that exercise every case of OctoMap's insertion: rays beyond the range (clear up to
  // it, mark nothing), voxels both crossed and hit (occupied wins), frames seen again (voxels
  // at the clamping bounds: updateNode's early abort), pruned nodes expanded by later frames,
  // an obstacle seen, then seen removed (occupied -> free), and the first frame into an empty
  // tree. The tree must equal OctoMap's insertPointCloud of the same points, and the changed
  // voxels must be those whose class OctoMap's update changed.
  constexpr double kShortRange = 3.0;
  std::vector<world::Solid> with = baseSolids();
  with.push_back(world::Solid::box({2.5, -1.0, 0.4}, {0.4, 0.4, 0.8}));
  const world::World before(kBounds, 0.0, with), after(kBounds, 0.0, baseSolids());
  std::vector<std::pair<const world::World*, core::Pose3>> frames;
  for (const auto& p : poses())
    frames.emplace_back(&before, p);
  const core::Pose3 look = cameraPose({0, 0, 0.5}, -0.3, 0.3);
  for (int i = 0; i < 3; ++i)
    frames.emplace_back(&before, look);
  for (int i = 0; i < 6; ++i)
    frames.emplace_back(&after, i % 2 ? look : poses()[i % 5]);
  for (const bool discretize : {false, true}) {
    SCOPED_TRACE(discretize ? "discretized" : "every ray");
    LiveMapParams params = LiveMapParams::fromScenario(scenarioOf(with));
    params.distance_field = false;
    params.surfaces = false;
    params.discretize = discretize;
    LiveMap live(params);
    octomap::OcTree ref(params.costmap.resolution);
    std::size_t beyond = 0, crossed_hits = 0, aborted = 0, changed_total = 0, freed = 0;
    for (const auto& [w, pose] : frames) {
      const std::vector<Eigen::Vector3f> pts = renderFrame(*w, pose, 8, kShortRange);
      const octomap::Pointcloud cloud = pushedCloud(pts, pose, params.endpoint_push);
      const octomap::point3d origin(float(pose.position.x()), float(pose.position.y()),
                                    float(pose.position.z()));
      for (std::size_t i = 0; i < cloud.size(); ++i)
        beyond += (cloud[i] - origin).norm() > kShortRange;
      // OctoMap's own key sets, and the class of each of their voxels before and after its
      // own insertion.
      octomap::KeySet free_cells, occupied_cells;
      if (discretize) {
        ref.computeDiscreteUpdate(cloud, origin, free_cells, occupied_cells, kShortRange);
      } else {
        ref.computeUpdate(cloud, origin, free_cells, occupied_cells, kShortRange);
        octomap::KeyRay ray;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
          if ((cloud[i] - origin).norm() > kShortRange) continue;
          if (!ref.computeRayKeys(origin, cloud[i], ray)) continue;
          for (const auto& key : ray)
            crossed_hits += occupied_cells.count(key);
        }
      }
      std::vector<std::pair<octomap::OcTreeKey, int>> classes;
      for (const octomap::KeySet* set : {&free_cells, &occupied_cells}) {
        for (const auto& key : *set) {
          classes.emplace_back(key, voxelClass(ref, key));
          const octomap::OcTreeNode* n = ref.search(key);
          aborted += n && (n->getLogOdds() == ref.getClampingThresMinLog() ||
                           n->getLogOdds() == ref.getClampingThresMaxLog());
        }
      }
      ref.insertPointCloud(cloud, origin, kShortRange, false, discretize);
      std::size_t changed = 0;
      core::Aabb box{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)};
      const double half = 0.5 * ref.getResolution();
      for (const auto& [key, cls] : classes) {
        const int now = voxelClass(ref, key);
        if (now == cls) continue;
        ++changed;
        freed += cls == 2 && now == 1;
        const octomap::point3d c = ref.keyToCoord(key);
        box.min = box.min.cwiseMin(Vec3(c.x() - half, c.y() - half, c.z() - half));
        box.max = box.max.cwiseMax(Vec3(c.x() + half, c.y() + half, c.z() + half));
      }
      const LiveMapUpdate u = live.integrateDepthFrame(pts, pose, kShortRange);
      EXPECT_EQ(u.points, pts.size());
      EXPECT_EQ(u.voxels_updated, classes.size());
      EXPECT_EQ(u.voxels_changed, changed);
      if (changed > 0) {
        EXPECT_EQ(u.region.min, box.min);
        EXPECT_EQ(u.region.max, box.max);
      }
      changed_total += changed;
      expectSameTree(live.maps().occupancy.tree(), ref);
    }
    EXPECT_GT(expectSameVoxels(live.maps().occupancy.tree(), ref), 100000u);
    expectSameVoxels(ref, live.maps().occupancy.tree());
    std::size_t pruned = 0;
    for (auto it = ref.begin_leafs(), end = ref.end_leafs(); it != end; ++it)
      pruned += it.getDepth() < ref.getTreeDepth();
    EXPECT_GT(pruned, 100u);
    EXPECT_GT(beyond, 1000u);
    EXPECT_GT(aborted, 1000u);
    EXPECT_GT(changed_total, 10000u);
    if (!discretize) {
      EXPECT_GT(crossed_hits, 0u);
    }
    EXPECT_GT(freed, 10u);  // occupied voxels of the removed box seen free
  }
}

TEST(LiveMap, RejectsBadInput) {
  const world::Scenario sc = scenarioOf(baseSolids());
  LiveMap live(sc);
  const auto p = poses()[0];
  std::vector<Eigen::Vector3f> pts{{0, 0, 1}, {NAN, 0, 1}};
  EXPECT_THROW(live.insertDepthFrame(pts, p, kRange), std::invalid_argument);
  EXPECT_THROW(live.insertDepthFrame({{0, 0, 1}}, p, 0.0), std::invalid_argument);
  core::Pose3 bad = p;
  bad.position.x() = NAN;
  EXPECT_THROW(live.insertDepthFrame({{0, 0, 1}}, bad, kRange), std::invalid_argument);
  EXPECT_EQ(live.revision(), 0u);
  DepthFrame frame;
  frame.depth_m.assign(10, 1.0f);
  EXPECT_THROW(live.insertDepthImage(frame, 4, kRange), std::invalid_argument);
  frame.depth_m.assign(640 * 480, 0.0f);
  EXPECT_THROW(live.insertDepthImage(frame, 0, kRange), std::invalid_argument);
  EXPECT_FALSE(live.insertDepthImage(frame, 4, kRange).changed);  // no returns: no change
  LiveMapParams params = LiveMapParams::fromScenario(sc);
  params.unknown_cost = kLethalObstacle;
  EXPECT_THROW(LiveMap{params}, std::invalid_argument);
  params = LiveMapParams::fromScenario(sc);
  params.bounds.max.x() = params.bounds.min.x();
  EXPECT_THROW(LiveMap{params}, std::invalid_argument);
}

TEST(LiveMap, DepthImageMatchesPoints) {
  // The image variant back-projects as the renderer projects: same map as the point variant.
  const world::Scenario sc = scenarioOf(baseSolids());
  const auto pose = poses()[0];
  DepthFrame frame;
  frame.camera_pose = pose;
  frame.depth_m.assign(640 * 480, 0.0f);
  const std::vector<Eigen::Vector3f> pts = renderFrame(sc.world, pose, 1, kRange);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u)
      frame.depth_m[v * 640 + u] = pts[v * 640 + u].z();
  LiveMap a(sc), b(sc);
  a.insertDepthImage(frame, 4, kRange);
  std::vector<Eigen::Vector3f> sub;
  for (int v = 0; v < 480; v += 4)
    for (int u = 0; u < 640; u += 4)
      sub.push_back(pts[v * 640 + u]);
  b.insertDepthFrame(sub, pose, kRange);
  std::size_t diff = 0;
  const Costmap2D &ca = a.maps().costmap.costmap(), &cb = b.maps().costmap.costmap();
  for (std::size_t i = 0; i < ca.cellCount(); ++i)
    diff += ca.data()[i] != cb.data()[i];
  EXPECT_LT(diff, ca.cellCount() / 500);  // float rounding of the back-projection only
}

}  // namespace
}  // namespace morphnav::mapping
