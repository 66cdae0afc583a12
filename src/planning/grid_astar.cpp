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

// Heap order: smaller f first; among equal f, the larger g (deeper node) first — far fewer
// expansions on plateaus of equal f, without affecting optimality.
template <typename E>
inline bool before(const E& a, const E& b) {
  return a.f < b.f || (a.f == b.f && a.g > b.g);
}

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

void GridAStar::siftUp(std::size_t i, const HeapEntry& e) {
  while (i > 0) {
    const std::size_t parent = (i - 1) / 4;
    if (!before(e, heap_[parent])) break;
    heap_[i] = heap_[parent];
    nodes_[heap_[i].index].heap_pos = static_cast<std::uint32_t>(i);
    i = parent;
  }
  heap_[i] = e;
  nodes_[e.index].heap_pos = static_cast<std::uint32_t>(i);
}

void GridAStar::heapPush(const HeapEntry& e) {
  heap_.push_back(e);
  siftUp(heap_.size() - 1, e);
}

void GridAStar::heapDecrease(std::uint32_t pos, const HeapEntry& e) {
  siftUp(pos, e);
}

GridAStar::HeapEntry GridAStar::heapPop() {
  const HeapEntry top = heap_.front();
  const HeapEntry last = heap_.back();
  heap_.pop_back();
  const std::size_t n = heap_.size();
  if (n == 0) return top;
  std::size_t i = 0;
  for (;;) {
    const std::size_t first = 4 * i + 1;
    if (first >= n) break;
    std::size_t best = first;
    const std::size_t end = std::min(first + 4, n);
    for (std::size_t c = first + 1; c < end; ++c) {
      if (before(heap_[c], heap_[best])) best = c;
    }
    if (!before(heap_[best], last)) break;
    heap_[i] = heap_[best];
    nodes_[heap_[i].index].heap_pos = static_cast<std::uint32_t>(i);
    i = best;
  }
  heap_[i] = last;
  nodes_[last.index].heap_pos = static_cast<std::uint32_t>(i);
  return top;
}

void GridAStar::prepare(const mapping::Costmap2D& map) {
  if (map.sizeX() != size_x_ || map.sizeY() != size_y_) {
    size_x_ = map.sizeX();
    size_y_ = map.sizeY();
    nodes_.assign(map.cellCount(), Node{0.0, kNoParent, 0, 0});
    generation_ = 0;
  }
  if (++generation_ == kClosedBit) {  // wrapped: invalidate everything once every 2^31 queries
    for (auto& n : nodes_)
      n.stamp = 0;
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

  Node* nodes = nodes_.data();
  // First discovery pushes; an improvement of an open cell decreases its key in place.
  auto open = [&](std::uint32_t idx, double g, std::uint32_t parent, int x, int y, bool seen) {
    Node& n = nodes[idx];
    const HeapEntry e{g + res * octile(x - goal.x, y - goal.y), static_cast<float>(g), idx};
    n.g = g;
    n.parent = parent;
    if (seen) {
      heapDecrease(n.heap_pos, e);
    } else {
      n.stamp = gen;
      heapPush(e);
    }
  };
  open(start_idx, 0.0, kNoParent, start.x, start.y, false);

  GridPlanResult r;
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double step_len[2] = {res, kSqrt2 * res};
  std::int64_t offset[8];
  for (int k = 0; k < 8; ++k)
    offset[k] = static_cast<std::int64_t>(kDy[k]) * nx + kDx[k];
  bool found = false;
  while (!heap_.empty()) {
    const std::uint32_t idx = heapPop().index;
    Node& node = nodes[idx];
    node.stamp |= kClosedBit;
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
    const double g = node.g;
    // Multipliers of the 8 neighbours (0 = blocked or off the map); interior cells skip the
    // bounds tests.
    double m[8];
    if (x > 0 && y > 0 && x < nx - 1 && y < ny - 1) {
      for (int k = 0; k < 8; ++k)
        m[k] = step_multiplier_[costs[idx + offset[k]]];
    } else {
      for (int k = 0; k < 8; ++k) {
        const int qx = x + kDx[k], qy = y + kDy[k];
        m[k] = (qx >= 0 && qy >= 0 && qx < nx && qy < ny) ? step_multiplier_[costs[idx + offset[k]]]
                                                          : 0.0;
      }
    }
    // No corner cutting: both orthogonal neighbours of a diagonal step must be free.
    if (m[0] == 0.0 || m[2] == 0.0) m[4] = 0.0;
    if (m[0] == 0.0 || m[3] == 0.0) m[5] = 0.0;
    if (m[1] == 0.0 || m[2] == 0.0) m[6] = 0.0;
    if (m[1] == 0.0 || m[3] == 0.0) m[7] = 0.0;
    for (int k = 0; k < 8; ++k) {
      if (m[k] == 0.0) continue;
      const auto q = static_cast<std::uint32_t>(static_cast<std::int64_t>(idx) + offset[k]);
      const Node& nq = nodes[q];
      const bool seen = (nq.stamp & ~kClosedBit) == gen;
      if (seen && (nq.stamp & kClosedBit)) continue;
      const double ng = g + step_len[k >= 4] * m[k];
      if (!seen || ng < nq.g) open(q, ng, idx, x + kDx[k], y + kDy[k], seen);
    }
  }
  if (!found) {
    r.status = GridPlanStatus::kNoPath;
    return r;
  }
  r.status = GridPlanStatus::kSuccess;
  r.cost = nodes_[goal_idx].g;
  for (std::uint32_t i = goal_idx; i != kNoParent; i = nodes_[i].parent) {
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
