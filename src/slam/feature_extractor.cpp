#include "slam/feature_extractor.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace morphnav::slam {
namespace {

// ORB samples a 31 px patch; corners closer than this to the border have no descriptor.
constexpr int kBorderPx = 16;

void checkFrame(const RgbdInput& f, const CameraModel& cam) {
  const auto& k = cam.intrinsics;
  if (f.gray.empty() || f.depth.empty()) throw std::invalid_argument("empty grey or depth image");
  if (f.gray.type() != CV_8UC1) throw std::invalid_argument("grey image is not 8-bit, 1 channel");
  if (f.depth.type() != CV_32FC1) throw std::invalid_argument("depth image is not CV_32FC1");
  if (f.gray.cols != k.width || f.gray.rows != k.height || f.depth.size() != f.gray.size()) {
    throw std::invalid_argument("image size " + std::to_string(f.gray.cols) + "x" +
                                std::to_string(f.gray.rows) + " (depth " +
                                std::to_string(f.depth.cols) + "x" + std::to_string(f.depth.rows) +
                                ") does not match the camera's " + std::to_string(k.width) + "x" +
                                std::to_string(k.height));
  }
}

// Depth at a corner, or 0 when missing, out of range or on a silhouette. Inverse depth is
// affine in the pixel coordinates on a plane, so its second differences across the corner
// vanish on any surface (the floor at a grazing angle included) and are large only where
// foreground and background meet.
float cornerDepth(const cv::Mat& depth, int u, int v, const DepthModel& model, double edge) {
  const float z = depth.at<float>(v, u);
  if (!model.valid(z)) return 0.0f;
  const double iz = 1.0 / z;
  // The noise of the second difference of 1/z: sqrt(6) sigma(z) / z^2, three sigma.
  const double tol = edge * iz + 3.0 * 2.45 * model.noise_coeff;
  static constexpr int kDirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  for (const auto& d : kDirs) {
    const float a = depth.at<float>(v + d[1], u + d[0]);
    const float b = depth.at<float>(v - d[1], u - d[0]);
    if (!model.valid(a) || !model.valid(b)) return 0.0f;
    if (std::abs(1.0 / a + 1.0 / b - 2.0 * iz) > tol) return 0.0f;
  }
  return z;
}

}  // namespace

float depthAtCorner(const cv::Mat& depth, double u, double v, const DepthModel& model,
                    double edge_fraction) {
  const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
  if (iu < 1 || iv < 1 || iu >= depth.cols - 1 || iv >= depth.rows - 1) return 0.0f;
  return cornerDepth(depth, iu, iv, model, edge_fraction);
}

std::size_t FrameFeatures::withDepth() const {
  return static_cast<std::size_t>(
      std::count_if(depth.begin(), depth.end(), [](float z) { return z > 0.0f; }));
}

FeatureExtractor::FeatureExtractor(FeatureParams params)
    : params_(params),
      orb_(cv::ORB::create(params.max_features, 1.2f, 1, kBorderPx, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                           params.fast_threshold)) {}

FrameFeatures FeatureExtractor::extract(const RgbdInput& frame, const CameraModel& camera) const {
  checkFrame(frame, camera);
  const cv::Mat& gray = frame.gray;
  std::vector<cv::KeyPoint> corners;
  cv::FAST(gray, corners, params_.fast_threshold, true);

  // Grid bucketing: the strongest `per_cell` corners of each cell.
  const int cell = std::max(8, params_.cell_px);
  const int cols = (gray.cols + cell - 1) / cell;
  const int rows = (gray.rows + cell - 1) / cell;
  std::vector<std::vector<cv::KeyPoint>> cells(static_cast<std::size_t>(cols * rows));
  for (const auto& kp : corners) {
    const int u = static_cast<int>(kp.pt.x), v = static_cast<int>(kp.pt.y);
    if (u < kBorderPx || v < kBorderPx || u >= gray.cols - kBorderPx ||
        v >= gray.rows - kBorderPx) {
      continue;
    }
    cells[static_cast<std::size_t>((v / cell) * cols + u / cell)].push_back(kp);
  }
  std::vector<cv::KeyPoint> kept;
  kept.reserve(static_cast<std::size_t>(params_.max_features));
  for (auto& c : cells) {
    const auto n = std::min<std::size_t>(c.size(), static_cast<std::size_t>(params_.per_cell));
    std::partial_sort(
        c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n), c.end(),
        [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    kept.insert(kept.end(), c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n));
  }
  if (static_cast<int>(kept.size()) > params_.max_features) {
    std::nth_element(
        kept.begin(), kept.begin() + params_.max_features, kept.end(),
        [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    kept.resize(static_cast<std::size_t>(params_.max_features));
  }
  for (auto& kp : kept) {
    kp.angle = 0.0f;  // upright BRIEF: the camera does not roll about its axis
    kp.octave = 0;
    kp.size = 31.0f;
  }

  FrameFeatures out;
  if (!kept.empty()) orb_->compute(gray, kept, out.descriptors);
  out.keypoints = std::move(kept);
  const std::size_t n = out.keypoints.size();
  out.depth.assign(n, 0.0f);
  out.points.assign(n, core::Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const auto& pt = out.keypoints[i].pt;
    const int u = static_cast<int>(std::lround(pt.x)), v = static_cast<int>(std::lround(pt.y));
    const float z = cornerDepth(frame.depth, u, v, camera.depth, params_.depth_edge_fraction);
    out.depth[i] = z;
    if (z > 0.0f) out.points[i] = camera.intrinsics.backProject(pt.x, pt.y, z);
  }
  return out;
}

}  // namespace morphnav::slam
