// Mapping benchmarks: depth-frame insertion (full vs discretized), costmap projection +
// inflation (20 x 20 m at 0.05 m), distance field build and queries (ours vs dynamicEDT3D),
// world ray casting. Run a Release build: bench_mapping --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include <dynamicEDT3D/dynamicEDTOctomap.h>
#include <octomap/OcTree.h>

#include "mapping/costmap_builder.hpp"
#include "mapping/distance_field.hpp"
#include "mapping/occupancy_map.hpp"
#include "world/scenario.hpp"

namespace {

using namespace morphnav;

const world::Scenario& arena() {
  static const world::Scenario sc = world::loadBuiltinScenario("cast_arena");
  return sc;
}

// A depth frame of the arena rendered by exact ray casting: camera 0.4 m up in the start
// corner, looking at the enclosure, tilted 10 deg down.
mapping::DepthFrame renderFrame(int width, int height, double fx) {
  mapping::DepthFrame f;
  f.intrinsics = {width, height, fx, fx, (width - 1) / 2.0, (height - 1) / 2.0};
  const Eigen::Matrix3d optical_to_body =
      (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  const core::Quat body = core::quatFromRpy(0.0, 10.0 * M_PI / 180.0, M_PI / 4);
  f.camera_pose = {{-3.5, -3.5, 0.4}, body * core::Quat(optical_to_body)};
  f.depth_m.assign(std::size_t(width) * height, 0.0f);
  const Eigen::Matrix3d r = f.camera_pose.orientation.toRotationMatrix();
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d ray((u - f.intrinsics.cx) / fx, (v - f.intrinsics.cy) / fx, 1.0);
      const auto hit = arena().world.raycast(f.camera_pose.position, (r * ray).normalized(), 10.0);
      if (hit) f.depth_m[std::size_t(v) * width + u] = float(hit->distance / ray.norm());
    }
  }
  return f;
}

void BM_DepthFrameInsert(benchmark::State& state) {
  const int width = int(state.range(0)), height = 480;
  const bool discretize = state.range(1) != 0;
  static std::map<int, mapping::DepthFrame> frames;
  if (!frames.count(width))
    frames[width] = renderFrame(width, height, width == 848 ? 421.0 : 385.0);
  const mapping::DepthFrame& f = frames[width];
  std::size_t points = 0;
  for (auto _ : state) {
    mapping::OccupancyMap map(0.05);
    points = map.insertDepthFrame(f, {6.0, discretize, false});
    benchmark::DoNotOptimize(map.tree().size());
  }
  state.counters["points"] = double(points);
  state.counters["points_per_s"] =
      benchmark::Counter(double(points), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DepthFrameInsert)
    ->ArgsProduct({{640, 848}, {0, 1}})
    ->ArgNames({"width", "discretize"})
    ->Unit(benchmark::kMillisecond);

void BM_CostmapBuild20x20(benchmark::State& state) {
  static const world::Scenario sc = world::loadBuiltinScenario("open_field");  // 20 x 20 m
  static mapping::OccupancyMap map = [] {
    mapping::OccupancyMap m(0.05);
    m.fillFromWorld(sc.world, true);
    return m;
  }();
  const auto params = mapping::CostmapParams::fromProfile(sc.robot, sc.mapping);
  mapping::CostmapBuilder b(sc.world.bounds(), 0.0, params);
  for (auto _ : state) {
    b.build(map);
    benchmark::DoNotOptimize(b.costmap().data());
  }
  state.counters["cells"] = double(b.costmap().cellCount());
}
BENCHMARK(BM_CostmapBuild20x20)->Unit(benchmark::kMillisecond);

void BM_CostmapIncrementalFrame(benchmark::State& state) {
  // After one 640 x 480 frame: re-project only what it touched (20 x 20 m costmap).
  static const world::Scenario sc = world::loadBuiltinScenario("open_field");
  const mapping::DepthFrame f = renderFrame(640, 480, 385.0);
  mapping::OccupancyMap map(0.05);
  map.insertDepthFrame(f, {6.0, true, false});
  const auto touched =
      mapping::touchedRegion(mapping::depthFrameToPoints(f), f.camera_pose.position);
  mapping::CostmapBuilder b(sc.world.bounds(), 0.0, mapping::CostmapParams::fromProfile(sc.robot));
  b.build(map);
  for (auto _ : state) {
    b.update(map, touched);
    benchmark::DoNotOptimize(b.costmap().data());
  }
}
BENCHMARK(BM_CostmapIncrementalFrame)->Unit(benchmark::kMillisecond);

const mapping::OccupancyMap& arenaMap() {
  static const mapping::OccupancyMap m = [] {
    mapping::OccupancyMap x(0.05);
    x.fillFromWorld(arena().world, true);
    return x;
  }();
  return m;
}

void BM_EsdfBuildOurs(benchmark::State& state) {
  const double res = state.range(0) / 100.0;
  for (auto _ : state) {
    auto f = mapping::DistanceField::fromMap(arenaMap(), arena().world.bounds(), false, res);
    benchmark::DoNotOptimize(f.sizeX());
  }
}
BENCHMARK(BM_EsdfBuildOurs)->Arg(5)->Arg(10)->ArgName("res_cm")->Unit(benchmark::kMillisecond);

void BM_EsdfBuildDynamicEDT3D(benchmark::State& state) {
  const core::Aabb& b = arena().world.bounds();
  const octomap::point3d lo(float(b.min.x()), float(b.min.y()), float(b.min.z() - 0.05));
  const octomap::point3d hi(float(b.max.x()), float(b.max.y()), float(b.max.z()));
  for (auto _ : state) {
    DynamicEDTOctomap edt(2.0f, const_cast<octomap::OcTree*>(&arenaMap().tree()), lo, hi, false);
    edt.update();
    benchmark::DoNotOptimize(edt.getMaxDist());
  }
}
BENCHMARK(BM_EsdfBuildDynamicEDT3D)->Unit(benchmark::kMillisecond);

std::vector<core::Vec3> queryPoints() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-4.9, 4.9), z(0.05, 3.9);
  std::vector<core::Vec3> pts(4096);
  for (auto& p : pts)
    p = {u(rng), u(rng), z(rng)};
  return pts;
}

void BM_EsdfQueryOurs(benchmark::State& state) {
  static const auto field = mapping::DistanceField::fromMap(arenaMap(), arena().world.bounds());
  const auto pts = queryPoints();
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(field.distance(pts[i++ & 4095]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EsdfQueryOurs);

void BM_EsdfQueryDynamicEDT3D(benchmark::State& state) {
  const core::Aabb& b = arena().world.bounds();
  static DynamicEDTOctomap edt(
      2.0f, const_cast<octomap::OcTree*>(&arenaMap().tree()),
      octomap::point3d(float(b.min.x()), float(b.min.y()), -0.05f),
      octomap::point3d(float(b.max.x()), float(b.max.y()), float(b.max.z())), false);
  static bool built = (edt.update(), true);
  benchmark::DoNotOptimize(built);
  const auto pts = queryPoints();
  std::vector<octomap::point3d> q;
  for (const auto& p : pts)
    q.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  // Agreement with our exact EDT (distance between voxel centres), capped at maxdist.
  static const auto ours = mapping::DistanceField::fromMap(arenaMap(), arena().world.bounds());
  double max_diff = 0.0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const double a = std::min(2.0, ours.voxelDistance(pts[k]));
    const double d = std::min(2.0, double(edt.getDistance(q[k])));
    max_diff = std::max(max_diff, std::abs(a - d));
  }
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(edt.getDistance(q[i++ & 4095]));
  state.SetItemsProcessed(state.iterations());
  state.counters["max_diff_vs_ours_m"] = max_diff;
}
BENCHMARK(BM_EsdfQueryDynamicEDT3D);

void BM_SegmentClear(benchmark::State& state) {
  static const auto field = mapping::DistanceField::fromMap(arenaMap(), arena().world.bounds());
  const auto pts = queryPoints();
  std::size_t i = 0, clear = 0;
  for (auto _ : state) {
    const auto& a = pts[i++ & 4095];
    const auto& b = pts[(i * 7) & 4095];
    const core::Vec3 end = a + (b - a).normalized();  // 1 m segments (MM-PRM radius)
    clear += field.segmentClear(a, end, 0.5);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["clear_fraction"] = double(clear) / double(state.iterations());
}
BENCHMARK(BM_SegmentClear);

void BM_WorldRaycast(benchmark::State& state) {
  const auto pts = queryPoints();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& a = pts[i++ & 4095];
    const core::Vec3 d = (pts[(i * 13) & 4095] - a).normalized();
    benchmark::DoNotOptimize(arena().world.raycast(a, d, 10.0));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WorldRaycast);

}  // namespace
