#include "planning/replan_policy.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace morphnav::planning {

std::string_view replanReasonName(ReplanReason r) {
  switch (r) {
    case ReplanReason::kNone:
      return "none";
    case ReplanReason::kNoPath:
      return "no_path";
    case ReplanReason::kPathBlocked:
      return "path_blocked";
    case ReplanReason::kMapChangedOnPath:
      return "map_changed_on_path";
    case ReplanReason::kDeviated:
      return "deviated";
  }
  return "unknown";
}

void ReplanPolicy::setPath(const mapping::Costmap2D& map, const GridPlanResult& path) {
  path_ = path;
  cells_ = path.cells;
  progress_ = 0;
  acknowledgeMap(map);
}

void ReplanPolicy::clear() {
  path_ = {};
  cells_.clear();
  planned_costs_.clear();
  progress_ = 0;
}

void ReplanPolicy::acknowledgeMap(const mapping::Costmap2D& map) {
  planned_costs_.resize(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    planned_costs_[i] = map.inBounds(cells_[i].x, cells_[i].y) ? map.cost(cells_[i].x, cells_[i].y)
                                                               : mapping::kNoInformation;
  }
}

ReplanReason ReplanPolicy::check(const GridAStar& planner, const mapping::Costmap2D& map,
                                 const core::Vec2& robot) {
  if (cells_.empty()) return ReplanReason::kNoPath;
  // Progress: nearest path point within the window ahead (monotone, so loops in the path
  // cannot send the progress backwards).
  const auto& pts = path_.points;
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = progress_;
  double ahead = 0.0;
  for (std::size_t i = progress_; i < pts.size(); ++i) {
    if (i > progress_) ahead += (pts[i] - pts[i - 1]).norm();
    if (ahead > params_.progress_window_m) break;
    const double d = (pts[i] - robot).norm();
    if (d < best) {
      best = d;
      best_i = i;
    }
  }
  progress_ = best_i;
  if (best > params_.deviation_tolerance_m) return ReplanReason::kDeviated;
  bool changed = false;
  for (std::size_t i = progress_; i < cells_.size(); ++i) {
    if (!map.inBounds(cells_[i].x, cells_[i].y)) return ReplanReason::kPathBlocked;
    const std::uint8_t c = map.cost(cells_[i].x, cells_[i].y);
    if (!planner.traversable(c)) return ReplanReason::kPathBlocked;
    if (std::abs(static_cast<int>(c) - static_cast<int>(planned_costs_[i])) >
        params_.cost_change_threshold) {
      changed = true;
    }
  }
  return changed ? ReplanReason::kMapChangedOnPath : ReplanReason::kNone;
}

double ReplanPolicy::remainingCost(const GridAStar& planner, const mapping::Costmap2D& map) const {
  if (cells_.empty()) return std::numeric_limits<double>::infinity();
  const std::vector<GridCell> rest(cells_.begin() + static_cast<long>(progress_), cells_.end());
  return gridPathCost(planner, map, rest);
}

bool ReplanPolicy::shouldAdopt(const GridAStar& planner, const mapping::Costmap2D& map,
                               const GridPlanResult& candidate, ReplanReason reason) const {
  if (!candidate.ok()) return false;
  if (reason != ReplanReason::kMapChangedOnPath) return true;  // current path is invalid
  const double current = remainingCost(planner, map);
  if (!std::isfinite(current)) return true;
  return candidate.cost < current * (1.0 - params_.min_improvement);
}

}  // namespace morphnav::planning
