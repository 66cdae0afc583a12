#pragma once
// Camera pose from 3D map points and their 2D (+ depth) observations: robust Gauss-Newton on the
// reprojection error and, where the pixel has depth, the depth error weighted by the stereo
// noise model. Outliers are classified by a chi-square test between rounds and left out of the
// next one (as ORB-SLAM's motion-only bundle adjustment does).
//
// Written by hand rather than with Ceres: a 6-DoF problem with a few hundred residuals, solved
// every frame, needs no problem set-up, autodiff or allocation per residual.

#include <vector>

#include <Eigen/Core>

#include "core/geometry.hpp"
#include "slam/camera_model.hpp"

namespace morphnav::slam {

struct Correspondence {
  core::Vec3 point_map;  ///< landmark in the map frame
  core::Vec2 pixel;      ///< observation (OpenCV pixel-centre convention)
  double depth = 0.0;    ///< measured depth of the observation, 0 = none
};

struct RefineParams {
  double pixel_sigma = 1.5;  ///< corner localisation in the keyframe and in the frame, px
  double min_depth_sigma = 0.005;
  int rounds = 4;
  int iterations = 6;
  double chi2_2dof = 5.991;  ///< 95 % of chi-square with 2 dof
  double chi2_3dof = 7.815;  ///< 95 %, 3 dof (pixel + depth)
  int min_inliers = 12;
};

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct RefineResult {
  bool ok = false;
  core::Pose3 camera_pose;   ///< optical frame in map
  std::vector<char> inlier;  ///< per correspondence
  int inliers = 0;
  double rms_px = 0.0;  ///< reprojection RMS over the inliers
  /// Covariance of the pose error [translation; rotation] in the camera frame (a right
  /// perturbation of camera_pose), from the inverse Gauss-Newton Hessian.
  Matrix6d covariance = Matrix6d::Identity();
};

RefineResult refinePose(const std::vector<Correspondence>& corr, const PinholeIntrinsics& k,
                        const DepthModel& depth, const core::Pose3& initial_camera_pose,
                        const RefineParams& params = {});

}  // namespace morphnav::slam
