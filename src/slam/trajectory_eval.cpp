#include "slam/trajectory_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>

#include <Eigen/SVD>

namespace morphnav::slam {
namespace {

constexpr double kRoundingEps = 1e-9;  // s or m: stamps and path sums carry rounding

std::string describe(const char* what, std::size_t index, double stamp) {
  std::ostringstream ss;
  ss.precision(17);
  ss << what << " pose " << index << " (stamp " << stamp << ")";
  return ss.str();
}

void validate(const Trajectory& traj, const char* what) {
  for (std::size_t k = 0; k < traj.size(); ++k) {
    const auto& sp = traj[k];
    if (!std::isfinite(sp.stamp_s)) {
      throw TrajectoryEvalError(describe(what, k, sp.stamp_s) + ": stamp is not finite");
    }
    if (!sp.pose.position.allFinite() || !sp.pose.orientation.coeffs().allFinite()) {
      throw TrajectoryEvalError(describe(what, k, sp.stamp_s) + ": pose contains NaN or inf");
    }
    if (sp.pose.orientation.norm() < 1e-6) {
      throw TrajectoryEvalError(describe(what, k, sp.stamp_s) + ": zero quaternion");
    }
    if (k > 0 && !(sp.stamp_s > traj[k - 1].stamp_s)) {
      throw TrajectoryEvalError(describe(what, k, sp.stamp_s) +
                                ": stamps are not strictly increasing");
    }
  }
}

// Associated pairs, validated, with at least 3 of them (evaluate_ate.py needs a proper
// 3D alignment; fewer pairs make every error meaningless).
std::vector<StampPair> associateChecked(const Trajectory& est, const Trajectory& gt,
                                        double max_dt) {
  auto pairs = associatePoses(est, gt, max_dt);
  if (pairs.size() < 3) {
    std::ostringstream ss;
    ss << "only " << pairs.size() << " estimate/ground-truth stamp pairs within max_dt = " << max_dt
       << " s (" << est.size() << " estimate, " << gt.size()
       << " ground-truth poses); at least 3 are needed";
    throw TrajectoryEvalError(ss.str());
  }
  return pairs;
}

core::Quat normalized(const core::Quat& q) {
  return q.normalized();
}

}  // namespace

std::vector<StampPair> associatePoses(const Trajectory& estimate, const Trajectory& ground_truth,
                                      double max_dt) {
  if (!(max_dt >= 0.0) || !std::isfinite(max_dt)) {
    throw TrajectoryEvalError("max_dt must be a finite, non-negative number of seconds");
  }
  validate(estimate, "estimate");
  validate(ground_truth, "ground truth");
  // Candidates within the window (both sorted: a sliding lower bound keeps it O(n k)).
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;  // |dt|, gt, est
  std::size_t lo = 0;
  for (std::size_t e = 0; e < estimate.size(); ++e) {
    const double t = estimate[e].stamp_s;
    while (lo < ground_truth.size() && ground_truth[lo].stamp_s < t - max_dt)
      ++lo;
    for (std::size_t g = lo; g < ground_truth.size() && ground_truth[g].stamp_s <= t + max_dt;
         ++g) {
      const double dt = std::abs(ground_truth[g].stamp_s - t);
      if (dt <= max_dt) candidates.emplace_back(dt, g, e);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> est_used(estimate.size(), 0), gt_used(ground_truth.size(), 0);
  std::vector<StampPair> pairs;
  for (const auto& [dt, g, e] : candidates) {
    if (est_used[e] || gt_used[g]) continue;
    est_used[e] = gt_used[g] = 1;
    pairs.push_back({e, g});
  }
  // Both stamp sequences are increasing, so greedy matches never cross: sorting by the
  // estimate index sorts by either stamp.
  std::sort(pairs.begin(), pairs.end(),
            [](const StampPair& a, const StampPair& b) { return a.est < b.est; });
  return pairs;
}

core::Pose3 alignRigid(const std::vector<core::Vec3>& est, const std::vector<core::Vec3>& gt) {
  if (est.size() != gt.size() || est.size() < 3) {
    throw TrajectoryEvalError("rigid alignment needs at least 3 point pairs of equal count");
  }
  const double n = static_cast<double>(est.size());
  core::Vec3 mu_e = core::Vec3::Zero(), mu_g = core::Vec3::Zero();
  for (std::size_t k = 0; k < est.size(); ++k) {
    mu_e += est[k];
    mu_g += gt[k];
  }
  mu_e /= n;
  mu_g /= n;
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();  // cross-covariance gt x est
  for (std::size_t k = 0; k < est.size(); ++k) {
    sigma += (gt[k] - mu_g) * (est[k] - mu_e).transpose();
  }
  sigma /= n;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  // A reflection fits better than any rotation when the points are (nearly) degenerate or
  // noisy: flip the smallest singular direction so that det(R) = +1 (Umeyama's S).
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2, 2) = -1.0;
  const Eigen::Matrix3d r = svd.matrixU() * s * svd.matrixV().transpose();
  core::Pose3 out;
  out.orientation = core::Quat(r).normalized();
  out.position = mu_g - r * mu_e;
  return out;
}

ErrorStats errorStats(std::vector<double> errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.rmse = s.mean = s.median = s.std = s.min = s.max = nan;
    return s;
  }
  const double n = static_cast<double>(errors.size());
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double var = 0.0;
  for (double e : errors)
    var += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(var / n);
  std::sort(errors.begin(), errors.end());
  const std::size_t m = errors.size() / 2;
  s.median = errors.size() % 2 == 1 ? errors[m] : 0.5 * (errors[m - 1] + errors[m]);
  s.min = errors.front();
  s.max = errors.back();
  return s;
}

AteResult computeAte(const Trajectory& estimate, const Trajectory& ground_truth, double max_dt) {
  const auto pairs = associateChecked(estimate, ground_truth, max_dt);
  std::vector<core::Vec3> est, gt;
  est.reserve(pairs.size());
  gt.reserve(pairs.size());
  for (const auto& p : pairs) {
    est.push_back(estimate[p.est].pose.position);
    gt.push_back(ground_truth[p.gt].pose.position);
  }
  AteResult out;
  out.pairs = pairs.size();
  out.alignment = alignRigid(est, gt);
  std::vector<double> errors;
  errors.reserve(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    errors.push_back((gt[k] - out.alignment.transform(est[k])).norm());
  }
  out.error_m = errorStats(std::move(errors));
  return out;
}

RpeResult computeRpe(const Trajectory& estimate, const Trajectory& ground_truth, double delta,
                     RpeUnit unit, double max_dt) {
  if (!(delta > 0.0) || !std::isfinite(delta)) {
    throw TrajectoryEvalError("RPE delta must be a finite, positive number");
  }
  const auto pairs = associateChecked(estimate, ground_truth, max_dt);
  // Index along which delta is measured, per associated pair.
  std::vector<double> index(pairs.size());
  if (unit == RpeUnit::kSeconds) {
    for (std::size_t k = 0; k < pairs.size(); ++k)
      index[k] = ground_truth[pairs[k].gt].stamp_s;
  } else {
    std::vector<double> path(ground_truth.size(), 0.0);
    for (std::size_t g = 1; g < ground_truth.size(); ++g) {
      path[g] =
          path[g - 1] + (ground_truth[g].pose.position - ground_truth[g - 1].pose.position).norm();
    }
    for (std::size_t k = 0; k < pairs.size(); ++k)
      index[k] = path[pairs[k].gt];
  }
  std::vector<double> trans, rot;
  std::size_t j = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    // index is non-decreasing, so the first partner only moves forward.
    j = std::max(j, i + 1);
    while (j < pairs.size() && index[j] - index[i] < delta - kRoundingEps)
      ++j;
    if (j >= pairs.size()) break;
    const core::Pose3& gi = ground_truth[pairs[i].gt].pose;
    const core::Pose3& gj = ground_truth[pairs[j].gt].pose;
    core::Pose3 ei = estimate[pairs[i].est].pose, ej = estimate[pairs[j].est].pose;
    ei.orientation = normalized(ei.orientation);
    ej.orientation = normalized(ej.orientation);
    core::Pose3 gi_n = gi, gj_n = gj;
    gi_n.orientation = normalized(gi.orientation);
    gj_n.orientation = normalized(gj.orientation);
    const core::Pose3 err = (gi_n.inverse() * gj_n).inverse() * (ei.inverse() * ej);
    trans.push_back(err.position.norm());
    const core::Quat& q = err.orientation;
    rot.push_back(2.0 * std::atan2(q.vec().norm(), std::abs(q.w())));
  }
  RpeResult out;
  out.delta = delta;
  out.unit = unit;
  out.trans_m = errorStats(std::move(trans));
  out.rot_rad = errorStats(std::move(rot));
  return out;
}

TrajectoryEvaluation evaluateTrajectory(const Trajectory& estimate, const Trajectory& ground_truth,
                                        double max_dt) {
  TrajectoryEvaluation out;
  out.ate = computeAte(estimate, ground_truth, max_dt);
  out.pairs = out.ate.pairs;
  out.rpe_1m = computeRpe(estimate, ground_truth, 1.0, RpeUnit::kMetres, max_dt);
  out.rpe_1s = computeRpe(estimate, ground_truth, 1.0, RpeUnit::kSeconds, max_dt);
  return out;
}

}  // namespace morphnav::slam
