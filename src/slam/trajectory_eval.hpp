#pragma once
// Trajectory evaluation with the TUM RGB-D benchmark's definitions (associate.py,
// evaluate_ate.py, evaluate_rpe.py): timestamp association, rigid SE(3) alignment, absolute
// trajectory error (ATE) and relative pose error (RPE).

#include <cstddef>
#include <stdexcept>
#include <vector>

#include "core/geometry.hpp"
#include "slam/slam_types.hpp"

namespace morphnav::slam {

/// Input a trajectory evaluation cannot use (NaN, unsorted stamps, too few pairs, ...).
class TrajectoryEvalError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One estimate sample matched to one ground-truth sample (indices into the inputs).
struct StampPair {
  std::size_t est = 0;
  std::size_t gt = 0;
};

/// Matches stamps as associate.py does: every candidate pair with |t_est - t_gt| <= max_dt,
/// taken greedily by smallest |dt| first (ties: earlier gt stamp, then earlier estimate
/// stamp), each stamp used at most once; the result is sorted by stamp. (associate.py keeps
/// |dt| < max_dt strictly; <= is used here so that a 0.02 s default admits exactly 0.02 s.)
/// Both trajectories must have finite, strictly increasing stamps (TrajectoryEvalError).
std::vector<StampPair> associatePoses(const Trajectory& estimate, const Trajectory& ground_truth,
                                      double max_dt = 0.02);

/// Rigid transform (no scale, proper rotation) minimising sum |gt_k - (R est_k + t)|^2
/// (Umeyama 1991 / Horn; evaluate_ate.py's align()). Returned as a Pose3 {t, R}, so that
/// aligned = alignment.transform(est). Needs >= 3 points of equal count (TrajectoryEvalError).
core::Pose3 alignRigid(const std::vector<core::Vec3>& est, const std::vector<core::Vec3>& gt);

/// Summary statistics of a set of non-negative errors (numpy's definitions: population std,
/// median of an even count = mean of the two middle values). With count == 0 all are NaN.
struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};
ErrorStats errorStats(std::vector<double> errors);

struct AteResult {
  std::size_t pairs = 0;
  ErrorStats error_m;     ///< |gt_k - (R est_k + t)| over the associated pairs, m
  core::Pose3 alignment;  ///< gt ~= alignment * est
};

/// ATE: associate, align the estimate's positions rigidly onto the ground truth, then the
/// translational error per pair. Fewer than 3 pairs -> TrajectoryEvalError.
AteResult computeAte(const Trajectory& estimate, const Trajectory& ground_truth,
                     double max_dt = 0.02);

enum class RpeUnit { kMetres, kSeconds };

struct RpeResult {
  double delta = 0.0;
  RpeUnit unit = RpeUnit::kMetres;
  ErrorStats trans_m;  ///< |trans(E)|, m
  ErrorStats rot_rad;  ///< angle(E), rad
};

/// RPE over the associated pairs (k = 0..n-1 in stamp order). For each i the partner j is the
/// FIRST associated pose after i with
///   kSeconds: t_gt[j] >= t_gt[i] + delta   (ground-truth stamps)
///   kMetres : D[j] - D[i] >= delta, where D is the cumulative path length of the FULL
///             ground-truth trajectory (every gt sample, associated or not) at that sample;
/// an i without such a j is skipped (evaluate_rpe.py's --fixed_delta drops pairs whose
/// partner saturates at the last pose for the same reason). Differences from evaluate_rpe.py:
/// the partner is the first pose reaching delta rather than the closest one, and metres are
/// measured along the ground truth rather than the estimate, so the pairs do not depend on
/// the estimate's quality. Comparisons allow 1e-9 (s or m) of rounding.
/// Error E = (gt_i^-1 gt_j)^-1 (est_i^-1 est_j): translational |trans(E)|, rotational angle(E)
/// (same norms as evaluate_rpe.py's ominus order). No pair -> counts 0 and NaN statistics.
RpeResult computeRpe(const Trajectory& estimate, const Trajectory& ground_truth, double delta,
                     RpeUnit unit, double max_dt = 0.02);

/// What `morphnav slam-eval` reports: ATE and RPE per 1 m and per 1 s.
struct TrajectoryEvaluation {
  std::size_t pairs = 0;
  AteResult ate;
  RpeResult rpe_1m;
  RpeResult rpe_1s;
};
TrajectoryEvaluation evaluateTrajectory(const Trajectory& estimate, const Trajectory& ground_truth,
                                        double max_dt = 0.02);

}  // namespace morphnav::slam
