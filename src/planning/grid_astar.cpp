#include "planning/grid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace morphnav::planning {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr std::uint32_t kNoParent = std::numeric_limits<std::uint32_t>::max();

// Octile distance in cells.
inline double octile(int dx, int dy) {
  dx = std::abs(dx);
  dy = std::abs(dy);
  const int lo = std::min(dx, dy);
  const int hi = std::max(dx, dy);
  return (hi - lo) + kSqrt2 * lo;
}

// Min-heap on f; among equal f, prefer the larger g (deeper node): far fewer expansions on
// plateaus of equal f, without affecting optimality.
struct HeapLess {
  template <typename E>
  bool operator()(const E& a, const E& b) const {
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  }
};

}  // namespace

std::string_view gridPlanStatusName(GridPlanStatus s) {
  switch (s) {
    case GridPlanStatus::kSuccess:
      return "success";
    case GridPlanStatus::kStartInCollision:
      return "start_in_collision";
    case GridPlanStatus::kGoalInCollision:
      return "goal_in_collision";
    case GridPlanStatus::kStartOffMap:
      return "start_off_map";
    case GridPlanStatus::kGoalOffMap:
      return "goal_off_map";
    case GridPlanStatus::kNoPath:
      return "no_path";
    case GridPlanStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

GridAStar::GridAStar(GridAStarParams params) : params_(params) {
  for (int c = 0; c < 256; ++c) {
    double m = 1.0 + params_.cost_weight * static_cast<double>(c) / 252.0;
    if (c == mapping::kNoInformation) {
      m = params_.allow_unknown
              ? 1.0 + params_.cost_weight * static_cast<double>(params_.unknown_cost) / 252.0
              : 0.0;
    } else if (c >= params_.lethal_cost) {
      m = 0.0;
    }
    step_multiplier_[c] = m;
  }
}

double GridAStar::edgeCost(std::uint8_t into, bool diagonal, double resolution) const {
  const double m = step_multiplier_[into];
  if (m <= 0.0) return std::numeric_limits<double>::infinity();
  return (diagonal ? kSqrt2 : 1.0) * resolution * m;
}

void GridAStar::prepare(const mapping::Costmap2D& map) {
  if (map.sizeX() != size_x_ || map.sizeY() != size_y_) {
    size_x_ = map.sizeX();
    size_y_ = map.sizeY();
    const std::size_t n = map.cellCount();
    stamp_.assign(n, 0);
    closed_.assign(n, 0);
    g_.assign(n, 0.0);
    parent_.assign(n, kNoParent);
    generation_ = 0;
  }
  if (++generation_ == 0) {  // wrapped: invalidate everything once every 2^32 queries
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  heap_.clear();
}

GridPlanResult GridAStar::plan(const mapping::Costmap2D& map, const core::Vec2& start,
                               const core::Vec2& goal) {
  GridCell s, g;
  GridPlanResult r;
  if (!map.worldToMap(start.x(), start.y(), s.x, s.y)) {
    r.status = GridPlanStatus::kStartOffMap;
    return r;
  }
  if (!map.worldToMap(goal.x(), goal.y(), g.x, g.y)) {
    r.status = GridPlanStatus::kGoalOffMap;
    return r;
  }
  return planCells(map, s, g);
}

GridPlanResult GridAStar::planCells(const mapping::Costmap2D& map, GridCell start, GridCell goal) {
  GridPlanResult r;
  if (!map.inBounds(start.x, start.y)) {
    r.status = GridPlanStatus::kStartOffMap;
    return r;
  }
  if (!map.inBounds(goal.x, goal.y)) {
    r.status = GridPlanStatus::kGoalOffMap;
    return r;
  }
  if (!traversable(map.cost(start.x, start.y))) {
    r.status = GridPlanStatus::kStartInCollision;
    return r;
  }
  if (!traversable(map.cost(goal.x, goal.y))) {
    r.status = GridPlanStatus::kGoalInCollision;
    return r;
  }
  return search(map, start, goal);
}

GridPlanResult GridAStar::search(const mapping::Costmap2D& map, GridCell start, GridCell goal) {
  prepare(map);
  const int nx = size_x_;
  const int ny = size_y_;
  const double res = map.resolution();
  const std::uint8_t* costs = map.data();
  const std::uint32_t gen = generation_;
  const auto start_idx = static_cast<std::uint32_t>(map.index(start.x, start.y));
  const auto goal_idx = static_cast<std::uint32_t>(map.index(goal.x, goal.y));

  auto open = [&](std::uint32_t idx, double g, std::uint32_t parent, int x, int y) {
    stamp_[idx] = gen;
    closed_[idx] = 0;
    g_[idx] = g;
    parent_[idx] = parent;
    heap_.push_back({g + res * octile(x - goal.x, y - goal.y), g, idx});
    std::push_heap(heap_.begin(), heap_.end(), HeapLess{});
  };
  open(start_idx, 0.0, kNoParent, start.x, start.y);

  GridPlanResult r;
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), HeapLess{});
    const std::uint32_t idx = heap_.back().index;
    heap_.pop_back();
    if (closed_[idx]) continue;  // stale entry (lazy deletion)
    closed_[idx] = 1;
    ++r.expansions;
    if (idx == goal_idx) {
      found = true;
      break;
    }
    if (params_.max_expansions && r.expansions >= params_.max_expansions) {
      r.status = GridPlanStatus::kTimeout;
      return r;
    }
    const int x = static_cast<int>(idx % static_cast<std::uint32_t>(nx));
    const int y = static_cast<int>(idx / static_cast<std::uint32_t>(nx));
    const double g = g_[idx];
    bool orth_free[4];
    for (int k = 0; k < 8; ++k) {
      const int qx = x + kDx[k];
      const int qy = y + kDy[k];
      bool free = qx >= 0 && qy >= 0 && qx < nx && qy < ny;
      std::uint32_t q = 0;
      double m = 0.0;
      if (free) {
        q = static_cast<std::uint32_t>(qy * nx + qx);
        m = step_multiplier_[costs[q]];
        free = m > 0.0;
      }
      if (k < 4) {
        orth_free[k] = free;
      } else {
        // No corner cutting: both orthogonal neighbours of a diagonal step must be free.
        const bool sx = kDx[k] > 0 ? orth_free[0] : orth_free[1];
        const bool sy = kDy[k] > 0 ? orth_free[2] : orth_free[3];
        free = free && sx && sy;
      }
      if (!free) continue;
      if (stamp_[q] == gen && closed_[q]) continue;
      const double ng = g + (k < 4 ? res : kSqrt2 * res) * m;
      if (stamp_[q] != gen || ng < g_[q]) open(q, ng, idx, qx, qy);
    }
  }
  if (!found) {
    r.status = GridPlanStatus::kNoPath;
    return r;
  }
  r.status = GridPlanStatus::kSuccess;
  r.cost = g_[goal_idx];
  for (std::uint32_t i = goal_idx; i != kNoParent; i = parent_[i]) {
    r.cells.push_back({static_cast<int>(i % static_cast<std::uint32_t>(nx)),
                       static_cast<int>(i / static_cast<std::uint32_t>(nx))});
  }
  std::reverse(r.cells.begin(), r.cells.end());
  r.points.reserve(r.cells.size());
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    r.points.push_back(map.mapToWorld(r.cells[i].x, r.cells[i].y));
    if (i > 0) r.length_m += (r.points[i] - r.points[i - 1]).norm();
  }
  return r;
}

double gridPathCost(const GridAStar& planner, const mapping::Costmap2D& map,
                    const std::vector<GridCell>& cells) {
  double total = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int dx = cells[i].x - cells[i - 1].x;
    const int dy = cells[i].y - cells[i - 1].y;
    if (std::abs(dx) > 1 || std::abs(dy) > 1 || (dx == 0 && dy == 0) ||
        !map.inBounds(cells[i].x, cells[i].y)) {
      return std::numeric_limits<double>::infinity();
    }
    total +=
        planner.edgeCost(map.cost(cells[i].x, cells[i].y), dx != 0 && dy != 0, map.resolution());
  }
  return total;
}

}  // namespace morphnav::planning
