#include "slam/pose_refiner.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace morphnav::slam {
namespace {

using Matrix36 = Eigen::Matrix<double, 3, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d skew(const core::Vec3& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Whitened residual (pixel, pixel, depth; the depth row is zero without depth) and its Jacobian
// w.r.t. a left perturbation [rho; phi] of T_cw (p_c -> p_c + rho + phi x p_c). Returns the row
// count, 0 behind the camera.
int residual(const Correspondence& c, const Eigen::Matrix3d& r_cw, const core::Vec3& t_cw,
             const PinholeIntrinsics& k, const DepthModel& dm, const RefineParams& p,
             Eigen::Vector3d& res, Matrix36& jac) {
  const core::Vec3 pc = r_cw * c.point_map + t_cw;
  if (pc.z() < 0.05) return 0;
  const double iz = 1.0 / pc.z();
  const double inv_px = 1.0 / p.pixel_sigma;
  res(0) = (k.fx * pc.x() * iz + k.cx - c.pixel.x()) * inv_px;
  res(1) = (k.fy * pc.y() * iz + k.cy - c.pixel.y()) * inv_px;
  Eigen::Matrix<double, 3, 3> dproj = Eigen::Matrix3d::Zero();
  dproj(0, 0) = k.fx * iz * inv_px;
  dproj(0, 2) = -k.fx * pc.x() * iz * iz * inv_px;
  dproj(1, 1) = k.fy * iz * inv_px;
  dproj(1, 2) = -k.fy * pc.y() * iz * iz * inv_px;
  int rows = 2;
  if (c.depth > 0.0) {
    // Both the landmark's depth and this one are measured: the difference has sqrt(2) sigma.
    const double sz = std::max(p.min_depth_sigma, 1.4142 * dm.sigma(c.depth));
    res(2) = (pc.z() - c.depth) / sz;
    dproj(2, 2) = 1.0 / sz;
    rows = 3;
  } else {
    res(2) = 0.0;
  }
  jac.leftCols<3>() = dproj;
  jac.rightCols<3>() = -dproj * skew(pc);
  return rows;
}

}  // namespace

RefineResult refinePose(const std::vector<Correspondence>& corr, const PinholeIntrinsics& k,
                        const DepthModel& dm, const core::Pose3& initial, const RefineParams& p) {
  RefineResult out;
  const std::size_t n = corr.size();
  out.inlier.assign(n, 1);
  Eigen::Matrix3d r_cw = initial.orientation.conjugate().toRotationMatrix();
  core::Vec3 t_cw = -(r_cw * initial.position);
  Matrix6d h = Matrix6d::Zero();
  Eigen::Vector3d res;
  Matrix36 jac;

  for (int round = 0; round < p.rounds; ++round) {
    const bool robust = round < p.rounds - 1;  // the last round: plain least squares on inliers
    for (int it = 0; it < p.iterations; ++it) {
      h.setZero();
      Vector6d g = Vector6d::Zero();
      int used = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (!out.inlier[i]) continue;
        const int rows = residual(corr[i], r_cw, t_cw, k, dm, p, res, jac);
        if (rows == 0) continue;
        const double chi2 = res.squaredNorm();  // row 2 is zero without depth
        const double thr = rows == 3 ? p.chi2_3dof : p.chi2_2dof;
        // Huber weight with the threshold at the chi-square bound.
        const double w = (robust && chi2 > thr) ? std::sqrt(thr / chi2) : 1.0;
        h.noalias() += w * jac.transpose() * jac;
        g.noalias() += w * jac.transpose() * res;
        ++used;
      }
      if (used < 4) return out;
      const Vector6d delta = -h.ldlt().solve(g);
      if (!delta.allFinite()) return out;
      const Eigen::AngleAxisd dr(delta.tail<3>().norm(), delta.tail<3>().normalized());
      const Eigen::Matrix3d rot =
          delta.tail<3>().norm() > 1e-12 ? dr.toRotationMatrix() : Eigen::Matrix3d::Identity();
      r_cw = rot * r_cw;
      t_cw = rot * t_cw + delta.head<3>();
      if (delta.squaredNorm() < 1e-14) break;
    }
    // Classify every correspondence (also earlier outliers: a good pose can bring them back).
    for (std::size_t i = 0; i < n; ++i) {
      const int rows = residual(corr[i], r_cw, t_cw, k, dm, p, res, jac);
      const double thr = rows == 3 ? p.chi2_3dof : p.chi2_2dof;
      out.inlier[i] = rows > 0 && res.squaredNorm() <= thr;
    }
  }

  // Final statistics and the Hessian on the inliers.
  h.setZero();
  double sq = 0.0;
  out.inliers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!out.inlier[i]) continue;
    const int rows = residual(corr[i], r_cw, t_cw, k, dm, p, res, jac);
    if (rows == 0) continue;
    h.noalias() += jac.transpose() * jac;
    sq += res.head<2>().squaredNorm() * p.pixel_sigma * p.pixel_sigma;
    ++out.inliers;
  }
  if (out.inliers < p.min_inliers) return out;
  const Eigen::LDLT<Matrix6d> ldlt(h);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 1e-12).all()) return out;
  out.covariance = ldlt.solve(Matrix6d::Identity());
  out.rms_px = std::sqrt(sq / out.inliers);
  const core::Quat q_wc(r_cw.transpose());
  out.camera_pose = {-(r_cw.transpose() * t_cw), q_wc.normalized()};
  out.ok = out.covariance.allFinite();
  return out;
}

}  // namespace morphnav::slam
