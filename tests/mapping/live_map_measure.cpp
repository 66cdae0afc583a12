// Cost of a live-map update (OctoMap insertion + incremental layers) against a full rebuild of
// the layers from the same occupancy, on cast_arena frames rendered along a drive towards the
// enclosure. Not a test: prints a table (see src/mapping/README.md, "Live map").
//   live_map_measure [stride=4] [frames=40] [step_m=0.05] [distance_resolution=0] [esdf=1]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

#include <octomap/OcTree.h>

#include "live_map_frames.hpp"
#include "mapping/live_map.hpp"

using namespace morphnav;
using mapping::testing::cameraPose;
using mapping::testing::renderFrame;

namespace {

struct Timer {
  std::chrono::steady_clock::time_point w = std::chrono::steady_clock::now();
  std::clock_t c = std::clock();
  double cpuMs() const { return 1e3 * double(std::clock() - c) / CLOCKS_PER_SEC; }
  double wallMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w).count();
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int stride = argc > 1 ? std::atoi(argv[1]) : 4;
  const int frames = argc > 2 ? std::atoi(argv[2]) : 40;
  const double step = argc > 3 ? std::atof(argv[3]) : 0.05;
  const world::Scenario sc = world::loadBuiltinScenario("cast_arena");
  mapping::LiveMapParams params = mapping::LiveMapParams::fromScenario(sc);
  params.distance_resolution = argc > 4 ? std::atof(argv[4]) : 0.0;
  params.distance_field = argc > 5 ? std::atoi(argv[5]) != 0 : true;
  mapping::LiveMap live(params);
  const mapping::LiveMapParams& p = live.params();
  const core::Vec3 start = sc.start.position;
  const core::Vec3 goal = sc.goals.at(1).position;
  const core::Vec3 dir = core::Vec3(goal - start).normalized();
  const double yaw = std::atan2(dir.y(), dir.x());
  double insert_cpu = 0, live_cpu = 0, full_cpu = 0, full_costmap = 0, full_surf = 0, full_esdf = 0;
  std::size_t points = 0, changed = 0;
  int n = 0;
  for (int i = 0; i < frames; ++i) {
    const core::Vec3 pos = start + dir * (step * i) + core::Vec3(0, 0, 0.25 + 0.1);
    const core::Pose3 cam = cameraPose(pos, yaw, 0.0);
    const auto pts = renderFrame(sc.world, cam, stride, 6.0);
    // Insertion alone, into a copy of the tree (same rays).
    octomap::OcTree copy(live.maps().occupancy.tree());
    octomap::Pointcloud cloud;
    const Eigen::Matrix3d r = cam.orientation.toRotationMatrix();
    for (const auto& q : pts) {
      const core::Vec3 m = cam.position + r * q.cast<double>();
      cloud.push_back(float(m.x()), float(m.y()), float(m.z()));
    }
    Timer ti;
    copy.insertPointCloud(cloud, octomap::point3d(pos.x(), pos.y(), pos.z()), 6.0);
    const double ins = ti.cpuMs();
    Timer tl;
    const mapping::LiveMapUpdate u = live.insertDepthFrame(pts, cam, 6.0);
    const double lv = tl.cpuMs();
    Timer tc;
    mapping::CostmapBuilder cb(p.bounds, p.ground_height, live.maps().costmap.params());
    cb.build(live.maps().occupancy);
    const double c_ms = tc.cpuMs();
    Timer ts;
    const auto surf = mapping::DrivableSurfaces::extract(cb, p.surface_min_clearance);
    const double s_ms = ts.cpuMs();
    Timer te;
    if (p.distance_field) {
      const auto esdf =
          mapping::DistanceField::fromMap(live.maps().occupancy, p.bounds, p.unknown_blocks_flight,
                                          p.distance_resolution, p.distance_max);
    }
    const double e_ms = te.cpuMs();
    if (i == 0) {
      std::printf(
          "frame 0 (empty map): %zu points, insert+layers %.1f ms CPU, full layers %.1f ms\n",
          pts.size(), lv, c_ms + s_ms + e_ms);
      continue;
    }
    ++n;
    points += pts.size();
    changed += u.voxels_changed;
    insert_cpu += ins;
    live_cpu += lv;
    full_costmap += c_ms;
    full_surf += s_ms;
    full_esdf += e_ms;
    full_cpu += c_ms + s_ms + e_ms;
  }
  std::printf(
      "stride %d, %d frames after the first, %.2f m apart, %zu points/frame, %zu voxels "
      "changed class/frame\n",
      stride, n, step, points / n, changed / n);
  std::printf(
      "mean CPU ms per frame: octomap insertion alone %.1f | LiveMap::insertDepthFrame "
      "(insertion + incremental layers) %.1f -> layers %.1f\n",
      insert_cpu / n, live_cpu / n, (live_cpu - insert_cpu) / n);
  std::printf(
      "full rebuild of the layers: %.1f (costmap %.1f, surfaces %.1f, distance field %.1f)\n",
      full_cpu / n, full_costmap / n, full_surf / n, full_esdf / n);
  if (p.distance_field) {
    const auto& df = *live.maps().distance_field;
    std::printf("grid: costmap %d x %d, distance field %d x %d x %d, distance_max %.2f m\n",
                live.maps().costmap.costmap().sizeX(), live.maps().costmap.costmap().sizeY(),
                df.sizeX(), df.sizeY(), df.sizeZ(), p.distance_max);
  }
  return 0;
}
