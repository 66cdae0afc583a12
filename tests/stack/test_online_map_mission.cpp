// The paper's mission flow from an empty map (`--map online`): the robot builds its map from
// its own depth camera while it moves; ground-first flies only after its own map shows no ground
// path. Checked against the omniscient run (the scenario's geometry given before the start).
// The camera is rendered at 320 x 240 (stride 8: the same 40 x 30 rays as 640 x 480 at 16) to
// keep the test's wall time down; the pose is ground truth (the SLAM in the loop is covered by
// test_slam_mission.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "mission_worlds.hpp"
#include "stack/sim_runner.hpp"

using namespace morphnav;
using mission::Policy;
using mission::State;

namespace {

using morphnav::testing::castArena;

stack::RunOptions onlineOptions(Policy p) {
  stack::RunOptions opt;
  opt.policy = p;
  opt.map = stack::MapSource::kOnline;
  opt.camera_width = 320;
  opt.camera_height = 240;
  opt.online.stride = 8;
  return opt;
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

// The executive's transitions, one a line: what a failed assertion on the outcome prints.
std::string transitionsOf(const stack::RunResult& r) {
  std::ostringstream s;
  for (const auto& t : r.transitions)
    s << t.time_s << " s: " << mission::stateName(t.from) << " -> " << mission::stateName(t.to)
      << " (" << t.reason << ")\n";
  return s.str();
}

}  // namespace

TEST(OnlineMapMission, GroundFirstFliesOnlyAfterItsOwnMapShowsNoGroundPath) {
  const stack::RunResult r = stack::runSimMission(castArena(), onlineOptions(Policy::kGroundFirst));
  ASSERT_EQ(r.outcome, "success");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_TRUE(r.sim_failures.empty());
  ASSERT_EQ(r.goals.size(), 3u);
  EXPECT_TRUE(r.goals[0].report.reached && r.goals[1].report.reached && r.goals[2].report.reached);
  // Waypoint 2 (inside the enclosure): first driven towards through unknown space, then, once
  // the walls seen left no ground path, morph and fly.
  EXPECT_EQ(r.goals[1].report.modes, (std::vector<std::string>{"ground", "transition", "air"}));
  EXPECT_GT(r.goals[1].report.distance_ground_m, 1.0);
  // The goal is planned again once the ground path is blocked with no alternative; that plan
  // (ground planner: no path) leads to the morph, possibly after a short drive to a spot with
  // room for the UAS configuration, and nothing re-plans in between.
  const auto blocked = std::find_if(r.transitions.begin(), r.transitions.end(), [](const auto& t) {
    return t.to == State::kPlanning &&
           contains(t.reason, "ground path blocked, no ground alternative");
  });
  ASSERT_NE(blocked, r.transitions.end());
  const auto decided = std::next(blocked);
  ASSERT_NE(decided, r.transitions.end());
  EXPECT_TRUE(contains(decided->reason, "ground planner: no_path")) << decided->reason;
  const auto morph = std::find_if(decided, r.transitions.end(),
                                  [](const auto& t) { return t.to == State::kMorphingToUas; });
  ASSERT_NE(morph, r.transitions.end());
  for (auto it = decided; it != morph; ++it)
    EXPECT_NE(it->to, State::kPlanning) << it->reason;
  for (auto it = r.transitions.begin(); it != blocked; ++it)
    EXPECT_NE(it->to, State::kMorphingToUas) << "flew before its map showed no ground path";
  // The executive planned on the live map and was told of its changes.
  ASSERT_TRUE(r.online_map.has_value());
  EXPECT_GT(r.map_changes, 10);
  EXPECT_GT(r.online_map->stats.frames_inserted, 300);
  // The map it built: most of the true obstacle cells it passed, nothing where there is none.
  const auto& m = *r.online_map;
  EXPECT_GT(m.lethal_cells_seen, m.lethal_cells_truth / 2);
  EXPECT_EQ(m.lethal_cells_false, 0u);
  // Energy against the omniscient run of the same policy (measured: +0.2 % at 640 x 480).
  stack::RunOptions given;
  const stack::RunResult omniscient = stack::runSimMission(castArena(), given);
  ASSERT_EQ(omniscient.outcome, "success");
  EXPECT_LT(std::abs(r.measuredTotal() - omniscient.measuredTotal()),
            0.10 * omniscient.measuredTotal());
}

TEST(OnlineMapMission, EnergyOptimalFliesFromTheCheapestTakeOffSpotItHasSeen) {
  // With the enclosure's inside unseen the roadmap has no plan for waypoint 2 (unknown air is
  // never free for flight): energy-optimal drives as the paper does until its map shows no
  // ground path, then takes off from the seen spot with room that costs least by the energy
  // model (drive + fixed-height flight), not from where it found out.
  const stack::RunResult eo =
      stack::runSimMission(castArena(), onlineOptions(Policy::kEnergyOptimal));
  const stack::RunResult gf =
      stack::runSimMission(castArena(), onlineOptions(Policy::kGroundFirst));
  ASSERT_EQ(eo.outcome, "success");
  ASSERT_EQ(gf.outcome, "success");
  EXPECT_EQ(eo.collisions, 0);
  EXPECT_TRUE(eo.sim_failures.empty());
  const auto decided = std::find_if(
      eo.transitions.begin(), eo.transitions.end(),
      [](const auto& t) { return contains(t.reason, "fly from the cheapest take-off spot"); });
  ASSERT_NE(decided, eo.transitions.end());
  ASSERT_EQ(eo.goals.size(), 3u);
  const auto& wp2 = eo.goals[1];
  EXPECT_EQ(wp2.report.modes, (std::vector<std::string>{"ground", "transition", "air"}));
  // Ground-first flies from where it found no ground path; energy-optimal drives on to the
  // enclosure's side nearest the goal and flies a shorter hop, for less energy.
  EXPECT_LT(wp2.report.distance_air_m, gf.goals[1].report.distance_air_m - 1.0);
  EXPECT_LT(wp2.measured_j, gf.goals[1].measured_j);
  // It flies as low as the seen wall allows, the UAS sphere + margin above the 1 m wall: lower
  // than ground-first's fixed 1.8 m, and the sphere stays clear of the wall top (y 1.75 .. 1.85,
  // x 0.4 .. 4.1) where it crosses.
  const double sphere = castArena().scenario().robot.uas.boundingSphereRadius();
  EXPECT_LT(morphnav::testing::maxTrajectoryZ(eo.trajectory_csv),
            morphnav::testing::maxTrajectoryZ(gf.trajectory_csv) - 0.1);
  double crossing_z = 1e9;
  for (const auto& p : morphnav::testing::trajectoryPositions(eo.trajectory_csv))
    if (std::abs(p.y() - 1.8) < 0.05 + sphere && p.x() > 0.4 && p.x() < 4.1 && p.z() > 0.05)
      crossing_z = std::min(crossing_z, p.z());
  ASSERT_LT(crossing_z, 1e9) << "no flight over the enclosure's north wall";
  EXPECT_GE(crossing_z, 1.0 + sphere);
  std::cerr << "waypoint 2: energy-optimal " << wp2.report.distance_air_m << " m flown, "
            << wp2.measured_j << " J; ground-first " << gf.goals[1].report.distance_air_m << " m, "
            << gf.goals[1].measured_j << " J\n";
}

TEST(OnlineMapMission, ObstaclePlacedOnThePlannedGroundPathIsSeenAndDrivenAround) {
  // At t = 3 s a 0.5 x 0.5 x 0.6 m box appears where the planned path to waypoint 1 runs (the
  // robot passes (-2.87, -0.10) at about t = 8 s when nothing is there), 2.4 m ahead.
  stack::RunOptions opt = onlineOptions(Policy::kGroundFirst);
  opt.world_changes.push_back({3.0, world::Solid::box({-2.87, -0.10, 0.3}, {0.5, 0.5, 0.6})});
  const stack::RunResult r = stack::runSimMission(castArena(), opt);
  ASSERT_EQ(r.outcome, "success") << transitionsOf(r);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_TRUE(r.sim_failures.empty());
  // Re-planned on the ground path after the box appeared.
  int replans_after = 0;
  for (const auto& t : r.transitions)
    replans_after += t.time_s > 3.0 && t.time_s < 14.0 && contains(t.reason, "re-planned: ");
  EXPECT_GE(replans_after, 1);
  // The robot passed by it: ground truth came within 1.5 m of its centre but no closer than
  // the box's half size plus the UGV's inscribed radius.
  double closest = 1e9;
  std::istringstream csv(r.trajectory_csv);
  std::string line;
  std::getline(csv, line);  // header: t_s,x,y,...
  while (std::getline(csv, line)) {
    double t = 0, x = 0, y = 0;
    char c1 = 0, c2 = 0;
    std::istringstream row(line);
    if (!(row >> t >> c1 >> x >> c2 >> y)) continue;
    closest = std::min(closest, std::hypot(x + 2.87, y + 0.10));
  }
  EXPECT_LT(closest, 1.5);
  EXPECT_GT(closest, 0.25 + 0.175);
  // The box really is on the way: on the given map (which never learns of it) the robot hits it.
  stack::RunOptions blind;
  blind.world_changes = opt.world_changes;
  const stack::RunResult b = stack::runSimMission(castArena(), blind);
  EXPECT_GT(b.collisions, 0);
  EXPECT_NE(b.outcome, "success");  // a run that hit something never says success
}

// A wall across the whole world, the goal behind it: ground-first drives to the wall, finds no
// ground path in what it has seen, flies. Half a second after take-off a 2.5 m panel appears
// across the flight line (the straight line at 1.8 m would hit it).
stack::MissionWorld& wallWorld() {
  static stack::MissionWorld w([] {
    world::Scenario sc;
    sc.name = "wall_then_panel";
    sc.world = world::World({{-2.0, -3.0, 0.0}, {7.0, 3.0, 4.0}}, 0.0,
                            {world::Solid::box({2.0, 0.0, 0.5}, {0.1, 6.0, 1.0})});
    sc.robot = robot::builtinM4Profile();
    sc.start = core::Pose3::fromXyzYaw(0.0, 0.0, 0.0, 0.0);
    sc.goals = {{"behind_the_wall", {4.5, 0.0, 0.0}}};
    return sc;
  }());
  return w;
}

TEST(OnlineMapMission, PanelAppearingAcrossTheFlightIsSeenAndClimbedOver) {
  stack::RunOptions opt = onlineOptions(Policy::kGroundFirst);
  const world::Solid panel = world::Solid::box({3.3, 0.0, 1.25}, {0.1, 6.0, 2.5});
  opt.world_changes.push_back({0.5, panel, true});
  const stack::RunResult r = stack::runSimMission(wallWorld(), opt);
  ASSERT_EQ(r.outcome, "success") << transitionsOf(r);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_TRUE(r.sim_failures.empty());
  const auto climb = std::find_if(r.transitions.begin(), r.transitions.end(), [](const auto& t) {
    return contains(t.reason, "obstacle across the flight route");
  });
  ASSERT_NE(climb, r.transitions.end());
  EXPECT_EQ(climb->to, State::kFlying);
  // It climbed for the panel (top 2.5 m), not for the 1 m wall it had already flown over.
  const auto at = climb->reason.find("(top ");
  ASSERT_NE(at, std::string::npos);
  // Voxels of the panel's top come in as the camera sees more of it (measured 2.40 then 2.55 on
  // one run, 2.00 first on another): above the wall's 1 m, not above the panel's 2.5 m.
  const double top = std::stod(climb->reason.substr(at + 5));
  EXPECT_GT(top, 1.5) << climb->reason;
  EXPECT_LT(top, 2.5 + 0.15) << climb->reason;
  // Blind to it (the given map), the same flight hits the panel.
  stack::RunOptions blind;
  blind.world_changes = opt.world_changes;
  const stack::RunResult b = stack::runSimMission(wallWorld(), blind);
  EXPECT_GT(b.collisions, 0);
  EXPECT_NE(b.outcome, "success") << b.outcome;
}

TEST(OnlineMapMission, BadOnlineParametersAreRejectedBeforeTheRun) {
  stack::RunOptions opt = onlineOptions(Policy::kGroundFirst);
  opt.online.stride = 0;
  EXPECT_THROW(stack::runSimMission(castArena(), opt), std::invalid_argument);
  opt = onlineOptions(Policy::kGroundFirst);
  opt.online.max_range_m = -1.0;
  EXPECT_THROW(stack::runSimMission(castArena(), opt), std::invalid_argument);
}
