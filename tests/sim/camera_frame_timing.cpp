// Wall time per RGB-D frame of the simulated camera (not a CTest test: a measurement tool).
//
//   camera_frame_timing [repeats=5] [width=640] [height=480] [threads=0] [noise=1]
//
// Renders a fixed set of poses in the builtin cast_arena and warehouse scenarios (profile
// camera: 640x480, noise on) `repeats` times and prints the median and spread of ms per frame,
// plus an FNV-1a checksum of every depth float and RGB byte, so that a before-binary and an
// after-binary can be compared for bit-identical output.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include "sim/rgbd_camera.hpp"
#include "world/scenario.hpp"

using namespace morphnav;

namespace {

struct Pose {
  const char* scenario;
  double x, y, z, yaw;
};

// Body poses (FLU): on the ground, hovering, near walls, looking across the scene.
constexpr Pose kPoses[] = {
    {"cast_arena", -3.5, -3.5, 0.0, 0.785}, {"cast_arena", -2.5, 2.0, 0.0, -0.6},
    {"cast_arena", 1.5, 1.0, 1.6, -0.3},    {"cast_arena", 3.2, -1.0, 0.0, 2.8},
    {"cast_arena", 0.0, 0.0, 2.5, 1.2},     {"warehouse", 8.0, -6.5, 0.0, 3.1416},
    {"warehouse", -5.0, -4.0, 0.0, 0.0},    {"warehouse", -1.0, 0.0, 1.5, -1.9},
    {"warehouse", 4.0, 3.0, 2.6, -2.2},     {"warehouse", 8.0, 6.0, 0.0, -2.4},
};

// CPU time of the whole process (every render thread), ms: steadier than wall time on a busy
// machine.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

void fnv(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  const world::Scenario arena = world::loadBuiltinScenario("cast_arena");
  const world::Scenario warehouse = world::loadBuiltinScenario("warehouse");
  sim::CameraParams p;
  p.width = argc > 2 ? std::atoi(argv[2]) : 640;
  p.height = argc > 3 ? std::atoi(argv[3]) : 480;
  p.threads = argc > 4 ? std::atoi(argv[4]) : 0;
  p.noise = argc > 5 ? std::atoi(argv[5]) != 0 : true;
  std::vector<double> ms, cpu;
  std::uint64_t checksum = 0;
  for (int r = 0; r < repeats; ++r) {
    sim::RgbdCamera cam(p, 7);  // same seed and frame indices every repeat
    std::uint64_t h = 0xcbf29ce484222325ull;
    double wall_ms = 0.0, cpu_ms = 0.0;
    for (const Pose& q : kPoses) {
      const world::World& w =
          std::strcmp(q.scenario, "warehouse") == 0 ? warehouse.world : arena.world;
      const double c0 = cpuMs();
      const auto t0 = std::chrono::steady_clock::now();
      const sim::RgbdFrame f = cam.render(w, core::Pose3::fromXyzYaw(q.x, q.y, q.z, q.yaw), 0);
      const auto t1 = std::chrono::steady_clock::now();
      cpu_ms += cpuMs() - c0;
      wall_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
      fnv(h, f.depth.data(), f.depth.size() * sizeof(float));  // not timed
      fnv(h, f.rgb.data(), f.rgb.size());
    }
    ms.push_back(wall_ms / static_cast<double>(std::size(kPoses)));
    cpu.push_back(cpu_ms / static_cast<double>(std::size(kPoses)));
    if (r > 0 && h != checksum) std::printf("checksum differs between repeats!\n");
    checksum = h;
  }
  std::vector<double> sorted = ms, cpu_sorted = cpu;
  std::sort(sorted.begin(), sorted.end());
  std::sort(cpu_sorted.begin(), cpu_sorted.end());
  std::printf("%dx%d threads=%d noise=%d frames/repeat=%zu repeats=%d\n", p.width, p.height,
              p.threads, p.noise ? 1 : 0, std::size(kPoses), repeats);
  std::printf("ms/frame per repeat:");
  for (double m : ms)
    std::printf(" %.2f", m);
  std::printf("\nmedian %.2f  min %.2f  max %.2f ms/frame\n", sorted[sorted.size() / 2],
              sorted.front(), sorted.back());
  std::printf("cpu %.2f  min %.2f  max %.2f ms/frame (CPU time, all threads)\n",
              cpu_sorted[cpu_sorted.size() / 2], cpu_sorted.front(), cpu_sorted.back());
  std::printf("checksum %016llx\n", static_cast<unsigned long long>(checksum));
  return 0;
}
