#pragma once
// When to replan the global ground path — on events, not at a blind fixed rate (Nav2 users
// report paths flip-flopping around obstacles with 1 Hz replanning):
//   - the remaining path is blocked (a cell became non-traversable),
//   - the map changed along the remaining path (a cell's cost moved by more than a threshold),
//   - the robot deviated from the path beyond a tolerance.
// A replanned path replaces the current one only when the current one is invalid or the new
// one is meaningfully cheaper (hysteresis), so equal-cost alternatives don't flip.

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/costmap_2d.hpp"
#include "planning/grid_astar.hpp"

namespace morphnav::planning {

enum class ReplanReason { kNone, kNoPath, kPathBlocked, kMapChangedOnPath, kDeviated };
std::string_view replanReasonName(ReplanReason r);

struct ReplanParams {
  double deviation_tolerance_m = 0.5;
  int cost_change_threshold = 32;  ///< |cost now - cost at plan time| that counts as a change
  double min_improvement = 0.1;    ///< a new path must be >= 10 % cheaper to replace a valid one
  double progress_window_m = 2.0;  ///< how far ahead the robot's progress is searched
};

class ReplanPolicy {
 public:
  explicit ReplanPolicy(ReplanParams params = {}) : params_(params) {}

  /// Adopts `path` (a successful plan on `map`) and records the costs it was planned on.
  void setPath(const mapping::Costmap2D& map, const GridPlanResult& path);
  void clear();
  bool hasPath() const { return !cells_.empty(); }
  const GridPlanResult& path() const { return path_; }
  std::size_t progressIndex() const { return progress_; }

  /// Advances the robot's progress along the path and reports why a replan is due (or kNone).
  ReplanReason check(const GridAStar& planner, const mapping::Costmap2D& map,
                     const core::Vec2& robot);
  /// Whether `candidate` should replace the current path given the reason the replan ran.
  bool shouldAdopt(const GridAStar& planner, const mapping::Costmap2D& map,
                   const GridPlanResult& candidate, ReplanReason reason) const;
  /// Keeps the current path but accepts the map as it is now (after a rejected candidate).
  void acknowledgeMap(const mapping::Costmap2D& map);
  /// Cost of the path from the current progress index to the goal, on `map`.
  double remainingCost(const GridAStar& planner, const mapping::Costmap2D& map) const;

 private:
  ReplanParams params_;
  GridPlanResult path_;
  std::vector<GridCell> cells_;
  std::vector<std::uint8_t> planned_costs_;
  std::size_t progress_ = 0;
};

}  // namespace morphnav::planning
