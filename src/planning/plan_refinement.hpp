#pragma once
// Continuous post-processing of a multi-modal plan after the roadmap search (extractPlan with
// smoothing calls both):
//   - ropeFlight: the shortest flight between two flight end points in the vertical plane
//     through them (the taut string over the clearance profile of the obstacles), validated with
//     the AirMotionValidator. It replaces the single-crest "tent": a flight that lands close to
//     an obstacle (cast_arena's goal is 0.25 m from the inner side of the wall grown by the UAS
//     radius) must bend more than once.
//   - refineModeSwitches: local search on each take-off and landing point: towards the other end
//     of the flight until the landing-spot rule stops it, along the obstacle boundary, and (both
//     ends together) along a wall, re-routing the drive and re-planning the flight for every
//     candidate and keeping a move only when the drive + flight energy drops. The roadmap can
//     take off and land only at sampled ground nodes, typically tens of centimetres farther from
//     the obstacle than the rule requires, and a metre of flight costs as much as ~20 m of
//     driving (M4 profile: 1139 vs 55 J/m).

#include <vector>

#include "planning/mm_prm.hpp"
#include "planning/multimodal_plan.hpp"

namespace morphnav::planning {

/// The shortest flight from a to b (flight end points: a landed end is a point on a drivable
/// surface, flown through the take-off point above it as flightCost() does) that stays in the
/// vertical plane through the two take-off points and below the flight ceiling: the straight
/// line when it is clear, else the upper convex hull of the lowest clear altitudes along the
/// line (sampled every half voxel). Returns [a, (a's take-off point), ..., (b's), b] with every
/// leg between the take-off points valid for ctx.air, or empty when none was found.
std::vector<core::Vec3> ropeFlight(const MmPrmContext& ctx, const core::Vec3& a,
                                   const core::Vec3& b);

/// Moves the take-off and landing points of `plan` as described above: the ends of flights that
/// follow a morph that follows a drive, or precede a morph that precedes a drive (a flight from
/// the query's start or to its goal keeps that end). The morph segment moves with its point, and
/// segment energies, lengths and the plan totals stay consistent. Every drive leg it adds is
/// GroundMotionValidator::motionValid, every new take-off / landing point a landing spot of the
/// same surface (classifyPoint), every new flight leg between take-off points
/// AirMotionValidator::motionValid. Deterministic. Returns the number of moves kept.
int refineModeSwitches(const MmPrmContext& ctx, MultiModalPlan& plan);

}  // namespace morphnav::planning
