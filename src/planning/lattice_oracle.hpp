#pragma once
// Dense lattice oracle for the multi-modal energy optimum: a shortest path on a regular 3D
// lattice of the same world, independent of the MM-PRM's sampling and graph, used to measure how
// far the roadmap's plans are from the optimum (tests/planning/test_mmprm_oracle.cpp,
// `morphnav bench mmprm`).
//
// The model is the MM-PRM's, asked through the same functions: ground states on lattice columns
// whose point is a valid drivable-surface cell (GroundMotionValidator), ground moves between
// columns of one surface when GroundMotionValidator::motionValid; air states on lattice points
// in the same flyable box as the MM-PRM's air sampler (altitude band, UAS radius off the bounds)
// that pass AirMotionValidator::stateValid, air moves when AirMotionValidator::motionValid;
// take-off and landing only at landing spots (classifyPoint), climbing vertically to
// takeoffHeight() above the cell, as flightCost() routes them; morphs at landing spots with the
// profile's C_t per direction; costs from robot::EnergyModel in double precision.
//
// Lattice error: moves are the primitive lattice vectors with every component at most `reach`
// (air: 3D, ground: x-y). In free space a lattice path is longer than the straight line by at
// most 1/cos(half the largest angle between neighbouring move directions): reach 1 (26 / 8
// moves) 8.2 %, reach 2 (98 / 16 moves) 2.7 % in a coordinate plane, reach 3 (32 moves in x-y)
// 1.3 %. The oracle is therefore an upper bound on the continuous optimum, within about that
// much of it (less where paths are axis- or diagonal-aligned).

#include <array>
#include <cstddef>
#include <vector>

#include "planning/mm_prm.hpp"

namespace morphnav::planning {

struct LatticeOracleParams {
  double spacing = 0.1;       ///< lattice step h, m
  int air_reach = 2;          ///< air moves: primitive 3D vectors, max |component| <= reach
  int ground_reach = 3;       ///< ground moves: primitive x-y vectors, max |component| <= reach
  bool use_heuristic = true;  ///< A* with EnergyModel::heuristic (consistent: same optimum)
};

struct LatticeOracleResult {
  bool found = false;
  double energy_j = 0.0;
  double ground_j = 0.0, air_j = 0.0, transition_j = 0.0;
  int transitions = 0;
  std::size_t states = 0;      ///< lattice states (air points + 2 per column)
  std::size_t expansions = 0;  ///< states settled by the search
  /// The optimal path as (point, in air mode) from start to goal; ground columns in air mode
  /// are landed UAS states.
  std::vector<std::pair<core::Vec3, bool>> path;
};

/// Optimal energy from `start` (ground mode, on a drivable surface) to `goal` (a drivable-surface
/// point, reached in either mode, as GoalMode::kAny). `mm` gives the air altitude band. Points
/// off the lattice connect to the lattice columns within the ground stencil by driving.
/// Throws std::invalid_argument when start or goal is not on a drivable surface.
LatticeOracleResult solveLatticeOracle(const MmPrmContext& ctx, const MmPrmParams& mm,
                                       const core::Vec3& start, const core::Vec3& goal,
                                       const LatticeOracleParams& params = {});

/// The move set for a reach: primitive integer vectors (gcd 1) with max |component| <= reach;
/// dims = 2 gives x-y moves (z = 0).
std::vector<std::array<int, 3>> latticeStencil(int reach, int dims);

}  // namespace morphnav::planning
