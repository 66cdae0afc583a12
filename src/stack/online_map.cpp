#include "stack/online_map.hpp"

#include <cmath>
#include <stdexcept>

#include "core/clock.hpp"

namespace morphnav::stack {
OnlineMap::OnlineMap(const mapping::LiveMapParams& map_params, const OnlineMapParams& params)
    : params_(params), live_(map_params) {
  if (params.stride < 1) throw std::invalid_argument("OnlineMap: stride must be >= 1");
  if (params.insert_every < 1) throw std::invalid_argument("OnlineMap: insert_every must be >= 1");
  if (!(params.max_range_m > 0.0) || !std::isfinite(params.max_range_m))
    throw std::invalid_argument("OnlineMap: max_range_m must be finite and > 0");
  if (!(params.layer_period_s >= 0.0) || !std::isfinite(params.layer_period_s))
    throw std::invalid_argument("OnlineMap: layer_period_s must be >= 0");
}

void OnlineMap::addFrame(const sim::RgbdFrame& frame, const core::Pose3& camera_in_map) {
  if (stats_.frames_seen++ % params_.insert_every != 0) return;
  // The simulator's pixel (u, v) centre is at u + 0.5; the live map's at u.
  mapping::DepthFrame d;
  d.intrinsics.width = frame.intrinsics.width;
  d.intrinsics.height = frame.intrinsics.height;
  d.intrinsics.fx = frame.intrinsics.fx;
  d.intrinsics.fy = frame.intrinsics.fy;
  d.intrinsics.cx = frame.intrinsics.cx - 0.5;
  d.intrinsics.cy = frame.intrinsics.cy - 0.5;
  d.depth_m = frame.depth;
  d.camera_pose = camera_in_map;
  const double t0 = core::threadCpuMs();
  const mapping::LiveMapUpdate u =
      live_.integrateDepthImage(d, params_.stride, params_.max_range_m);
  stats_.insert_ms += core::threadCpuMs() - t0;
  ++stats_.frames_inserted;
  stats_.rays += u.points;
  stats_.voxels_changed += u.voxels_changed;
}

void OnlineMap::reanchor(
    const std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>>& keyframes) {
  const double t0 = core::threadCpuMs();
  live_.reanchor(keyframes, params_.max_range_m);
  stats_.insert_ms += core::threadCpuMs() - t0;
  ++stats_.reanchors;
  ++stats_.layer_updates;
}

void OnlineMap::syncDistanceField() {
  const double t0 = core::threadCpuMs();
  live_.syncDistanceField();
  stats_.layers_ms += core::threadCpuMs() - t0;
}

bool OnlineMap::flushIfDue(double now_s) {
  if (now_s < last_flush_s_ + params_.layer_period_s || !live_.hasPendingChanges()) return false;
  last_flush_s_ = now_s;
  const double t0 = core::threadCpuMs();
  const bool changed = live_.flushLayers();
  stats_.layers_ms += core::threadCpuMs() - t0;
  if (changed) ++stats_.layer_updates;
  return changed;
}

}  // namespace morphnav::stack
