// FlightTrajectory and its double-S law against the closed forms and finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "control/flight_trajectory.hpp"

using namespace morphnav;
using control::DoubleS;
using control::FlightTrajectory;
using control::TrajectoryLimits;

namespace {

// Samples the law at 1 ms and checks the limits, the end states and that s, v, a are each the
// integral of the next (finite differences), so the law is continuous up to the acceleration.
void checkLaw(const DoubleS& d, double vmax, double amax, double jmax) {
  const double T = d.duration(), h = 1e-3;
  double s0, v0, a0;
  d.evaluate(0.0, s0, v0, a0);
  EXPECT_NEAR(s0, 0.0, 1e-12);
  EXPECT_NEAR(v0, d.v0, 1e-9);
  EXPECT_NEAR(a0, 0.0, 1e-9);
  double prev_s = s0, prev_v = v0, prev_a = a0;
  for (double t = h; t <= T + 1e-12; t += h) {
    double s, v, a;
    d.evaluate(t, s, v, a);
    ASSERT_GE(s, prev_s - 1e-12) << t;
    ASSERT_GE(v, -1e-9) << t;
    ASSERT_LE(v, vmax + 1e-9) << t;
    ASSERT_LE(std::abs(a), amax + 1e-9) << t;
    ASSERT_NEAR((s - prev_s) / h, 0.5 * (v + prev_v), 1e-4) << t;
    ASSERT_NEAR((v - prev_v) / h, 0.5 * (a + prev_a), 5e-3) << t;
    ASSERT_LE(std::abs(a - prev_a) / h, jmax * (1 + 1e-6) + 1e-9) << t;
    prev_s = s, prev_v = v, prev_a = a;
  }
  double s, v, a;
  d.evaluate(T, s, v, a);
  EXPECT_NEAR(s, d.length, 1e-9);
  EXPECT_NEAR(v, d.v1, 1e-6);
  EXPECT_NEAR(a, 0.0, 1e-6);
}

double distanceToPolyline(const core::Vec3& p, const std::vector<core::Vec3>& w) {
  double d = 1e9;
  for (std::size_t i = 1; i < w.size(); ++i)
    d = std::min(d, core::distanceToSegment(p, w[i - 1], w[i]));
  return d;
}

}  // namespace

TEST(DoubleS, LongMoveReachesEveryLimitWithTheClosedFormDuration) {
  const double L = 10.0, v = 1.0, a = 1.5, j = 5.0;
  const DoubleS d = DoubleS::restToRest(L, v, a, j);
  EXPECT_DOUBLE_EQ(d.peak_speed, v);
  EXPECT_DOUBLE_EQ(d.accel_peak, a);
  EXPECT_NEAR(d.duration(), L / v + v / a + a / j, 1e-12);  // sec. 3.4 for v j >= a^2
  checkLaw(d, v, a, j);
}

TEST(DoubleS, ShortMovesStayBelowTheLimitsTheyCannotReach) {
  // Acceleration limit reached, speed not: v_lim = a (Ta - Tj) < v.
  const DoubleS mid = DoubleS::restToRest(0.8, 2.0, 1.0, 5.0);
  EXPECT_DOUBLE_EQ(mid.accel_peak, 1.0);
  EXPECT_LT(mid.peak_speed, 2.0);
  EXPECT_DOUBLE_EQ(mid.tv, 0.0);
  checkLaw(mid, 2.0, 1.0, 5.0);
  // Neither: triangular acceleration, L = 2 j Tj^3.
  const DoubleS tiny = DoubleS::restToRest(0.01, 2.0, 1.5, 5.0);
  EXPECT_LT(tiny.accel_peak, 1.5);
  EXPECT_NEAR(2.0 * 5.0 * std::pow(tiny.tj1, 3), 0.01, 3e-4);  // a lowered in 1 % steps
  checkLaw(tiny, 2.0, 1.5, 5.0);
  // Speed limit reached before the acceleration limit (v j < a^2).
  const DoubleS slow = DoubleS::restToRest(3.0, 0.2, 1.5, 5.0);
  EXPECT_NEAR(slow.peak_speed, 0.2, 1e-12);
  EXPECT_LT(slow.accel_peak, 1.5);
  checkLaw(slow, 0.2, 1.5, 5.0);
}

TEST(DoubleS, BetweenAnyReachableBoundarySpeeds) {
  // Random lengths, limits and boundary speeds (a fixed LCG: the same cases every run). Every
  // feasible pair gives a continuous law that meets its limits and ends at v1; an infeasible one
  // ends at the speed reachable, which reachableSpeed() predicts when it accelerates.
  std::uint64_t x = 12345;
  const auto u = [&](double lo, double hi) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(x >> 11) / 9007199254740992.0;
  };
  int feasible = 0;
  for (int i = 0; i < 400; ++i) {
    const double L = u(0.02, 5.0), vmax = u(0.2, 2.0), a = u(0.3, 2.0), j = u(0.5, 10.0);
    const double v0 = u(0.0, vmax), v1 = u(0.0, vmax);
    SCOPED_TRACE(testing::Message() << "L " << L << " v0 " << v0 << " v1 " << v1 << " vmax " << vmax
                                    << " a " << a << " j " << j);
    const DoubleS d = DoubleS::plan(L, v0, v1, vmax, a, j);
    if (DoubleS::feasible(L, v0, v1, a, j)) {
      ++feasible;
      EXPECT_DOUBLE_EQ(d.v1, v1);
    } else if (v1 > v0) {
      EXPECT_LT(d.v1, v1);
      EXPECT_NEAR(d.v1, DoubleS::reachableSpeed(L / 0.99, v0, vmax, a, j), 1e-6);
    }
    checkLaw(d, vmax, a, j);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(feasible, 200);
}

TEST(DoubleS, RefusesImpossibleLimits) {
  EXPECT_THROW(DoubleS::restToRest(-1.0, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(DoubleS::restToRest(1.0, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(DoubleS::restToRest(NAN, 1, 1, 1), std::invalid_argument);
  EXPECT_EQ(DoubleS::restToRest(0.0, 1, 1, 1).duration(), 0.0);
}

// Samples a trajectory at 1 ms: within the limits, within `deviation` of the polyline, and the
// velocity the derivative of the position (arcs and lines join without jumps).
void checkTrajectory(const FlightTrajectory& traj, const std::vector<core::Vec3>& w,
                     const TrajectoryLimits& lim, double deviation) {
  const double h = 1e-3;
  core::Vec3 prev = traj.at(0.0).position;
  EXPECT_LT((prev - w.front()).norm(), 1e-12);
  for (double t = h; t <= traj.duration(); t += h) {
    const auto st = traj.at(t);
    ASSERT_LE(distanceToPolyline(st.position, w), deviation + 1e-9) << t;
    ASSERT_LE(st.velocity.head<2>().norm(), lim.speed_xy + 1e-9) << t;
    ASSERT_LE(st.velocity.z(), lim.climb_rate + 1e-9) << t;
    ASSERT_GE(st.velocity.z(), -lim.descent_rate - 1e-9) << t;
    ASSERT_LE(st.acceleration.head<2>().norm(), lim.accel_xy + 1e-9) << t;
    ASSERT_LE(std::abs(st.acceleration.z()), lim.accel_z + 1e-9) << t;
    const core::Vec3 mid = traj.at(t - 0.5 * h).velocity;
    ASSERT_LT(((st.position - prev) / h - mid).norm(), 2e-3) << t;
    prev = st.position;
  }
  const auto end = traj.at(traj.duration());
  EXPECT_LT((end.position - w.back()).norm(), 1e-9);
  EXPECT_LT(end.velocity.norm(), 1e-6);
}

TEST(FlightTrajectory, RoundsCornersWithinTheDeviationAndSlowsForThem) {
  // Square corners at (4, 0) and (4, 2), a 5-degree kink at (6, 2).
  const std::vector<core::Vec3> w = {
      {0, 0, 1.5}, {4, 0, 1.5}, {4, 2, 1.5}, {6, 2, 1.5}, {8, 2 + 2 * std::tan(0.087), 1.5}};
  const TrajectoryLimits lim;
  const FlightTrajectory traj(w, lim, 0.03);
  // 90 degrees: R (1 / cos 45 - 1) = 0.03, flown at sqrt(a R).
  const double r = 0.03 / (1.0 / std::cos(M_PI / 4) - 1.0);
  EXPECT_NEAR(traj.cornerRadii()[1], r, 1e-12);
  EXPECT_NEAR(traj.junctionSpeeds()[1], std::sqrt(lim.accel_xy * r), 1e-9);
  EXPECT_NEAR(traj.maxDeviation(), 0.03, 1e-12);
  // The kink: its arc takes half of the 2 m segments, R = 1 / tan(2.5 deg), flown at speed.
  EXPECT_NEAR(traj.cornerRadii()[3], 1.0 / std::tan(0.0435), 1e-9);
  EXPECT_NEAR(traj.junctionSpeeds()[3], lim.speed_xy, 1e-9);
  checkTrajectory(traj, w, lim, 0.03);
  double vmax = 0.0;
  for (double t = 0.0; t <= traj.duration(); t += 0.01)
    vmax = std::max(vmax, traj.at(t).velocity.norm());
  EXPECT_NEAR(vmax, lim.speed_xy, 1e-3);
  // The closest approach to the corner is the arc's middle, at the deviation.
  double closest = 1e9;
  for (double t = 0.0; t <= traj.duration(); t += 1e-3)
    closest = std::min(closest, (traj.at(t).position - w[1]).norm());
  EXPECT_NEAR(closest, 0.03, 1e-4);
  EXPECT_DOUBLE_EQ(traj.at(traj.duration() + 5).velocity.norm(), 0.0);
}

TEST(FlightTrajectory, EachSegmentKeepsItsOwnLimitsThroughAClimbIntoALevelLeg) {
  const std::vector<core::Vec3> w = {{0, 0, 1}, {1, 0, 2}, {4, 0, 2}};
  const TrajectoryLimits lim;
  const FlightTrajectory traj(w, lim, 0.03);
  const double nominal = std::sqrt(2.0) / (0.75 / std::sqrt(0.5)) + 3.0 / 1.0;
  EXPECT_NEAR(traj.nominalDuration(), nominal, 1e-9);
  EXPECT_GT(traj.duration(), nominal);
  checkTrajectory(traj, w, lim, 0.03);
  const FlightTrajectory sharp(w, lim, 0.0);  // no rounding allowed: a stop at the corner
  EXPECT_DOUBLE_EQ(sharp.junctionSpeeds()[1], 0.0);
  EXPECT_GT(sharp.duration(), traj.duration());
  checkTrajectory(sharp, w, lim, 1e-9);
}

TEST(FlightTrajectory, AnArcSteeperThanBothSegmentsKeepsTheDescentRate) {
  // Down at 6 degrees, then back at 6 degrees: the 168-degree arc points straight down midway.
  const std::vector<core::Vec3> w = {{0, 0, 2}, {1, 0, 1.9}, {0, 0, 1.8}};
  const TrajectoryLimits lim;
  checkTrajectory(FlightTrajectory(w, lim, 0.03), w, lim, 0.03);
}

TEST(FlightTrajectory, TurningBackStopsAtTheCorner) {
  const std::vector<core::Vec3> w = {{0, 0, 1}, {1, 0, 1}, {0, 0, 1}};
  const FlightTrajectory traj(w, TrajectoryLimits{}, 0.03);
  EXPECT_DOUBLE_EQ(traj.junctionSpeeds()[1], 0.0);
  double far = 0.0;
  for (double t = 0.0; t <= traj.duration(); t += 1e-3)
    far = std::max(far, traj.at(t).position.x());
  EXPECT_NEAR(far, 1.0, 1e-9);
  checkTrajectory(traj, w, TrajectoryLimits{}, 1e-9);
}

TEST(FlightTrajectory, VerticalLegsUseTheClimbAndDescentRates) {
  const TrajectoryLimits lim;
  const FlightTrajectory up({{0, 0, 0.5}, {0, 0, 3.5}}, lim);
  const FlightTrajectory down({{0, 0, 3.5}, {0, 0, 0.5}}, lim);
  double vup = 0.0, vdown = 0.0;
  for (double t = 0.0; t <= up.duration(); t += 0.01)
    vup = std::max(vup, up.at(t).velocity.z());
  for (double t = 0.0; t <= down.duration(); t += 0.01)
    vdown = std::max(vdown, -down.at(t).velocity.z());
  EXPECT_NEAR(vup, lim.climb_rate, 1e-3);
  EXPECT_NEAR(vdown, lim.descent_rate, 1e-3);
  // A diagonal descent: the vertical share limits it.
  const FlightTrajectory diag({{0, 0, 2.0}, {1, 0, 1.0}}, lim);
  for (double t = 0.0; t <= diag.duration(); t += 0.01) {
    EXPECT_LE(-diag.at(t).velocity.z(), lim.descent_rate + 1e-9);
    EXPECT_LE(diag.at(t).velocity.head<2>().norm(), lim.speed_xy + 1e-9);
  }
}

TEST(FlightTrajectory, OnePointIsAStandStill) {
  const FlightTrajectory t({{1, 2, 3}, {1, 2, 3}}, TrajectoryLimits{});
  EXPECT_EQ(t.duration(), 0.0);
  EXPECT_EQ(t.at(1.0).position, core::Vec3(1, 2, 3));
  EXPECT_THROW(FlightTrajectory({}, TrajectoryLimits{}), std::invalid_argument);
  EXPECT_THROW(FlightTrajectory({{0, 0, NAN}}, TrajectoryLimits{}), std::invalid_argument);
}
