// FlightTrajectory and its double-S law against the closed forms and finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "control/flight_trajectory.hpp"

using namespace morphnav;
using control::DoubleS;
using control::FlightTrajectory;
using control::TrajectoryLimits;

namespace {

// Samples the law at 1 ms and checks the limits, the end state and that s, v, a are each the
// integral of the next (finite differences), so the law is continuous up to the acceleration.
void checkLaw(const DoubleS& d, double vmax, double amax, double jmax) {
  const double T = d.duration(), h = 1e-3;
  double s0, v0, a0;
  d.evaluate(0.0, s0, v0, a0);
  EXPECT_DOUBLE_EQ(s0, 0.0);
  EXPECT_DOUBLE_EQ(v0, 0.0);
  double prev_s = 0.0, prev_v = 0.0, prev_a = 0.0;
  for (double t = h; t <= T + 1e-12; t += h) {
    double s, v, a;
    d.evaluate(t, s, v, a);
    EXPECT_GE(s, prev_s - 1e-12) << t;
    EXPECT_LE(v, vmax + 1e-9) << t;
    EXPECT_LE(std::abs(a), amax + 1e-9) << t;
    EXPECT_NEAR((s - prev_s) / h, 0.5 * (v + prev_v), 1e-4) << t;
    EXPECT_NEAR((v - prev_v) / h, 0.5 * (a + prev_a), 2e-3) << t;
    EXPECT_LE(std::abs(a - prev_a) / h, jmax * (1 + 1e-6)) << t;
    prev_s = s, prev_v = v, prev_a = a;
  }
  double s, v, a;
  d.evaluate(T, s, v, a);
  EXPECT_NEAR(s, d.length, 1e-9);
  EXPECT_NEAR(v, 0.0, 1e-9);
  EXPECT_NEAR(a, 0.0, 1e-9);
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
  EXPECT_DOUBLE_EQ(d.peak_accel, a);
  EXPECT_NEAR(d.duration(), L / v + v / a + a / j, 1e-12);  // sec. 3.4 for v j >= a^2
  checkLaw(d, v, a, j);
}

TEST(DoubleS, ShortMovesStayBelowTheLimitsTheyCannotReach) {
  // Acceleration limit reached, speed not: v_lim = a (Ta - Tj) < v.
  const DoubleS mid = DoubleS::restToRest(0.8, 2.0, 1.0, 5.0);
  EXPECT_DOUBLE_EQ(mid.peak_accel, 1.0);
  EXPECT_LT(mid.peak_speed, 2.0);
  EXPECT_DOUBLE_EQ(mid.tv, 0.0);
  checkLaw(mid, 2.0, 1.0, 5.0);
  // Neither: triangular acceleration, L = 2 j Tj^3.
  const DoubleS tiny = DoubleS::restToRest(0.01, 2.0, 1.5, 5.0);
  EXPECT_LT(tiny.peak_accel, 1.5);
  EXPECT_NEAR(2.0 * 5.0 * std::pow(tiny.tj, 3), 0.01, 1e-12);
  checkLaw(tiny, 2.0, 1.5, 5.0);
  // Speed limit reached before the acceleration limit (v j < a^2).
  const DoubleS slow = DoubleS::restToRest(3.0, 0.2, 1.5, 5.0);
  EXPECT_NEAR(slow.peak_speed, 0.2, 1e-12);
  EXPECT_LT(slow.peak_accel, 1.5);
  checkLaw(slow, 0.2, 1.5, 5.0);
}

TEST(DoubleS, RefusesImpossibleLimits) {
  EXPECT_THROW(DoubleS::restToRest(-1.0, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(DoubleS::restToRest(1.0, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(DoubleS::restToRest(NAN, 1, 1, 1), std::invalid_argument);
  EXPECT_EQ(DoubleS::restToRest(0.0, 1, 1, 1).duration(), 0.0);
}

TEST(FlightTrajectory, StaysOnThePathAndStopsAtCornersNotAtKinks) {
  // Climb-free square corner at (4, 0), a 5-degree kink at (6, 0).
  const std::vector<core::Vec3> w = {
      {0, 0, 1.5}, {4, 0, 1.5}, {4, 2, 1.5}, {6, 2, 1.5}, {8, 2 + 2 * std::tan(0.087), 1.5}};
  const TrajectoryLimits lim;
  const FlightTrajectory traj(w, lim);
  EXPECT_EQ(traj.stops(), (std::vector<std::size_t>{1, 2, 4}));
  EXPECT_NEAR(traj.length(), 4 + 2 + 2 + 2 / std::cos(0.087), 1e-9);
  double vmax = 0.0, min_v_at_kink = 1e9;
  for (double t = 0.0; t <= traj.duration(); t += 0.01) {
    const auto st = traj.at(t);
    EXPECT_LT(distanceToPolyline(st.position, w), 1e-9) << t;
    vmax = std::max(vmax, st.velocity.norm());
    EXPECT_LE(st.acceleration.norm(), lim.accel_xy + 1e-9);
    if ((st.position - w[3]).norm() < 0.02)
      min_v_at_kink = std::min(min_v_at_kink, st.velocity.norm());
  }
  EXPECT_NEAR(vmax, lim.speed_xy, 1e-3);
  EXPECT_GT(min_v_at_kink, 0.9);  // flown through at speed
  const double t_corner = traj.timeAtArcLength(4.0);
  EXPECT_LT(traj.at(t_corner).velocity.norm(), 0.02);
  EXPECT_NEAR((traj.at(traj.duration()).position - w.back()).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(traj.at(traj.duration() + 5).velocity.norm(), 0.0);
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
