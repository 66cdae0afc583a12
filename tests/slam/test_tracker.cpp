// Front-end pieces against analytic references: pose refinement on synthetic correspondences,
// gyro integration, feature extraction and guided matching on a synthetic image.

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "slam/feature_extractor.hpp"
#include "slam/feature_matcher.hpp"
#include "slam/imu_buffer.hpp"
#include "slam/pose_refiner.hpp"

namespace morphnav::slam {
namespace {

PinholeIntrinsics vga() {
  return intrinsicsFromFov(640, 480, 1.5184, 1.0123);
}

// Landmarks in front of a camera at `pose`, observed exactly.
std::vector<Correspondence> observe(const core::Pose3& pose, int n, std::uint32_t seed,
                                    bool with_depth) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), z(1.0, 5.0);
  const auto k = vga();
  std::vector<Correspondence> out;
  while (static_cast<int>(out.size()) < n) {
    const core::Vec3 pc(u(rng) * 2.0, u(rng) * 1.5, z(rng));
    const auto px = k.project(pc);
    if (!px || !k.inImage(*px)) continue;
    out.push_back({pose.transform(pc), *px, with_depth ? pc.z() : 0.0});
  }
  return out;
}

TEST(PoseRefiner, RecoversTheExactPoseFromAPerturbedStart) {
  const core::Pose3 truth{core::Vec3(1.0, -2.0, 0.5), core::quatFromRpy(0.1, -0.2, 0.7)};
  for (bool depth : {true, false}) {
    const auto corr = observe(truth, 200, 7, depth);
    core::Pose3 start = truth;
    start.position += core::Vec3(0.05, -0.04, 0.03);
    start.orientation = (start.orientation * core::quatFromRpy(0.02, 0.01, -0.03)).normalized();
    const auto r = refinePose(corr, vga(), {}, start);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.inliers, 200);
    EXPECT_LT((r.camera_pose.position - truth.position).norm(), 1e-9);
    EXPECT_LT(r.camera_pose.orientation.angularDistance(truth.orientation), 1e-9);
    EXPECT_LT(r.rms_px, 1e-6);
  }
}

TEST(PoseRefiner, RejectsOutliersAndReportsAConsistentCovariance) {
  const core::Pose3 truth{core::Vec3(0.0, 0.0, 0.3), core::quatFromRpy(0.0, 0.1, 0.0)};
  auto corr = observe(truth, 300, 11, true);
  std::mt19937 rng(5);
  std::normal_distribution<double> px_noise(0.0, 1.0);
  std::uniform_real_distribution<double> shift(20.0, 80.0);
  for (std::size_t i = 0; i < corr.size(); ++i) {
    corr[i].pixel += core::Vec2(px_noise(rng), px_noise(rng));
    if (i % 4 == 0) corr[i].pixel.x() += shift(rng);  // 25 % gross outliers
  }
  const auto r = refinePose(corr, vga(), {}, truth);
  ASSERT_TRUE(r.ok);
  int outliers_kept = 0, inliers_dropped = 0;
  for (std::size_t i = 0; i < corr.size(); ++i) {
    if (i % 4 == 0 && r.inlier[i]) ++outliers_kept;
    if (i % 4 != 0 && !r.inlier[i]) ++inliers_dropped;
  }
  EXPECT_EQ(outliers_kept, 0);
  EXPECT_LT(inliers_dropped, 225 / 10);  // the chi-square test drops ~5 % of good ones
  const double err = (r.camera_pose.position - truth.position).norm();
  EXPECT_LT(err, 0.01);
  // The reported 1-sigma position uncertainty is of the size of the error.
  const double sigma = std::sqrt(r.covariance.topLeftCorner<3, 3>().trace());
  EXPECT_LT(err, 5.0 * sigma);
  EXPECT_GT(sigma, 1e-5);
}

TEST(PoseRefiner, FailsWithoutEnoughCorrespondences) {
  const core::Pose3 truth;
  const auto corr = observe(truth, 5, 3, true);
  EXPECT_FALSE(refinePose(corr, vga(), {}, truth).ok);
}

TEST(ImuBuffer, IntegratesAConstantRateExactly) {
  ImuBuffer imu;
  const core::Vec3 w(0.1, -0.2, 0.5);
  for (int i = 0; i <= 400; ++i)
    imu.add({i * 0.005, core::Vec3(0, 0, 9.81), w});
  const auto q = imu.rotationBetween(0.3, 1.1);
  ASSERT_TRUE(q);
  const core::Quat expected(Eigen::AngleAxisd(w.norm() * 0.8, w.normalized()));
  EXPECT_LT(q->angularDistance(expected), 1e-9);
  EXPECT_FALSE(imu.rotationBetween(1.9, 2.5));                           // beyond the samples
  EXPECT_FALSE(imu.add({0.5, core::Vec3::Zero(), core::Vec3::Zero()}));  // out of order
}

TEST(ImuBuffer, UpDirectionOnlyWhenUnaccelerated) {
  ImuBuffer imu;
  const core::Vec3 up = core::Vec3(0.1, 0.0, 1.0).normalized();
  for (int i = 0; i < 100; ++i)
    imu.add({i * 0.005, up * 9.80665, core::Vec3::Zero()});
  for (int i = 100; i < 200; ++i)
    imu.add({i * 0.005, up * 9.80665 * 1.3, core::Vec3::Zero()});
  const auto still = imu.upDirection(0.2, 0.1);
  ASSERT_TRUE(still);
  EXPECT_LT((*still - up).norm(), 1e-12);
  EXPECT_FALSE(imu.upDirection(0.8, 0.1));  // 1.3 g: accelerating
}

// A synthetic mosaic: random grey tiles, so that corners sit at tile junctions.
cv::Mat mosaic(int w, int h, int tile, std::uint32_t seed) {
  cv::Mat img(h, w, CV_8UC1);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> g(20, 235);
  for (int y = 0; y < h; y += tile)
    for (int x = 0; x < w; x += tile)
      img(cv::Rect(x, y, std::min(tile, w - x), std::min(tile, h - y))).setTo(g(rng));
  // A little optics blur: on ideal steps FAST's scores tie and non-maximum suppression,
  // which needs a strict maximum, removes every corner.
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  return img;
}

TEST(FeatureExtractor, SpreadsCornersAndBackProjectsDepth) {
  CameraModel cam;
  cam.intrinsics = vga();
  RgbdInput f;
  f.gray = mosaic(640, 480, 23, 1);
  f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
  const FeatureExtractor ex;
  const auto feats = ex.extract(f, cam);
  ASSERT_GT(feats.size(), 300u);
  EXPECT_LE(static_cast<int>(feats.size()), ex.params().max_features);
  EXPECT_EQ(feats.descriptors.rows, static_cast<int>(feats.size()));
  EXPECT_EQ(feats.withDepth(), feats.size());
  for (std::size_t i = 0; i < feats.size(); ++i) {
    const auto px = cam.intrinsics.project(feats.points[i]);
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x(), feats.keypoints[i].pt.x, 1e-9);
    EXPECT_NEAR(feats.points[i].z(), 2.0, 1e-6);
  }
  // Every quarter of the image has corners (the grid).
  int quarters[4] = {0, 0, 0, 0};
  for (const auto& kp : feats.keypoints)
    ++quarters[(kp.pt.x > 320) + 2 * (kp.pt.y > 240)];
  for (int q : quarters)
    EXPECT_GT(q, 40);
  // A uniform image has none; a silhouette (depth step) has no depth.
  f.gray.setTo(100);
  EXPECT_EQ(ex.extract(f, cam).size(), 0u);
}

TEST(FeatureMatcher, GuidedMatchingFindsTheShiftedCorners) {
  CameraModel cam;
  cam.intrinsics = vga();
  RgbdInput a, b;
  a.gray = mosaic(640, 480, 23, 2);
  a.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(3.0f));
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 6, 0, 1, -4);  // 6 px right, 4 up
  cv::warpAffine(a.gray, b.gray, shift, a.gray.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  b.depth = a.depth.clone();
  const FeatureExtractor ex;
  const auto fa = ex.extract(a, cam), fb = ex.extract(b, cam);
  std::vector<MapPointView> pts;
  for (std::size_t i = 0; i < fa.size(); ++i)
    pts.push_back({fa.points[i], fa.descriptor(i), 0, static_cast<int>(i)});
  // Predicted pose: the camera moved so that the image shifted by (6, -4) px at 3 m.
  core::Pose3 pose;
  pose.position = core::Vec3(-6.0 * 3.0 / cam.intrinsics.fx, 4.0 * 3.0 / cam.intrinsics.fy, 0);
  const FeatureGrid grid(fb, 640, 480);
  const auto m = matchByProjection(pts, fb, grid, pose, cam, {});
  ASSERT_GT(m.size(), 200u);
  int right = 0;
  for (const auto& x : m) {
    const auto& pa = fa.keypoints[static_cast<std::size_t>(x.point)].pt;
    const auto& pb = fb.keypoints[static_cast<std::size_t>(x.feature)].pt;
    if (std::abs(pb.x - pa.x - 6) <= 1 && std::abs(pb.y - pa.y + 4) <= 1) ++right;
  }
  EXPECT_GT(right, static_cast<int>(0.95 * m.size()));
  const auto ex_m = matchExhaustive(fb, fa, {}, true);
  EXPECT_GT(ex_m.size(), 150u);
}

}  // namespace
}  // namespace morphnav::slam
