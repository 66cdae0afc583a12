// SE(3) pose graph on Ceres, residuals as in Ceres' pose_graph_3d example, with one fix: the
// residual is whitened by S with S^T S = information (the example's L of I = L L^T gives
// r^T r = e^T L^T L e, which equals e^T I e only for a diagonal information).
//
// Cost of optimize() (Release, one thread, this 2-core machine shared with other builds, so
// an upper bound; test PoseGraphTiming.CircleWithLoops: a circle of N nodes, odometry with
// 1 cm / 0.5 deg noise, a robust loop edge from every 10th node to node 0, started from the
// dead-reckoned poses):
//   N = 100  (108 edges):  23-33 ms, 32 LM iterations; re-solve from the optimum 1-5 ms
//   N = 1000 (1098 edges): 310-650 ms, 44 iterations;  re-solve from the optimum 13-35 ms
// Many iterations because the robust (Cauchy, scale 1 sigma) loop edges start tens of sigma
// off and are down-weighted until the graph comes close; a solve after each new keyframe or
// loop edge (incremental use) starts near the optimum and costs the re-solve figure.

#include "slam/pose_graph.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <Eigen/Eigenvalues>

namespace morphnav::slam {
namespace {

// r = sqrt(I) [p_ab_est - p_ab_meas; 2 vec(q_ab_meas * q_ab_est^-1)].
struct RelativePoseCost {
  RelativePoseCost(const core::Pose3& measured, const Eigen::Matrix<double, 6, 6>& sqrt_info)
      : p_meas(measured.position), q_meas(measured.orientation), sqrt_info(sqrt_info) {}

  template <typename T>
  bool operator()(const T* pa, const T* qa, const T* pb, const T* qb, T* res) const {
    Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_a(pa), p_b(pb);
    Eigen::Map<const Eigen::Quaternion<T>> q_a(qa), q_b(qb);
    const Eigen::Quaternion<T> q_a_inv = q_a.conjugate();
    const Eigen::Quaternion<T> q_ab = q_a_inv * q_b;
    const Eigen::Matrix<T, 3, 1> p_ab = q_a_inv * (p_b - p_a);
    const Eigen::Quaternion<T> dq = q_meas.template cast<T>() * q_ab.conjugate();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(res);
    r.template head<3>() = p_ab - p_meas.template cast<T>();
    r.template tail<3>() = T(2.0) * dq.vec();
    r.applyOnTheLeft(sqrt_info.template cast<T>());
    return true;
  }

  core::Vec3 p_meas;
  core::Quat q_meas;
  Eigen::Matrix<double, 6, 6> sqrt_info;
};

// r = (R u - e_z) / sigma: zero only when u maps to +z; |R u - e_z| = 2 sin(angle / 2), so
// the whitened norm is the tilt in units of sigma near the solution. Yaw leaves it unchanged.
struct GravityCost {
  GravityCost(const core::Vec3& up, double sigma) : up(up), inv_sigma(1.0 / sigma) {}
  template <typename T>
  bool operator()(const T* q, T* res) const {
    Eigen::Map<const Eigen::Quaternion<T>> q_n(q);
    const Eigen::Matrix<T, 3, 1> up_map = q_n * up.template cast<T>();
    res[0] = up_map.x() * T(inv_sigma);
    res[1] = up_map.y() * T(inv_sigma);
    res[2] = (up_map.z() - T(1.0)) * T(inv_sigma);
    return true;
  }
  core::Vec3 up;
  double inv_sigma;
};

Eigen::Matrix<double, 6, 6> sqrtInformation(const Eigen::Matrix<double, 6, 6>& info) {
  if (!info.allFinite() || (info - info.transpose()).cwiseAbs().maxCoeff() >
                               1e-9 * std::max(1.0, info.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument("pose graph: information matrix must be finite and symmetric");
  }
  // S with S^T S = I (so r^T r = e^T I e); an eigen-decomposition also accepts a singular,
  // positive semi-definite information (a direction that is not measured).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(0.5 * (info + info.transpose()));
  const auto& ev = eig.eigenvalues();
  if (ev.minCoeff() < -1e-9 * std::max(1.0, ev.maxCoeff())) {
    throw std::invalid_argument("pose graph: information matrix is not positive semi-definite");
  }
  return ev.cwiseMax(0.0).cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

PoseGraph::PoseGraph() : PoseGraph(Options{}) {}

PoseGraph::PoseGraph(const Options& options) : options_(options) {
  if (!(options_.robust_scale > 0.0)) {
    throw std::invalid_argument("pose graph: robust_scale must be positive");
  }
  ceres::Problem::Options po;
  // Residuals are only ever added; let Ceres skip the bookkeeping needed for removal.
  po.enable_fast_removal = false;
  problem_ = std::make_unique<ceres::Problem>(po);
  quaternion_manifold_ = new ceres::EigenQuaternionManifold;  // owned by the problem
}

PoseGraph::~PoseGraph() {
  // The problem owns the manifold only once a parameter block uses it.
  if (nodes_.empty()) delete quaternion_manifold_;
}

void PoseGraph::checkNode(int node, const char* what) const {
  if (node < 0 || node >= size()) {
    throw std::invalid_argument(std::string("pose graph: ") + what + ": unknown node " +
                                std::to_string(node));
  }
}

int PoseGraph::addNode(const core::Pose3& initial) {
  if (!initial.position.allFinite() || !initial.orientation.coeffs().allFinite() ||
      initial.orientation.norm() < 1e-9) {
    throw std::invalid_argument("pose graph: addNode: pose is not finite");
  }
  Node& n = nodes_.emplace_back();
  const core::Quat q = initial.orientation.normalized();
  for (int k = 0; k < 3; ++k)
    n.p[k] = initial.position[k];
  for (int k = 0; k < 4; ++k)
    n.q[k] = q.coeffs()[k];
  problem_->AddParameterBlock(n.p, 3);
  problem_->AddParameterBlock(n.q, 4, quaternion_manifold_);
  return size() - 1;
}

void PoseGraph::setFixed(int node, bool fixed) {
  checkNode(node, "setFixed");
  Node& n = nodes_[node];
  n.fixed = fixed;
  if (fixed) {
    problem_->SetParameterBlockConstant(n.p);
    problem_->SetParameterBlockConstant(n.q);
  } else {
    problem_->SetParameterBlockVariable(n.p);
    problem_->SetParameterBlockVariable(n.q);
  }
}

int PoseGraph::addEdge(int from, int to, const core::Pose3& relative,
                       const Eigen::Matrix<double, 6, 6>& information, bool robust) {
  checkNode(from, "addEdge");
  checkNode(to, "addEdge");
  if (from == to) throw std::invalid_argument("pose graph: addEdge: from == to");
  if (!relative.position.allFinite() || !relative.orientation.coeffs().allFinite() ||
      relative.orientation.norm() < 1e-9) {
    throw std::invalid_argument("pose graph: addEdge: relative pose is not finite");
  }
  core::Pose3 rel = relative;
  rel.orientation.normalize();
  Edge e{from, to, rel, sqrtInformation(information)};
  auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 3, 4, 3, 4>(
      new RelativePoseCost(e.relative, e.sqrt_information));
  ceres::LossFunction* loss = nullptr;
  if (robust) {
    if (options_.robust_loss == RobustLoss::kCauchy) {
      loss = new ceres::CauchyLoss(options_.robust_scale);
    } else {
      loss = new ceres::HuberLoss(options_.robust_scale);
    }
  }
  Node& a = nodes_[from];
  Node& b = nodes_[to];
  problem_->AddResidualBlock(cost, loss, a.p, a.q, b.p, b.q);
  edges_.push_back(e);
  return static_cast<int>(edges_.size()) - 1;
}

void PoseGraph::addGravityPrior(int node, const core::Vec3& up_in_node, double sigma_rad) {
  checkNode(node, "addGravityPrior");
  if (!up_in_node.allFinite() || up_in_node.norm() < 1e-9 || !(sigma_rad > 0.0) ||
      !std::isfinite(sigma_rad)) {
    throw std::invalid_argument(
        "pose graph: addGravityPrior: up must be a finite non-zero vector, sigma > 0");
  }
  auto* cost = new ceres::AutoDiffCostFunction<GravityCost, 3, 4>(
      new GravityCost(up_in_node.normalized(), sigma_rad));
  problem_->AddResidualBlock(cost, nullptr, nodes_[node].q);
  ++gravity_priors_;
}

PoseGraph::Summary PoseGraph::optimize(int max_iterations) {
  Summary out;
  if (nodes_.empty() || problem_->NumResidualBlocks() == 0) {
    out.converged = true;
    return out;
  }
  bool any_fixed = false;
  for (const Node& n : nodes_)
    any_fixed = any_fixed || n.fixed;
  // Gauge: without gravity priors the cost is invariant to a global rigid motion, so node 0
  // is held; with them only a global yaw + translation is free, and node 0 must be able to
  // level, so only its position is held (LM's damping keeps the remaining yaw gauge put).
  const bool hold_orientation = gravity_priors_ == 0;
  if (!any_fixed) {
    problem_->SetParameterBlockConstant(nodes_[0].p);
    if (hold_orientation) problem_->SetParameterBlockConstant(nodes_[0].q);
  }
  const double yaw0_before = pose(0).yaw();
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = max_iterations;
  so.num_threads = options_.num_threads;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem_.get(), &summary);
  if (!any_fixed) {
    problem_->SetParameterBlockVariable(nodes_[0].p);
    if (hold_orientation) problem_->SetParameterBlockVariable(nodes_[0].q);
  }
  if (!any_fixed && !hold_orientation) {
    // The yaw gauge: LM levels along the shortest rotation, which moves the roll-pitch-yaw
    // heading at second order (~ roll * pitch / 2). The cost is invariant to a global yaw
    // about node 0, so rotate back until node 0 keeps the heading it had.
    const double alpha = core::angleDiff(pose(0).yaw(), yaw0_before);
    const core::Quat rz = core::quatFromYaw(-alpha);
    const core::Vec3 c = pose(0).position;
    for (Node& n : nodes_) {
      Eigen::Map<core::Vec3> p(n.p);
      Eigen::Map<core::Quat> q(n.q);
      p = c + rz * (p - c);
      q = rz * q;
    }
  }
  // The manifold keeps |q| = 1 to rounding; renormalise so that drift cannot build up over
  // many incremental solves.
  for (Node& n : nodes_) {
    Eigen::Map<core::Quat> q(n.q);
    q.normalize();
  }
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  return out;
}

core::Pose3 PoseGraph::pose(int node) const {
  checkNode(node, "pose");
  const Node& n = nodes_[node];
  core::Pose3 out;
  out.position = core::Vec3(n.p[0], n.p[1], n.p[2]);
  out.orientation = core::Quat(n.q[3], n.q[0], n.q[1], n.q[2]);
  return out;
}

double PoseGraph::edgeChi2(int edge) const {
  if (edge < 0 || edge >= edgeCount()) {
    throw std::invalid_argument("pose graph: edgeChi2: unknown edge " + std::to_string(edge));
  }
  const Edge& e = edges_[edge];
  const RelativePoseCost cost(e.relative, e.sqrt_information);
  const Node& a = nodes_[e.from];
  const Node& b = nodes_[e.to];
  double r[6];
  cost(a.p, a.q, b.p, b.q, r);
  double chi2 = 0.0;
  for (double v : r)
    chi2 += v * v;
  return chi2;
}

std::vector<int> PoseGraph::outlierEdges(double chi2_threshold) const {
  std::vector<int> out;
  for (int k = 0; k < edgeCount(); ++k) {
    if (edgeChi2(k) > chi2_threshold) out.push_back(k);
  }
  return out;
}

}  // namespace morphnav::slam
