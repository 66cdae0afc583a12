#pragma once
// Cost-aware A* on the 2.5D costmap (the global planner of the paper's move_base setup).
//
// Graph: 8-connected cells; a cell is traversable when its cost is below `lethal_cost`
// (default 253: the robot centre in an inscribed cell means the footprint touches an obstacle)
// and, unless allow_unknown, not 255. Diagonal moves may not cut the corner of a blocked cell.
// Edge cost into cell b: step_length * (1 + cost_weight * cost(b) / 252), as NavFn / Smac 2D.
// Heuristic: octile distance * resolution, admissible and consistent because every multiplier
// is >= 1, so the path is optimal for this cost function.
//
// Performance: buffers (g, parent, heap) are allocated once per map size and invalidated by a
// generation stamp, so a query costs O(expanded cells), not O(map). No allocation per query
// once warmed up.

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/costmap_2d.hpp"

namespace morphnav::planning {

enum class GridPlanStatus {
  kSuccess,
  kStartInCollision,
  kGoalInCollision,
  kStartOffMap,
  kGoalOffMap,
  kNoPath,   ///< the reachable region was exhausted: the executive's signal to fly
  kTimeout,  ///< max_expansions reached before the goal
};

/// "success", "start_in_collision", "goal_in_collision", "start_off_map", "goal_off_map",
/// "no_path", "timeout".
std::string_view gridPlanStatusName(GridPlanStatus s);

struct GridAStarParams {
  double cost_weight = 3.0;  ///< NavFn/Smac cost factor on the inflation cost
  std::uint8_t lethal_cost = mapping::kInscribedInflatedObstacle;  ///< cells >= this are blocked
  bool allow_unknown = false;  ///< treat 255 as traversable (with `unknown_cost`)
  std::uint8_t unknown_cost = 128;
  std::size_t max_expansions = 0;  ///< 0: unlimited
};

struct GridCell {
  int x = 0;
  int y = 0;
  bool operator==(const GridCell&) const = default;
};

struct GridPlanResult {
  GridPlanStatus status = GridPlanStatus::kNoPath;
  std::vector<GridCell> cells;     ///< start .. goal
  std::vector<core::Vec2> points;  ///< cell centres in world coordinates
  double cost = 0.0;               ///< sum of edge costs (metres, cost-weighted)
  double length_m = 0.0;
  std::size_t expansions = 0;
  bool ok() const { return status == GridPlanStatus::kSuccess; }
};

class GridAStar {
 public:
  explicit GridAStar(GridAStarParams params = {});

  const GridAStarParams& params() const { return params_; }
  /// Plans between world points (x, y).
  GridPlanResult plan(const mapping::Costmap2D& map, const core::Vec2& start,
                      const core::Vec2& goal);
  /// Plans between cells.
  GridPlanResult planCells(const mapping::Costmap2D& map, GridCell start, GridCell goal);

  /// True when the planner may enter a cell of this cost.
  bool traversable(std::uint8_t cost) const { return step_multiplier_[cost] > 0.0; }
  /// Edge cost from a cell into a neighbouring cell of cost `into` (diagonal or not).
  double edgeCost(std::uint8_t into, bool diagonal, double resolution) const;

 private:
  struct HeapEntry {
    double f;
    float g;  ///< tie-break only: among equal f, the deeper node first
    std::uint32_t index;
  };
  // Indexed 4-ary min-heap on (f, -g) with decrease-key: half the depth of a binary heap, and
  // no duplicate entries (8-connected grids improve a frontier cell ~2 times on average).
  void heapPush(const HeapEntry& e);
  void heapDecrease(std::uint32_t pos, const HeapEntry& e);
  HeapEntry heapPop();
  void siftUp(std::size_t i, const HeapEntry& e);
  void prepare(const mapping::Costmap2D& map);
  GridPlanResult search(const mapping::Costmap2D& map, GridCell start, GridCell goal);

  GridAStarParams params_;
  double step_multiplier_[256];  ///< 0 = blocked, else 1 + w * c / 252
  int size_x_ = 0, size_y_ = 0;
  // All per-cell search state in one record: one cache line touch per neighbour.
  struct Node {
    double g;
    std::uint32_t parent;
    std::uint32_t stamp;     ///< generation (bits 0..30) in which it was opened; bit 31 = closed
    std::uint32_t heap_pos;  ///< index in heap_ while open
  };
  static constexpr std::uint32_t kClosedBit = 0x80000000u;
  std::uint32_t generation_ = 0;
  std::vector<Node> nodes_;
  std::vector<HeapEntry> heap_;
};

/// Sum of edge costs of a cell path under the planner's cost function (for replanning and
/// smoothing decisions). Infinity when a cell is blocked or a step is not 8-connected.
double gridPathCost(const GridAStar& planner, const mapping::Costmap2D& map,
                    const std::vector<GridCell>& cells);

}  // namespace morphnav::planning
