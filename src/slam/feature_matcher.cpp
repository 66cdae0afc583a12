#include "slam/feature_matcher.hpp"

#include <algorithm>
#include <limits>

namespace morphnav::slam {

FeatureGrid::FeatureGrid(const FrameFeatures& f, int width, int height, int cell_px)
    : cell_(std::max(4, cell_px)),
      cols_((width + cell_ - 1) / cell_),
      rows_((height + cell_ - 1) / cell_),
      cells_(static_cast<std::size_t>(cols_ * rows_)) {
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto& pt = f.keypoints[i].pt;
    const int col = std::clamp(static_cast<int>(pt.x / cell_), 0, cols_ - 1);
    const int row = std::clamp(static_cast<int>(pt.y / cell_), 0, rows_ - 1);
    cells_[static_cast<std::size_t>(row * cols_ + col)].push_back(static_cast<int>(i));
  }
}

std::vector<PointMatch> matchByProjection(const std::vector<MapPointView>& points,
                                          const FrameFeatures& frame, const FeatureGrid& grid,
                                          const core::Pose3& camera_pose, const CameraModel& camera,
                                          const MatchParams& params) {
  const Eigen::Matrix3d r_cw = camera_pose.orientation.conjugate().toRotationMatrix();
  const core::Vec3 t_cw = -(r_cw * camera_pose.position);
  const double r2 = params.radius_px * params.radius_px;
  // Best claim per frame corner.
  std::vector<PointMatch> best(frame.size());
  for (std::size_t pi = 0; pi < points.size(); ++pi) {
    const core::Vec3 pc = r_cw * points[pi].point_map + t_cw;
    const auto px = camera.intrinsics.project(pc);
    if (!px || !camera.intrinsics.inImage(*px)) continue;
    const double depth_tol = params.max_depth_diff + 3.0 * camera.depth.sigma(pc.z());
    int d1 = std::numeric_limits<int>::max(), d2 = d1, i1 = -1;
    grid.forEachNear(px->x(), px->y(), params.radius_px, [&](int fi) {
      const auto& pt = frame.keypoints[static_cast<std::size_t>(fi)].pt;
      const double du = pt.x - px->x(), dv = pt.y - px->y();
      if (du * du + dv * dv > r2) return;
      const float z = frame.depth[static_cast<std::size_t>(fi)];
      if (z > 0.0f && std::abs(z - pc.z()) > depth_tol) return;
      const int d =
          hammingDistance(points[pi].descriptor, frame.descriptor(static_cast<std::size_t>(fi)));
      if (d < d1) {
        d2 = d1;
        d1 = d;
        i1 = fi;
      } else if (d < d2) {
        d2 = d;
      }
    });
    if (i1 < 0 || d1 > params.max_distance) continue;
    if (d2 != std::numeric_limits<int>::max() && d1 > params.ratio * d2) continue;
    auto& claim = best[static_cast<std::size_t>(i1)];
    if (claim.point < 0 || d1 < claim.distance) claim = {static_cast<int>(pi), i1, d1};
  }
  std::vector<PointMatch> out;
  out.reserve(frame.size());
  for (const auto& m : best)
    if (m.point >= 0) out.push_back(m);
  return out;
}

std::vector<PointMatch> matchExhaustive(const FrameFeatures& query, const FrameFeatures& train,
                                        const MatchParams& params, bool train_needs_depth) {
  std::vector<PointMatch> best(train.size());
  for (std::size_t qi = 0; qi < query.size(); ++qi) {
    const std::uint8_t* qd = query.descriptor(qi);
    int d1 = std::numeric_limits<int>::max(), d2 = d1, i1 = -1;
    for (std::size_t ti = 0; ti < train.size(); ++ti) {
      if (train_needs_depth && !(train.depth[ti] > 0.0f)) continue;
      const int d = hammingDistance(qd, train.descriptor(ti));
      if (d < d1) {
        d2 = d1;
        d1 = d;
        i1 = static_cast<int>(ti);
      } else if (d < d2) {
        d2 = d;
      }
    }
    if (i1 < 0 || d1 > params.max_distance) continue;
    if (d2 != std::numeric_limits<int>::max() && d1 > params.ratio * d2) continue;
    auto& claim = best[static_cast<std::size_t>(i1)];
    if (claim.point < 0 || d1 < claim.distance) claim = {i1, static_cast<int>(qi), d1};
  }
  std::vector<PointMatch> out;
  for (const auto& m : best)
    if (m.point >= 0) out.push_back(m);
  return out;
}

}  // namespace morphnav::slam
