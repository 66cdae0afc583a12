// Simulator throughput: steps per second without sensors (real-time factor of the cast_arena
// mission) and RGB-D frames per second at 320x240 and 640x480.
//
//   build/release/bench/sim/bench_sim, or `morphnav bench sim`

#include <benchmark/benchmark.h>

#include "sim/scripted_mission.hpp"
#include "sim/simulation.hpp"
#include "world/scenario.hpp"

using namespace morphnav;

namespace {

const world::Scenario& castArena() {
  static const world::Scenario s = world::loadBuiltinScenario("cast_arena");
  return s;
}

// The whole paper mission (drive, morph, fly over the wall, land, morph, drive), no camera.
void BM_CastArenaMission(benchmark::State& state) {
  double sim_s = 0.0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    sim::Simulation s = sim::Simulation::fromScenario(castArena());
    sim::ScriptedMission mission(sim::castArenaScript());
    if (!mission.run(s, 600.0)) state.SkipWithError(mission.error().c_str());
    sim_s += s.time();
    steps += s.clock().nowNs() / s.stepNs();
    benchmark::DoNotOptimize(s.trajectoryCsv().size());
  }
  state.counters["sim_s_per_run"] = sim_s / static_cast<double>(state.iterations());
  // Simulated seconds per wall second (>= 100 is the target).
  state.counters["real_time_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CastArenaMission)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Hover steps only (air model + collision check + IMU), the most expensive mode per step.
void BM_StepHover(benchmark::State& state) {
  sim::Simulation s = sim::Simulation::fromScenario(castArena());
  s.vehicle().requestMorph(robot::LocomotionMode::kAir);
  s.runFor(4.0);
  s.vehicle().arm();
  s.vehicle().takeoff(1.5);
  s.runFor(10.0);
  for (auto _ : state)
    s.step();
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StepHover);

void BM_RgbdFrame(benchmark::State& state) {
  sim::CameraParams p;
  p.width = static_cast<int>(state.range(0));
  p.height = static_cast<int>(state.range(1));
  p.threads = static_cast<int>(state.range(2));
  sim::RgbdCamera cam(p, 1);
  // Near the enclosure, looking across the arena: walls, floor and clutter in view.
  const core::Pose3 body = core::Pose3::fromXyzYaw(-3.5, -3.5, 0.0, 0.785);
  for (auto _ : state) {
    auto f = cam.render(castArena().world, body, 0);
    benchmark::DoNotOptimize(f.depth.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RgbdFrame)
    ->Args({320, 240, 1})
    ->Args({320, 240, 2})
    ->Args({640, 480, 1})
    ->Args({640, 480, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
