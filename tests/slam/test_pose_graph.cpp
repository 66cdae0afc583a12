// SE(3) pose graph: exact recovery, loop closure against drift, robust outliers, gravity
// priors, gauge, incremental use, cost.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "slam/pose_graph.hpp"

using namespace morphnav;
using slam::PoseGraph;
using Info = Eigen::Matrix<double, 6, 6>;

namespace {

double angleBetween(const core::Quat& a, const core::Quat& b) {
  return a.angularDistance(b);
}

// Circle of n nodes, radius r, heading along the tangent (yaw = angle + pi/2).
std::vector<core::Pose3> circle(int n, double r) {
  std::vector<core::Pose3> out;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    out.push_back(core::Pose3::fromXyzYaw(r * std::cos(a), r * std::sin(a), 0.0, a + M_PI / 2));
  }
  return out;
}

double rmsPositionError(const PoseGraph& g, const std::vector<core::Pose3>& truth) {
  double s = 0.0;
  for (int k = 0; k < g.size(); ++k)
    s += (g.pose(k).position - truth[k].position).squaredNorm();
  return std::sqrt(s / g.size());
}

// Odometry with a systematic bias (1 cm forward, 0.01 rad yaw per step): dead reckoning drifts.
const core::Pose3 kBias = core::Pose3::fromXyzYaw(0.01, 0.0, 0.0, 0.01);
const Info kInfo = 100.0 * Info::Identity();  // sigma 0.1 m / 0.1 rad

// Nodes initialised by dead reckoning from truth[0]; odometry k -> k+1 biased; plus (if
// loop) the true loop edge n-1 -> 0.
void buildDriftingLoop(PoseGraph& g, const std::vector<core::Pose3>& truth, bool loop,
                       const Info& info = kInfo) {
  core::Pose3 dr = truth[0];
  g.addNode(dr);
  for (std::size_t k = 0; k + 1 < truth.size(); ++k) {
    const core::Pose3 meas = truth[k].inverse() * truth[k + 1] * kBias;
    dr = dr * meas;
    const int id = g.addNode(dr);
    g.addEdge(id - 1, id, meas, info, false);
  }
  if (loop) {
    g.addEdge(g.size() - 1, 0, truth.back().inverse() * truth.front(), info, false);
  }
}

}  // namespace

TEST(PoseGraph, ExactRecoveryFromConsistentEdges) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<core::Pose3> truth;
  for (int k = 0; k < 8; ++k) {
    truth.push_back({core::Vec3(3 * u(rng), 3 * u(rng), u(rng)),
                     core::quatFromRpy(0.5 * u(rng), 0.5 * u(rng), 3 * u(rng))});
  }
  PoseGraph g;
  for (int k = 0; k < 8; ++k) {
    core::Pose3 init = truth[k];
    if (k > 0) {
      init.position += 0.2 * core::Vec3(u(rng), u(rng), u(rng));
      init.orientation =
          init.orientation * core::quatFromRpy(0.1 * u(rng), 0.1 * u(rng), 0.2 * u(rng));
    }
    g.addNode(init);
  }
  g.setFixed(0);
  for (int k = 0; k + 1 < 8; ++k)
    g.addEdge(k, k + 1, truth[k].inverse() * truth[k + 1], kInfo, false);
  for (auto [a, b] : {std::pair{0, 4}, {2, 7}, {1, 5}}) {
    g.addEdge(a, b, truth[a].inverse() * truth[b], kInfo, true);
  }
  const auto s = g.optimize();
  EXPECT_TRUE(s.converged);
  EXPECT_GT(s.initial_cost, 1.0);
  EXPECT_LT(s.final_cost, 1e-12);
  for (int k = 0; k < 8; ++k) {
    EXPECT_LT((g.pose(k).position - truth[k].position).norm(), 1e-6) << k;
    EXPECT_LT(angleBetween(g.pose(k).orientation, truth[k].orientation), 1e-6) << k;
  }
  EXPECT_TRUE(g.outlierEdges(1e-6).empty());
}

TEST(PoseGraph, Chi2UsesFullInformation) {
  // One edge, measurement identity, node 1 at (0.1, 0.2, 0): e = (0.1, 0.2, 0, 0, 0, 0).
  // Information with an x-y coupling: chi2 = 4 (0.1)^2 + 2*2*0.1*0.2 + 3 (0.2)^2 = 0.24.
  PoseGraph g;
  g.addNode({});
  g.addNode({core::Vec3(0.1, 0.2, 0.0), core::Quat::Identity()});
  Info info = Info::Identity();
  info(0, 0) = 4;
  info(1, 1) = 3;
  info(0, 1) = info(1, 0) = 2;
  const int e = g.addEdge(0, 1, {}, info, false);
  EXPECT_NEAR(g.edgeChi2(e), 0.24, 1e-12);
  Info bad = info;
  bad(0, 1) = 5;  // not symmetric
  EXPECT_THROW(g.addEdge(0, 1, {}, bad, false), std::invalid_argument);
  EXPECT_THROW(g.addEdge(0, 2, {}, info, false), std::invalid_argument);
  EXPECT_THROW(g.addEdge(1, 1, {}, info, false), std::invalid_argument);
}

TEST(PoseGraph, LoopClosureRemovesDrift) {
  const auto truth = circle(40, 5.0);
  PoseGraph g;
  buildDriftingLoop(g, truth, true);
  const double before = rmsPositionError(g, truth);
  const double end_before = (g.pose(39).position - truth[39].position).norm();
  const auto s = g.optimize();
  const double after = rmsPositionError(g, truth);
  std::printf(
      "[loop] rms position error: dead reckoning %.4f m -> optimised %.4f m (x%.1f); "
      "last node %.4f m -> %.4f m; %d iterations\n",
      before, after, before / after, end_before, (g.pose(39).position - truth[39].position).norm(),
      s.iterations);
  EXPECT_TRUE(s.converged);
  // Measured: 1.19 m -> 0.088 m (factor 13.6); the last node 1.88 m -> 0.007 m.
  EXPECT_GT(before, 1.0);  // the bias really drifts
  EXPECT_LT(after, 0.1);
  EXPECT_GT(before / after, 10.0);
  EXPECT_LT((g.pose(0).position - truth[0].position).norm(), 1e-12);  // gauge: node 0 held
}

TEST(PoseGraph, RobustOutlierIsFlaggedAndDoesNotPull) {
  const auto truth = circle(40, 5.0);
  // Odometry of 1 cm / 0.01 rad: the pull of a Cauchy-weighted edge falls as 1/distance
  // whatever its information, while the graph's stiffness grows with the information.
  const Info info = 1e4 * Info::Identity();
  PoseGraph clean, dirty;
  buildDriftingLoop(clean, truth, true, info);
  buildDriftingLoop(dirty, truth, true, info);
  // A false loop closure between nodes 5 and 25: 2 m, 1 m and 0.5 rad off.
  const core::Pose3 wrong =
      truth[5].inverse() * truth[25] * core::Pose3::fromXyzYaw(2.0, 1.0, 0.0, 0.5);
  const int bad = dirty.addEdge(5, 25, wrong, info, true);
  clean.optimize();
  dirty.optimize();
  double max_shift = 0.0;
  for (int k = 0; k < clean.size(); ++k) {
    max_shift = std::max(max_shift, (clean.pose(k).position - dirty.pose(k).position).norm());
  }
  std::printf("[outlier] chi2 of the false edge %.1f; max pull on the graph %.4f m\n",
              dirty.edgeChi2(bad), max_shift);
  const auto outliers = dirty.outlierEdges(12.59);  // 95 % chi2, 6 dof
  ASSERT_EQ(outliers.size(), 1u);
  EXPECT_EQ(outliers[0], bad);
  EXPECT_LT(max_shift, 0.05);
  // Without the robust loss the same edge does pull the graph by decimetres.
  PoseGraph naive;
  buildDriftingLoop(naive, truth, true, info);
  naive.addEdge(5, 25, wrong, info, false);
  naive.optimize();
  double naive_shift = 0.0;
  for (int k = 0; k < clean.size(); ++k) {
    naive_shift = std::max(naive_shift, (clean.pose(k).position - naive.pose(k).position).norm());
  }
  EXPECT_GT(naive_shift, 0.2);
}

TEST(PoseGraph, GravityPriorsLevelTiltedChain) {
  // True chain: level, yaws 0, 0.4, 0.8, ...; the initial poses are the whole chain tilted by
  // W = Ry(-0.15) Rx(0.2) (world axes), so the edges are all satisfied and only gravity says
  // the chain is tilted. The solution set is {Rz(alpha) truth}: level, the yaw differences
  // of the edges, and a common yaw offset alpha that the priors cannot see.
  const core::Quat w = core::Quat(Eigen::AngleAxisd(-0.15, core::Vec3::UnitY())) *
                       core::Quat(Eigen::AngleAxisd(0.2, core::Vec3::UnitX()));
  std::vector<core::Pose3> truth;
  for (int k = 0; k < 6; ++k) {
    truth.push_back(core::Pose3::fromXyzYaw(1.0 * k, 0.3 * k * k, 0.0, 0.4 * k));
  }
  PoseGraph g;
  for (const auto& t : truth)
    g.addNode({w * t.position, w * t.orientation});
  for (int k = 0; k + 1 < 6; ++k)
    g.addEdge(k, k + 1, truth[k].inverse() * truth[k + 1], kInfo, false);
  for (int k = 0; k < 6; ++k)
    g.addGravityPrior(k, core::Vec3::UnitZ(), 0.01);
  const double tilt_before = core::rpyOf(g.pose(3).orientation).head<2>().norm();
  const auto s = g.optimize();
  EXPECT_TRUE(s.converged);
  EXPECT_GT(tilt_before, 0.1);
  // Node 0 keeps the roll-pitch-yaw heading it started with (the yaw gauge); the edges carry
  // the true heading differences (0.4 rad per node) to the others.
  const double yaw0 = core::yawOf(w * truth[0].orientation);
  for (int k = 0; k < 6; ++k) {
    const core::Vec3 rpy = core::rpyOf(g.pose(k).orientation);
    EXPECT_LT(std::abs(rpy.x()), 1e-6) << k;
    EXPECT_LT(std::abs(rpy.y()), 1e-6) << k;
    EXPECT_NEAR(core::angleDiff(g.pose(k).yaw(), yaw0 + 0.4 * k), 0.0, 1e-6) << k;
  }
  // Node 0's position is held (gauge), so the levelled chain hangs from it.
  EXPECT_LT((g.pose(0).position - w * truth[0].position).norm(), 1e-12);
}

TEST(PoseGraph, FixedNodeStaysPut) {
  const auto truth = circle(20, 3.0);
  PoseGraph g;
  buildDriftingLoop(g, truth, true);
  const core::Pose3 before = g.pose(7);
  g.setFixed(7);
  g.optimize();
  EXPECT_EQ(g.pose(7).position, before.position);
  EXPECT_EQ(g.pose(7).orientation.coeffs(), before.orientation.coeffs());
  EXPECT_GT((g.pose(0).position - truth[0].position).norm(), 1e-3);  // node 0 was free
}

TEST(PoseGraph, IncrementalEqualsBatch) {
  const auto truth = circle(30, 4.0);
  PoseGraph batch;
  buildDriftingLoop(batch, truth, true);
  batch.optimize();

  PoseGraph inc;
  core::Pose3 dr = truth[0];
  inc.addNode(dr);
  for (int k = 0; k + 1 < 30; ++k) {
    const core::Pose3 meas = truth[k].inverse() * truth[k + 1] * kBias;
    dr = inc.pose(k) * meas;  // initialise from the current (optimised) estimate
    inc.addNode(dr);
    inc.addEdge(k, k + 1, meas, kInfo, false);
    if (k == 14) inc.optimize();  // a solve in the middle changes nothing (no loop yet)
  }
  inc.addEdge(29, 0, truth[29].inverse() * truth[0], kInfo, false);
  inc.optimize();
  for (int k = 0; k < 30; ++k) {
    EXPECT_LT((inc.pose(k).position - batch.pose(k).position).norm(), 1e-6) << k;
  }
}

TEST(PoseGraphTiming, CircleWithLoops) {
  for (int n : {100, 1000}) {
    const auto truth = circle(n, 0.05 * n);
    std::mt19937 rng(11);
    std::normal_distribution<double> nt(0.0, 0.01), nr(0.0, 0.5 * M_PI / 180);
    PoseGraph g;
    core::Pose3 dr = truth[0];
    g.addNode(dr);
    for (int k = 0; k + 1 < n; ++k) {
      const core::Pose3 noise{core::Vec3(nt(rng), nt(rng), nt(rng)),
                              core::quatFromRpy(nr(rng), nr(rng), nr(rng))};
      const core::Pose3 meas = truth[k].inverse() * truth[k + 1] * noise;
      dr = dr * meas;
      g.addNode(dr);
      g.addEdge(k, k + 1, meas, 1e4 * Info::Identity(), false);
    }
    for (int k = 10; k < n; k += 10) {
      g.addEdge(k, 0, truth[k].inverse() * truth[0], 1e4 * Info::Identity(), true);
    }
    const double before = rmsPositionError(g, truth);
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = g.optimize();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // A second solve from the converged state: the cost of re-optimising after a small change.
    const auto t1 = std::chrono::steady_clock::now();
    g.optimize();
    const double ms2 =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    std::printf(
        "[timing] %d nodes, %d edges: optimise %.1f ms (%d iterations), re-solve %.1f "
        "ms; rms error %.3f -> %.3f m\n",
        n, g.edgeCount(), ms, s.iterations, ms2, before, rmsPositionError(g, truth));
    EXPECT_TRUE(s.converged);
    EXPECT_LT(rmsPositionError(g, truth), before);
  }
}
