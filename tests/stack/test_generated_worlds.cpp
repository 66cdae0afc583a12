// Worlds nobody tuned for (#18): single enclosures of random size, position, wall height and
// thickness, with the goal inside and the robot outside. Before the air clearance budget, the
// energy-optimal landing beside an inner wall touched it in 4-6 of every 24 such worlds (and
// the run said failed:collision). Every run here must end without a collision, fall or hard
// landing, and reach its goal.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <sstream>
#include <string>

#include "core/config.hpp"
#include "core/portable_random.hpp"
#include "stack/sim_runner.hpp"
#include "world/scenario.hpp"

using namespace morphnav;

namespace {

// An enclosure centred at (cx, cy), inner size w x h, walls t thick and z high; the robot starts
// at (-3.5, -3.5) facing a random way, the goal lies in the inner area at least 0.55 m from the
// walls (the UAS's circumscribed radius is 0.495 m).
std::string enclosureYaml(std::uint64_t seed) {
  std::mt19937_64 g(seed);
  const auto u = [&](double a, double b) { return core::uniformReal(g, a, b); };
  const double cx = u(-0.5, 2.5), cy = u(-1.0, 2.0), w = u(2.0, 4.0), h = u(2.0, 4.0);
  const double t = u(0.1, 0.3), z = u(0.8, 1.4), yaw = u(-3.1, 3.1);
  const double gx = cx + u(-0.5, 0.5) * (w - 1.1), gy = cy + u(-0.5, 0.5) * (h - 1.1);
  std::ostringstream y;
  y << "scenario: {name: enclosure_" << seed << "}\n"
    << "world:\n  bounds_m: {min: [-6, -5, 0], max: [7, 6, 3]}\n  obstacles:\n";
  const auto wall = [&](double x, double yy, double sx, double sy) {
    y << "    - {center_m: [" << x << ", " << yy << "], size_m: [" << sx << ", " << sy << ", " << z
      << "]}\n";
  };
  wall(cx - 0.5 * (w + t), cy, t, h + 2 * t);
  wall(cx + 0.5 * (w + t), cy, t, h + 2 * t);
  wall(cx, cy - 0.5 * (h + t), w, t);
  wall(cx, cy + 0.5 * (h + t), w, t);
  y << "start: {position_m: [-3.5, -3.5], yaw_rad: " << yaw << "}\n"
    << "goals:\n  - {position_m: [" << gx << ", " << gy << "]}\n";
  return y.str();
}

}  // namespace

TEST(GeneratedWorlds, EnclosuresOfAnySizeAreEnteredWithoutTouchingAWall) {
  int flights = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const std::string yaml = enclosureYaml(seed);
    SCOPED_TRACE(yaml);
    stack::MissionWorld world(world::loadScenario(
        core::ConfigNode::loadString(yaml, "enclosure_" + std::to_string(seed)), "."));
    for (auto policy : {mission::Policy::kGroundFirst, mission::Policy::kEnergyOptimal}) {
      stack::RunOptions opt;
      opt.policy = policy;
      const auto r = stack::runSimMission(world, opt);
      EXPECT_EQ(r.outcome, "success") << r.policy;
      EXPECT_EQ(r.collisions, 0) << r.policy;
      EXPECT_TRUE(r.sim_failures.empty()) << r.policy;
      flights += static_cast<int>(r.flight.landing_errors_m.size());
      std::printf("seed %2llu %-14s %-22s landing %.3f m, closest wall %.3f m\n",
                  static_cast<unsigned long long>(seed), r.policy.c_str(), r.outcome.c_str(),
                  r.flight.maxLandingError(), r.flight.min_horizontal_clearance_m.value_or(-1));
    }
  }
  EXPECT_GE(flights, 24);  // every goal is inside an enclosure: both policies fly
}
