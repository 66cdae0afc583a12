#pragma once
// Shortcut smoothing of a grid A* path that never enters a blocked cell and, when cost-aware,
// never makes the path more expensive: a shortcut from waypoint i to j is taken only when the
// straight segment crosses traversable cells only (exact cell traversal, Amanatides & Woo 1987)
// and its cost under the planner's cost function is at most the grid sub-path cost.

#include <vector>

#include "core/geometry.hpp"
#include "mapping/costmap_2d.hpp"
#include "planning/grid_astar.hpp"

namespace morphnav::planning {

struct SmoothingParams {
  double max_shortcut_m = 3.0;    ///< longest straight segment considered
  bool cost_aware = true;         ///< reject shortcuts that cost more than the grid path
  double output_spacing_m = 0.0;  ///< resample the result at this spacing (0: vertices only)
};

/// Cost of the straight segment a -> b under the planner's cost function (length in each cell
/// times that cell's multiplier); infinity when it crosses a blocked or off-map cell.
double segmentCost(const GridAStar& planner, const mapping::Costmap2D& map, const core::Vec2& a,
                   const core::Vec2& b);

/// Smoothed polyline from start to goal (world coordinates).
std::vector<core::Vec2> smoothGridPath(const GridAStar& planner, const mapping::Costmap2D& map,
                                       const GridPlanResult& path, const SmoothingParams& params);

}  // namespace morphnav::planning
