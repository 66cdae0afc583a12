#pragma once
// Collision check of the rectangular UGV footprint against the inflated costmap, the way
// costmap_2d / base_local_planner do it: when the centre cell's cost is below the cost of the
// circumscribed radius, no part of the footprint can touch an obstacle and one lookup decides;
// only near obstacles is the whole rasterised footprint tested for lethal cells. Footprint
// cells are precomputed for 72 headings, so a full check is a table walk.

#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/costmap_2d.hpp"
#include "robot/robot_profile.hpp"

namespace morphnav::control {

/// The costmap's inflation function (costmap_2d): 254 at d = 0, 253 for d <= inscribed_radius,
/// 252 exp(-decay (d - inscribed_radius)) up to inflation_radius, 0 beyond.
struct InflationShape {
  double inscribed_radius = 0.175;
  double inflation_radius = 0.55;
  double decay = 5.0;
};

struct FootprintCost {
  bool collision = false;
  std::uint8_t center_cost = 0;  ///< cost of the cell under the robot centre
};

class FootprintChecker {
 public:
  /// `inflation`: the inflation function of the costmaps this checker will see. The centre-cell
  /// shortcut uses the cost at the farthest footprint cell; without it (nullopt) every check
  /// tests the whole footprint.
  FootprintChecker(const robot::BoxSize& footprint, double resolution,
                   std::optional<InflationShape> inflation);

  FootprintCost check(const mapping::Costmap2D& map, const core::Pose2& pose,
                      bool allow_unknown = false) const;
  /// True when the footprint at `pose` covers a cell the map's observation layer marks unseen
  /// (Costmap2D::unseen) that no heading's footprint at the centre cell of `standing` (the
  /// robot's position now) covers: the body may move on only where the robot has seen free
  /// space or stood. The cells it sweeps turning where it stands are exempt, so that it can
  /// turn to look (after a landing, at its start) — a turn in place is checked against known
  /// obstacles only; moving within its centre cell changes no footprint cell either, so it
  /// cannot creep on. False when the map has no such layer. Walks the whole footprint (no
  /// centre-cell shortcut: unseen cells are not inflated).
  bool entersUnseen(const mapping::Costmap2D& map, const core::Pose2& pose,
                    const core::Vec2& standing) const;
  /// Whether any unseen cell lies within `radius` m of `at` (a square window): when none does,
  /// a local planner whose rollouts stay inside that radius can skip entersUnseen.
  static bool unseenWithin(const mapping::Costmap2D& map, const core::Vec2& at, double radius);
  /// Centre-cell costs below this cannot have a lethal cell under the footprint (0: no shortcut).
  std::uint8_t safeCostBelow() const { return circumscribed_cost_; }
  /// Farthest reach (m) of a footprint cell from the centre cell.
  double reach() const { return (reach_cells_ + 1) * resolution_; }

 private:
  static constexpr int kHeadings = 72;
  int headingBin(double yaw) const;
  robot::BoxSize footprint_;
  double resolution_;
  std::uint8_t circumscribed_cost_;
  int reach_cells_ = 0;  ///< largest |dx| or |dy| of any footprint cell
  // Offsets (dx, dy) of footprint cells around the centre cell, per heading bin.
  std::vector<std::vector<std::pair<int, int>>> cells_;
  // Offsets covered by the footprint at any heading: (dy + reach) * (2 reach + 1) + dx + reach.
  std::vector<std::uint8_t> turn_cells_;
};

/// Cost of the costmap_2d inflation function at distance d (inscribed radius r_i, decay k).
std::uint8_t inflationCostAt(double distance, double inscribed_radius, double inflation_radius,
                             double decay);

}  // namespace morphnav::control
