// Trajectory evaluation (TUM benchmark definitions) against hand-computed values.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/trajectory_eval.hpp"

using namespace morphnav;
using slam::RpeUnit;
using slam::Trajectory;

namespace {

constexpr double kTol = 1e-9;

slam::StampedPose sp(double t, double x, double y, double z, double yaw = 0.0) {
  return {t, core::Pose3::fromXyzYaw(x, y, z, yaw)};
}

// A square of side 2 at z = 0 plus an apex (1, 1, 1), t = 0..4 s.
Trajectory squareGroundTruth() {
  return {sp(0, 0, 0, 0), sp(1, 2, 0, 0), sp(2, 2, 2, 0), sp(3, 0, 2, 0), sp(4, 1, 1, 1)};
}

// The ground truth with z perturbations +h, -h, +h, -h on the corners (apex untouched), then
// written in a frame rotated by +90 deg about z and shifted by c = (5, -3, 2):
// est = Rz(90) p + c, Rz(90) (x, y, z) = (-y, x, z). Stamps jittered by < 0.02 s.
//   p0 = (0, 0, 0.1)  -> ( 0, 0, 0.1) + c = (5, -3, 2.1)
//   p1 = (2, 0,-0.1)  -> ( 0, 2,-0.1) + c = (5, -1, 1.9)
//   p2 = (2, 2, 0.1)  -> (-2, 2, 0.1) + c = (3, -1, 2.1)
//   p3 = (0, 2,-0.1)  -> (-2, 0,-0.1) + c = (3, -3, 1.9)
//   p4 = (1, 1, 1)    -> (-1, 1, 1)   + c = (4, -2, 3)
// The perturbations e_k sum to zero and sum_k g_k e_k^T = 0 (alternating signs around the
// square), so the cross-covariance equals the unperturbed one: the best rotation is exactly
// Rz(-90), t = -Rz(-90) c = (3, 5, -2), and the per-pair errors are 0.1, 0.1, 0.1, 0.1, 0.
Trajectory rotatedPerturbedEstimate() {
  return {sp(0.005, 5, -3, 2.1, 0.3), sp(1.0, 5, -1, 1.9, -1.0), sp(1.99, 3, -1, 2.1, 2.0),
          sp(3.01, 3, -3, 1.9, 0.0), sp(4.0, 4, -2, 3, 1.5)};
}

Trajectory transformed(const Trajectory& traj, const core::Pose3& t) {
  Trajectory out = traj;
  for (auto& s : out)
    s.pose = t * s.pose;
  return out;
}

}  // namespace

TEST(TrajectoryEval, AteNeedsRotationToAlign) {
  const auto ate = slam::computeAte(rotatedPerturbedEstimate(), squareGroundTruth());
  const double h = 0.1;
  EXPECT_EQ(ate.pairs, 5u);
  EXPECT_NEAR(ate.error_m.rmse, h * std::sqrt(0.8), kTol);  // sqrt(4 h^2 / 5)
  EXPECT_NEAR(ate.error_m.mean, 0.8 * h, kTol);             // 4 h / 5
  EXPECT_NEAR(ate.error_m.median, h, kTol);
  EXPECT_NEAR(ate.error_m.std, 0.4 * h, kTol);  // sqrt(0.8 h^2 - (0.8 h)^2)
  EXPECT_NEAR(ate.error_m.min, 0.0, kTol);
  EXPECT_NEAR(ate.error_m.max, h, kTol);
  EXPECT_NEAR(ate.alignment.yaw(), -M_PI / 2, kTol);
  EXPECT_NEAR((ate.alignment.position - core::Vec3(3, 5, -2)).norm(), 0.0, kTol);
  // Proper rotation about z only.
  EXPECT_NEAR((ate.alignment.orientation * core::Vec3::UnitZ() - core::Vec3::UnitZ()).norm(), 0.0,
              kTol);
}

TEST(TrajectoryEval, IdenticalTrajectoriesGiveZero) {
  const auto gt = squareGroundTruth();
  const auto ev = slam::evaluateTrajectory(gt, gt);
  EXPECT_EQ(ev.pairs, 5u);
  EXPECT_NEAR(ev.ate.error_m.rmse, 0.0, kTol);
  EXPECT_NEAR(ev.ate.error_m.max, 0.0, kTol);
  EXPECT_GT(ev.rpe_1m.trans_m.count, 0u);
  EXPECT_NEAR(ev.rpe_1m.trans_m.max, 0.0, kTol);
  EXPECT_NEAR(ev.rpe_1m.rot_rad.max, 0.0, kTol);
  EXPECT_NEAR(ev.rpe_1s.trans_m.max, 0.0, kTol);
}

TEST(TrajectoryEval, RigidTransformOfEstimateChangesNothing) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  Trajectory gt, est;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    gt.push_back(sp(t, std::cos(t), std::sin(2 * t), 0.3 * t, 0.5 * t));
    auto e = gt.back();
    e.pose.position += core::Vec3(noise(rng), noise(rng), noise(rng));
    e.pose.orientation = e.pose.orientation * core::quatFromRpy(noise(rng), noise(rng), noise(rng));
    est.push_back(e);
  }
  const auto base = slam::evaluateTrajectory(est, gt);
  ASSERT_GT(base.ate.error_m.rmse, 0.01);
  for (int trial = 0; trial < 5; ++trial) {
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    const core::Pose3 t{core::Vec3(u(rng), u(rng), u(rng)),
                        core::quatFromRpy(u(rng), u(rng), u(rng))};
    const auto moved = slam::evaluateTrajectory(transformed(est, t), gt);
    EXPECT_NEAR(moved.ate.error_m.rmse, base.ate.error_m.rmse, kTol);
    EXPECT_NEAR(moved.ate.error_m.max, base.ate.error_m.max, kTol);
    EXPECT_NEAR(moved.rpe_1m.trans_m.rmse, base.rpe_1m.trans_m.rmse, kTol);
    EXPECT_NEAR(moved.rpe_1s.rot_rad.rmse, base.rpe_1s.rot_rad.rmse, kTol);
  }
}

// Ground truth: x = 0..4 m in 1 m steps, stamps 0, 0.5, ..., 2 s, identity orientation.
// Estimate: x = 0, 1.1, 2.0, 3.3, 4.0, with est_2 yawed by theta = 0.1 rad.
TEST(TrajectoryEval, RpeMatchesHandComputation) {
  const double th = 0.1;
  const Trajectory gt = {sp(0, 0, 0, 0), sp(0.5, 1, 0, 0), sp(1.0, 2, 0, 0), sp(1.5, 3, 0, 0),
                         sp(2.0, 4, 0, 0)};
  const Trajectory est = {sp(0, 0, 0, 0), sp(0.5, 1.1, 0, 0), sp(1.0, 2.0, 0, 0, th),
                          sp(1.5, 3.3, 0, 0), sp(2.0, 4.0, 0, 0)};
  // Per 1 m: pairs (0,1) (1,2) (2,3) (3,4); E = T(-1,0,0) * est_i^-1 est_j.
  //  (0,1): (0.1, 0, 0)                       trans 0.1, rot 0
  //  (1,2): (-0.1, 0, 0), Rz(th)               trans 0.1, rot th
  //  (2,3): (1.3 cos th - 1, -1.3 sin th, 0)   trans a = sqrt(2.69 - 2.6 cos th), rot th
  //  (3,4): (-0.3, 0, 0)                       trans 0.3, rot 0
  const double a = std::sqrt(2.69 - 2.6 * std::cos(th));
  const auto m = slam::computeRpe(est, gt, 1.0, RpeUnit::kMetres);
  ASSERT_EQ(m.trans_m.count, 4u);
  EXPECT_NEAR(m.trans_m.rmse, std::sqrt((0.01 + 0.01 + a * a + 0.09) / 4), kTol);
  EXPECT_NEAR(m.trans_m.mean, (0.5 + a) / 4, kTol);
  EXPECT_NEAR(m.trans_m.median, 0.2, kTol);  // sorted 0.1 0.1 0.3 a(0.32)
  EXPECT_NEAR(m.trans_m.max, a, kTol);
  EXPECT_NEAR(m.rot_rad.rmse, th / std::sqrt(2.0), kTol);
  EXPECT_NEAR(m.rot_rad.mean, th / 2, kTol);
  EXPECT_NEAR(m.rot_rad.median, th / 2, kTol);
  EXPECT_NEAR(m.rot_rad.max, th, kTol);

  // Per 1 s: pairs (0,2) (1,3) (2,4); gt relative motion T(2,0,0).
  //  (0,2): (0,0,0), Rz(th)                    trans 0, rot th
  //  (1,3): (0.2, 0, 0)                        trans 0.2, rot 0
  //  (2,4): (2 cos th - 2, -2 sin th, 0)       trans 4 sin(th/2), rot th
  const double b = 4.0 * std::sin(th / 2);
  const auto s = slam::computeRpe(est, gt, 1.0, RpeUnit::kSeconds);
  ASSERT_EQ(s.trans_m.count, 3u);
  EXPECT_NEAR(s.trans_m.rmse, std::sqrt((0.04 + b * b) / 3), kTol);
  EXPECT_NEAR(s.trans_m.mean, (0.2 + b) / 3, kTol);
  EXPECT_NEAR(s.trans_m.median, b, kTol);  // sorted 0, b(0.19992), 0.2
  EXPECT_NEAR(s.trans_m.max, 0.2, kTol);
  EXPECT_NEAR(s.trans_m.min, 0.0, kTol);
  EXPECT_NEAR(s.rot_rad.rmse, th * std::sqrt(2.0 / 3.0), kTol);
  EXPECT_NEAR(s.rot_rad.mean, 2 * th / 3, kTol);
  EXPECT_NEAR(s.rot_rad.median, th, kTol);
}

// Metres are measured along the full ground truth, including samples without an estimate.
// gt: (0,0) (0.5,0.5)* (0.8,0) (1.6,0) (2.4,0), * not in the estimate. Full path D at the
// associated samples: 0, 1.290, 2.090, 2.890 -> pairs (0,1), (1,3). (Along the associated
// samples only, D = 0, 0.8, 1.6, 2.4 would give (0,2), (1,3).) est_1 is off by 0.1 in y, so
// both pairs have translational error 0.1 (the other definition would give 0 and 0.1).
TEST(TrajectoryEval, RpeMetresFollowFullGroundTruthPath) {
  const Trajectory gt = {sp(0, 0, 0, 0), sp(0.5, 0.5, 0.5, 0), sp(1, 0.8, 0, 0), sp(2, 1.6, 0, 0),
                         sp(3, 2.4, 0, 0)};
  const Trajectory est = {sp(0, 0, 0, 0), sp(1, 0.8, 0.1, 0), sp(2, 1.6, 0, 0), sp(3, 2.4, 0, 0)};
  const auto m = slam::computeRpe(est, gt, 1.0, RpeUnit::kMetres);
  ASSERT_EQ(m.trans_m.count, 2u);
  EXPECT_NEAR(m.trans_m.mean, 0.1, kTol);
  EXPECT_NEAR(m.trans_m.min, 0.1, kTol);
  // A delta longer than the path: no pair, NaN statistics, no throw.
  const auto none = slam::computeRpe(est, gt, 10.0, RpeUnit::kMetres);
  EXPECT_EQ(none.trans_m.count, 0u);
  EXPECT_TRUE(std::isnan(none.trans_m.rmse));
}

TEST(TrajectoryEval, AssociationGreedyWithJitterAndGaps) {
  // gt every 0.1 s; the estimate has a duplicate near 0.10, a stamp far from any (0.25), and
  // a gap (nothing near 0.20, 0.40).
  Trajectory gt, est;
  for (int k = 0; k <= 5; ++k)
    gt.push_back(sp(0.1 * k, k, 0, 0));
  for (double t : {0.005, 0.098, 0.103, 0.25, 0.315, 0.519})
    est.push_back(sp(t, 0, 0, 0));
  const auto pairs = slam::associatePoses(est, gt, 0.02);
  // 0.098 beats 0.103 for gt 0.10 (|dt| 0.002 < 0.003); 0.103 then has no free partner.
  const std::vector<std::pair<std::size_t, std::size_t>> expected = {
      {0, 0}, {1, 1}, {4, 3}, {5, 5}};
  ASSERT_EQ(pairs.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(pairs[k].est, expected[k].first) << k;
    EXPECT_EQ(pairs[k].gt, expected[k].second) << k;
  }
  // Greedy by smallest |dt| overall: est 0.125 takes gt 0.12 (0.005) before est 0.11 could.
  const Trajectory gt2 = {sp(0.10, 0, 0, 0), sp(0.12, 0, 0, 0)};
  const Trajectory est2 = {sp(0.11, 0, 0, 0), sp(0.125, 0, 0, 0)};
  const auto p2 = slam::associatePoses(est2, gt2, 0.02);
  ASSERT_EQ(p2.size(), 2u);
  EXPECT_EQ(p2[0].est, 0u);
  EXPECT_EQ(p2[0].gt, 0u);
  EXPECT_EQ(p2[1].est, 1u);
  EXPECT_EQ(p2[1].gt, 1u);
  // |dt| == max_dt is accepted (binary-exact 2^-6).
  const Trajectory g3 = {sp(1.0, 0, 0, 0)};
  const Trajectory e3 = {sp(1.015625, 0, 0, 0)};
  EXPECT_EQ(slam::associatePoses(e3, g3, 0.015625).size(), 1u);
  EXPECT_EQ(slam::associatePoses(e3, g3, 0.0156).size(), 0u);
}

TEST(TrajectoryEval, JitteredStampsStillGiveHandAte) {
  // The rotated example with 3 extra estimate poses that have no ground truth near them.
  auto est = rotatedPerturbedEstimate();
  est.insert(est.begin() + 1, sp(0.5, 100, 100, 100));
  est.insert(est.begin() + 4, sp(2.5, -100, 0, 0));
  est.push_back(sp(4.5, 0, 0, 0));
  const auto ate = slam::computeAte(est, squareGroundTruth());
  EXPECT_EQ(ate.pairs, 5u);
  EXPECT_NEAR(ate.error_m.rmse, 0.1 * std::sqrt(0.8), kTol);
}

TEST(TrajectoryEval, BadInputThrows) {
  const auto gt = squareGroundTruth();
  auto nan_gt = gt;
  nan_gt[2].pose.position.y() = std::nan("");
  EXPECT_THROW(slam::computeAte(gt, nan_gt), slam::TrajectoryEvalError);
  auto unsorted = gt;
  std::swap(unsorted[1].stamp_s, unsorted[2].stamp_s);
  EXPECT_THROW(slam::computeAte(unsorted, gt), slam::TrajectoryEvalError);
  // Shifted by 0.5 s: no stamp pairs.
  EXPECT_THROW(slam::computeAte(transformed(gt, core::Pose3{}), Trajectory{sp(0.5, 0, 0, 0)}),
               slam::TrajectoryEvalError);
  const Trajectory two(gt.begin(), gt.begin() + 2);
  try {
    slam::computeAte(two, gt);
    FAIL() << "expected a throw";
  } catch (const slam::TrajectoryEvalError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(slam::computeRpe(gt, gt, 0.0, RpeUnit::kSeconds), slam::TrajectoryEvalError);
}
