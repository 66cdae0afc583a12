// `morphnav bench stack`: the onboard work per camera frame of the full stack (SLAM on the
// simulated D455 + IMU, live map from its depth, planning, executive) on the demo mission
// (cast_arena, 640x480 at 15 Hz, from an empty map), both policies. No peer library runs the
// same stack; the reference is the frame period (66.7 ms at 15 Hz, one core) and the issue's
// 30 ms target. Thread CPU of the mission thread, so the simulator's rendering (another part of
// the process) is not counted.

#include <algorithm>
#include <vector>

#include "bench/bench_result.hpp"
#include "mission/mission_types.hpp"
#include "stack/sim_runner.hpp"

namespace morphnav::bench {
namespace {

double quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

std::vector<BenchResult> runStackBench() {
  std::vector<BenchResult> out;
  stack::MissionWorld world(world::loadBuiltinScenario("cast_arena"));
  for (auto policy : {mission::Policy::kGroundFirst, mission::Policy::kEnergyOptimal}) {
    stack::RunOptions opt;
    opt.policy = policy;
    opt.perception = stack::Perception::kSlam;
    opt.map = stack::MapSource::kOnline;
    const stack::RunResult r = stack::runSimMission(world, opt);
    const auto& st = r.stages;
    const double n = std::max(1, st.camera_frames);
    const double total =
        st.slam_ms + st.map_insert_ms + st.map_layers_ms + st.roadmap_ms + st.executive_ms;
    BenchResult b;
    b.name = "stack/" + r.policy + "/onboard per frame (mean)";
    b.ours_ms = total / n;
    b.extra = {{"outcome", r.outcome},
               {"collisions", r.collisions},
               {"camera_frames", st.camera_frames},
               {"per_frame_median_ms", quantile(st.per_frame_ms, 0.5)},
               {"per_frame_p95_ms", quantile(st.per_frame_ms, 0.95)},
               {"per_frame_max_ms", quantile(st.per_frame_ms, 1.0)},
               {"frame_period_ms", 1000.0 / 15.0},
               {"split_ms_per_frame",
                {{"slam", st.slam_ms / n},
                 {"map_insert", st.map_insert_ms / n},
                 {"map_layers", st.map_layers_ms / n},
                 {"roadmap", st.roadmap_ms / n},
                 {"executive", st.executive_ms / n}}},
               {"slam_error_rmse_m", r.slam ? r.slam->rmse_m : 0.0},
               {"wall_time_s", r.wall_time_s}};
    out.push_back(b);
    const auto row = [&](const char* what, double ms) {
      BenchResult s;
      s.name = "stack/" + r.policy + "/" + what;
      s.ours_ms = ms / n;
      out.push_back(s);
    };
    row("slam", st.slam_ms);
    row("map insert", st.map_insert_ms);
    row("map layers", st.map_layers_ms);
    row("roadmap", st.roadmap_ms);
    row("executive", st.executive_ms);
    BenchResult p;
    p.name = "stack/" + r.policy + "/onboard per frame (p95)";
    p.ours_ms = quantile(st.per_frame_ms, 0.95);
    out.push_back(p);
  }
  return out;
}

}  // namespace morphnav::bench
