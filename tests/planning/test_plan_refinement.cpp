// Plan post-processing: the rope flight profile and the continuous refinement of take-off and
// landing points (planning/plan_refinement.hpp). Every result is checked segment by segment with
// the planner's own validators and energy model.

#include <gtest/gtest.h>

#include <cmath>

#include "mmprm_fixture.hpp"
#include "planning/plan_refinement.hpp"

using namespace morphnav;
using planning::MultiModalPlan;
using planning::PlanSegment;
using planning::SegmentMode;
using robot::LocomotionMode;

namespace {

double polylineLength(const std::vector<core::Vec3>& pts) {
  double l = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    l += (pts[i] - pts[i - 1]).norm();
  return l;
}

double maxZ(const std::vector<core::Vec3>& pts) {
  double z = -1e9;
  for (const auto& p : pts)
    z = std::max(z, p.z());
  return z;
}

// A landed flight end: a landing spot, left and reached vertically through its take-off point.
void expectLandedEnd(const testutil::MmPrmWorld& w, const core::Vec3& ground,
                     const core::Vec3& lifted, const char* what) {
  const auto n = planning::classifyPoint(w.ctx, ground);
  ASSERT_EQ(n.kind, planning::NodeKind::kGround) << what << " " << ground.transpose();
  EXPECT_TRUE(n.landing) << what << " " << ground.transpose();
  EXPECT_LT((lifted - (ground + core::Vec3(0, 0, planning::takeoffHeight(w.ctx)))).norm(), 1e-9)
      << what << " " << lifted.transpose();
}

// Every segment valid for its mode, contiguous, with the energy and length of its waypoints, and
// the plan totals the sums of its segments.
void expectValidPlan(const testutil::MmPrmWorld& w, const MultiModalPlan& plan) {
  const auto& e = *w.energy;
  double ground = 0.0, air = 0.0, transition = 0.0;
  int transitions = 0;
  LocomotionMode mode = LocomotionMode::kGround;
  for (std::size_t i = 0; i < plan.segments.size(); ++i) {
    const PlanSegment& s = plan.segments[i];
    ASSERT_FALSE(s.waypoints.empty()) << "segment " << i;
    if (i > 0) {
      EXPECT_LT((s.waypoints.front() - plan.segments[i - 1].waypoints.back()).norm(), 1e-9)
          << "segment " << i << " does not start where segment " << i - 1 << " ends";
    }
    double energy = 0.0;
    switch (s.mode) {
      case SegmentMode::kGround:
        EXPECT_EQ(mode, LocomotionMode::kGround) << "segment " << i;
        for (std::size_t k = 1; k < s.waypoints.size(); ++k) {
          EXPECT_TRUE(w.ground->motionValid(s.waypoints[k - 1], s.waypoints[k]))
              << "segment " << i << " leg " << k;
          energy += e.groundEdgeCost(s.waypoints[k - 1], s.waypoints[k]);
        }
        ground += s.energy_j;
        break;
      case SegmentMode::kTransition:
        ASSERT_EQ(s.waypoints.size(), 1u) << "segment " << i;
        EXPECT_TRUE(planning::classifyPoint(w.ctx, s.waypoints[0]).landing) << "segment " << i;
        energy = e.transitionCost(mode, s.morph_to);
        mode = s.morph_to;
        transition += s.energy_j;
        ++transitions;
        break;
      case SegmentMode::kAir: {
        EXPECT_EQ(mode, LocomotionMode::kAir) << "segment " << i;
        const auto& p = s.waypoints;
        ASSERT_GE(p.size(), 2u);
        std::size_t first = 0, last = p.size() - 1;
        if (planning::classifyPoint(w.ctx, p.front()).kind == planning::NodeKind::kGround) {
          ASSERT_GE(p.size(), 3u);
          expectLandedEnd(w, p.front(), p[1], "take-off");
          first = 1;
        }
        if (planning::classifyPoint(w.ctx, p.back()).kind == planning::NodeKind::kGround) {
          expectLandedEnd(w, p.back(), p[p.size() - 2], "landing");
          last = p.size() - 2;
        }
        for (std::size_t k = first + 1; k <= last; ++k) {
          EXPECT_TRUE(w.air->motionValid(p[k - 1], p[k]))
              << "segment " << i << " leg " << k << ": " << p[k - 1].transpose() << " -> "
              << p[k].transpose();
        }
        for (std::size_t k = 1; k < p.size(); ++k)
          energy += e.flyingEdgeCost(p[k - 1], p[k]);
        air += s.energy_j;
        break;
      }
    }
    EXPECT_NEAR(s.energy_j, energy, 1e-3 + 1e-6 * energy) << "segment " << i;
    EXPECT_NEAR(s.length_m, polylineLength(s.waypoints), 1e-9) << "segment " << i;
  }
  EXPECT_NEAR(plan.energy_ground_j, ground, 1e-6);
  EXPECT_NEAR(plan.energy_air_j, air, 1e-6);
  EXPECT_NEAR(plan.energy_transition_j, transition, 1e-6);
  EXPECT_EQ(plan.transitions, transitions);
}

PlanSegment segment(const testutil::MmPrmWorld& w, SegmentMode mode,
                    std::vector<core::Vec3> waypoints) {
  PlanSegment s;
  s.mode = mode;
  s.waypoints = std::move(waypoints);
  s.length_m = polylineLength(s.waypoints);
  for (std::size_t k = 1; k < s.waypoints.size(); ++k) {
    s.energy_j += mode == SegmentMode::kAir
                      ? w.energy->flyingEdgeCost(s.waypoints[k - 1], s.waypoints[k])
                      : w.energy->groundEdgeCost(s.waypoints[k - 1], s.waypoints[k]);
  }
  return s;
}

PlanSegment morph(const testutil::MmPrmWorld& w, const core::Vec3& p, LocomotionMode to) {
  PlanSegment s;
  s.mode = SegmentMode::kTransition;
  s.waypoints = {p};
  s.morph_to = to;
  const LocomotionMode from =
      to == LocomotionMode::kAir ? LocomotionMode::kGround : LocomotionMode::kAir;
  s.energy_j = w.energy->transitionCost(from, to);
  return s;
}

// A flight through `via` (air points) between two landing spots, climbing and descending
// vertically through their take-off points.
std::vector<core::Vec3> boxFlight(const testutil::MmPrmWorld& w, const core::Vec3& a,
                                  const std::vector<core::Vec3>& via, const core::Vec3& b) {
  const core::Vec3 up(0, 0, planning::takeoffHeight(w.ctx));
  std::vector<core::Vec3> out{a, a + up};
  out.insert(out.end(), via.begin(), via.end());
  out.push_back(b + up);
  out.push_back(b);
  return out;
}

TEST(PlanRefinement, TakeOffTwoMetresFromTheWallMovesToItAndEnergyDrops) {
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  const double r = w->air->radius();
  const core::Vec3 wp1 = w->sc.goals[0].position;   // outside the enclosure
  const core::Vec3 goal = w->sc.goals[1].position;  // inside, (1.5, 1.0)
  // 2 m north of the enclosure's north wall (outer face y = 1.85), straight out from the goal.
  const core::Vec3 takeoff(goal.x(), 3.85, 0.0);
  ASSERT_TRUE(planning::classifyPoint(w->ctx, takeoff).landing);
  ASSERT_TRUE(w->ground->motionValid(wp1, takeoff));
  MultiModalPlan plan;
  plan.feasible = true;
  plan.segments = {
      segment(*w, SegmentMode::kGround, {wp1, takeoff}), morph(*w, takeoff, LocomotionMode::kAir),
      segment(*w, SegmentMode::kAir,
              boxFlight(
                  *w, takeoff,
                  {core::Vec3(takeoff.x(), takeoff.y(), 2.0), core::Vec3(goal.x(), goal.y(), 2.0)},
                  goal))};
  plan.computeTotals();
  expectValidPlan(*w, plan);  // the input is a valid plan
  const double before = plan.energyTotal();

  MultiModalPlan refined = plan;
  EXPECT_GE(planning::refineModeSwitches(w->ctx, refined), 1);
  ASSERT_EQ(refined.segments.size(), 3u);
  expectValidPlan(*w, refined);
  const core::Vec3 moved = refined.segments[2].waypoints.front();
  EXPECT_EQ(refined.segments[0].waypoints.back(), moved);   // the drive ends at the take-off
  EXPECT_EQ(refined.segments[1].waypoints.front(), moved);  // and the morph moved with it
  // Towards the wall, to where the landing-spot rule stops it (the UAS just clears the wall).
  EXPECT_LT(moved.y(), takeoff.y() - 1.0) << moved.transpose();
  EXPECT_GT(moved.y(), 1.85 + r) << moved.transpose();
  EXPECT_FALSE(planning::classifyPoint(w->ctx, moved - core::Vec3(0, 0.03, 0)).landing)
      << moved.transpose();
  EXPECT_NEAR(moved.x(), goal.x(), 0.2) << moved.transpose();  // the flight crosses squarely
  // The goal end has no drive after it: it stays.
  EXPECT_EQ(refined.segments[2].waypoints.back(), goal);
  // Over a metre less flight (~1.1 kJ/m) for ~1.5 m more driving (~55 J/m).
  EXPECT_LT(refined.energyTotal(), before - 1000.0);
  EXPECT_GT(maxZ(refined.segments[2].waypoints), 1.0 + r);  // still over the 1 m wall

  // Deterministic, and a second pass finds nothing cheaper that it would not keep.
  MultiModalPlan again = plan;
  planning::refineModeSwitches(w->ctx, again);
  EXPECT_EQ(again.segments[2].waypoints, refined.segments[2].waypoints);
  planning::refineModeSwitches(w->ctx, again);
  EXPECT_LE(again.energyTotal(), refined.energyTotal() + 1e-9);
  expectValidPlan(*w, again);
}

TEST(PlanRefinement, LandingInTheMiddleOfThePlatformMovesTowardsItsEdge) {
  const auto w = testutil::MmPrmWorld::builtin("platform");
  const double r = w->air->radius();
  const core::Vec3 start = w->sc.start.position;
  const core::Vec3 goal = w->sc.goals[1].position;  // on the platform top (z = 1.2)
  // The platform top is x in [0.75, 3.25], y in [-0.75, 1.75]; land in its middle, then drive
  // back to the goal near its west edge.
  const core::Vec3 takeoff(-0.3, 0.5, 0.0), landing(2.4, 0.5, goal.z());
  ASSERT_TRUE(planning::classifyPoint(w->ctx, takeoff).landing);
  ASSERT_TRUE(planning::classifyPoint(w->ctx, landing).landing);
  const core::Vec3 corner(-2.5, -0.5, 0.0);  // west of the box
  ASSERT_TRUE(w->ground->motionValid(start, corner));
  ASSERT_TRUE(w->ground->motionValid(corner, takeoff));
  ASSERT_TRUE(w->ground->motionValid(landing, goal));
  MultiModalPlan plan;
  plan.feasible = true;
  plan.segments = {
      segment(*w, SegmentMode::kGround, {start, corner, takeoff}),
      morph(*w, takeoff, LocomotionMode::kAir),
      segment(
          *w, SegmentMode::kAir,
          boxFlight(*w, takeoff, {core::Vec3(-0.3, 0.5, 2.5), core::Vec3(2.4, 0.5, 2.5)}, landing)),
      morph(*w, landing, LocomotionMode::kGround),
      segment(*w, SegmentMode::kGround, {landing, goal})};
  plan.computeTotals();
  expectValidPlan(*w, plan);
  const double before = plan.energyTotal();

  EXPECT_GE(planning::refineModeSwitches(w->ctx, plan), 2);
  ASSERT_EQ(plan.segments.size(), 5u);
  expectValidPlan(*w, plan);
  const core::Vec3 t = plan.segments[2].waypoints.front(), l = plan.segments[2].waypoints.back();
  EXPECT_EQ(plan.segments[3].waypoints.front(), l);
  EXPECT_EQ(plan.segments[4].waypoints.front(), l);
  EXPECT_EQ(plan.segments[4].waypoints.back(), goal);
  // Still on the platform top, close to its west edge; the take-off moved towards the platform.
  EXPECT_NEAR(l.z(), goal.z(), 1e-6);
  EXPECT_LT(l.x(), 1.6) << l.transpose();
  EXPECT_FALSE(planning::classifyPoint(w->ctx, l - core::Vec3(0.03, 0, 0)).landing)
      << l.transpose();  // as close to the edge as the landing-spot rule allows
  EXPECT_GT(t.x(), takeoff.x() + 0.3) << t.transpose();
  EXPECT_LT(t.x(), 0.75 - r + 0.05) << t.transpose();
  EXPECT_LT(plan.energyTotal(), before - 1000.0);
}

TEST(PlanRefinement, RopeFlightHugsTheWallAndBeatsABoxFlight) {
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  const double r = w->air->radius();
  const core::Vec3 a(1.5, 2.6, 0.0), b(1.5, 1.0, 0.0);  // either side of the north wall
  const auto rope = planning::ropeFlight(w->ctx, a, b);
  ASSERT_GE(rope.size(), 5u);
  MultiModalPlan plan;
  plan.segments = {morph(*w, a, LocomotionMode::kAir), segment(*w, SegmentMode::kAir, rope)};
  plan.computeTotals();
  expectValidPlan(*w, plan);
  EXPECT_EQ(rope.front(), a);
  EXPECT_EQ(rope.back(), b);
  // Over the 1 m wall with the UAS sphere, but not much higher: the distance field is
  // conservative by sqrt(3) voxels (0.09 m) and the profile is sampled every half voxel.
  EXPECT_GT(maxZ(rope), 1.0 + r);
  EXPECT_LT(maxZ(rope), 1.0 + r + 0.15);
  const auto box = boxFlight(*w, a, {core::Vec3(1.5, 2.6, 1.7), core::Vec3(1.5, 1.0, 1.7)}, b);
  EXPECT_LT(polylineLength(rope), polylineLength(box) - 0.3);
  // In the open it is the straight flight between the take-off points.
  const core::Vec3 c(-3.0, -3.0, 0.0), d(-3.0, 0.0, 0.0);
  const auto straight = planning::ropeFlight(w->ctx, c, d);
  ASSERT_EQ(straight.size(), 4u);
  EXPECT_NEAR(polylineLength(straight), 3.0 + 2.0 * planning::takeoffHeight(w->ctx), 1e-9);
}

TEST(PlanRefinement, PlannerOutputStaysValidAndRefinementNeverCostsMore) {
  for (const char* name : {"cast_arena", "platform"}) {
    const auto w = testutil::MmPrmWorld::builtin(name);
    const auto roadmap = planning::buildMmPrm(w->ctx, {});
    planning::MultiModalQuery q;
    q.start = w->sc.start.position;
    for (const auto& g : w->sc.goals) {
      q.goal = g.position;
      auto plan = planning::planMultiModal(roadmap, w->ctx, q);
      ASSERT_TRUE(plan.feasible) << name << " " << g.name << ": " << plan.reason;
      const auto raw = planning::planMultiModal(roadmap, w->ctx, q, false);
      EXPECT_LE(plan.energyTotal(), raw.energyTotal() + 1e-6) << name << " " << g.name;
      SCOPED_TRACE(std::string(name) + " " + g.name);
      expectValidPlan(*w, plan);
      const double before = plan.energyTotal();
      planning::refineModeSwitches(w->ctx, plan);
      EXPECT_LE(plan.energyTotal(), before + 1e-9);
      expectValidPlan(*w, plan);
      q.start = g.position;
    }
  }
}

TEST(PlanRefinement, PlansWithoutMovableSwitchPointsAreUnchanged) {
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  // Drive only.
  MultiModalPlan drive;
  drive.segments = {
      segment(*w, SegmentMode::kGround, {core::Vec3(-3.5, -3.5, 0), core::Vec3(-3.5, 0.0, 0)})};
  drive.computeTotals();
  const auto drive_before = drive.segments;
  EXPECT_EQ(planning::refineModeSwitches(w->ctx, drive), 0);
  EXPECT_EQ(drive.segments[0].waypoints, drive_before[0].waypoints);
  // Morph at the start and fly: the take-off is the query's start, not on a drive.
  const core::Vec3 a(1.5, 2.6, 0.0), b(1.5, 1.0, 0.0);
  MultiModalPlan hop;
  hop.segments = {morph(*w, a, LocomotionMode::kAir),
                  segment(*w, SegmentMode::kAir, planning::ropeFlight(w->ctx, a, b))};
  hop.computeTotals();
  const auto hop_before = hop.segments;
  EXPECT_EQ(planning::refineModeSwitches(w->ctx, hop), 0);
  EXPECT_EQ(hop.segments[1].waypoints, hop_before[1].waypoints);
  EXPECT_EQ(hop.energyTotal(), hop_before[0].energy_j + hop_before[1].energy_j);
}

}  // namespace
