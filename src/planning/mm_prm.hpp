#pragma once
// MM-PRM: the 3D multi-modal probabilistic roadmap of Sihite et al. (after Suh et al.'s
// multi-modal PRM): N_w ground nodes sampled on every drivable surface (the ground plane and
// platform tops), N_f air nodes sampled in free space, and, for every pair within radius R,
// the energy cost of driving (C_g, when the ground segment is valid) and of flying (C_f, when
// the swept UAS sphere is clear; from or to a ground node the flight climbs / descends
// vertically through the take-off point above it). Neighbours come from a nanoflann k-d tree;
// edges are validated on two threads. Deterministic for a seed.

#include <cstdint>

#include "mapping/costmap_builder.hpp"
#include "planning/motion_validity.hpp"
#include "planning/roadmap.hpp"
#include "robot/energy_model.hpp"

namespace morphnav::planning {

struct MmPrmParams {
  int ground_nodes = 2000;  ///< N_w
  int air_nodes = 2500;     ///< N_f
  double radius = 1.2;      ///< R, m
  std::uint64_t seed = 1;
  double min_air_height = 0.6;  ///< m above the ground plane for air nodes
  double max_air_height = 3.0;  ///< m above the ground plane (capped by profile and bounds)
  int threads = 2;              ///< edge validation threads (results do not depend on it)
  /// ALT landmarks for the query heuristic (planning/landmarks.hpp): one Dijkstra each at
  /// build time; 0 disables them. 16 keeps every cast_arena query at 5k nodes under 0.5 ms.
  int landmarks = 16;
  /// Lazy PRM (Bohlin & Kavraki 2000): the build stores every neighbour pair's costs without
  /// validating its motion; a query validates only the edges it expands through and drops the
  /// invalid ones (planMultiModalLazy / searchMultiModalLazy). Same plans as the eager
  /// roadmap. A fresh roadmap's first query (build + search, 5k nodes) measured 2.2-4x faster
  /// than eager; a reused roadmap is better eager, with landmarks.
  bool lazy_edges = false;
  /// Memory the edge lists may take (estimated before they are built: RoadmapBudgetError).
  std::size_t memory_budget_bytes = std::size_t{4} << 30;
  /// Air clearance beyond the UAS's bounding sphere (which covers any yaw): the executive's
  /// tracking budget — its flights stay within 0.03-0.044 m RMS and about 0.06 m of the path
  /// after the take-off, its corners within 0.03 m, its landings beside walls within 0.03 m
  /// (planning/README.md, "Air clearance budget").
  double air_clearance_margin_m = 0.05;
};

/// A roadmap that would not fit its memory budget; names the figures and what to change.
class RoadmapBudgetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bytes the edge lists of `nodes` nodes with connection radius `radius` over `bounds` need at
/// most, for uniform sampling: every node's neighbours counted in the x-y projection (which
/// over-counts those spread in height), about 64 bytes per neighbour pair (the pair's costs,
/// both directions in both modes' CSR, the lists' growth reserve).
double roadmapEdgeBytesBound(std::size_t nodes, double radius, const core::Aabb& bounds);

/// What the roadmap needs to know about the world and the robot.
struct MmPrmContext {
  const GroundMotionValidator* ground = nullptr;
  const AirMotionValidator* air = nullptr;
  const robot::EnergyModel* energy = nullptr;
  core::Aabb bounds;
  double ground_height = 0.0;
};

/// Height of the take-off point above a ground node: the UAS sphere just clears the surface.
double takeoffHeight(const MmPrmContext& ctx);

/// Flight cost between two roadmap points, routed through the take-off point above a ground
/// node; infinity when the motion is invalid or a ground end is no landing spot.
float flightCost(const MmPrmContext& ctx, const RoadmapNode& a, const RoadmapNode& b);
/// Driving cost, infinity unless both are ground nodes of one surface joined by a valid segment.
float driveCost(const MmPrmContext& ctx, const RoadmapNode& a, const RoadmapNode& b);

/// The node as a roadmap vertex: ground when on a drivable surface at its height, else air.
RoadmapNode classifyPoint(const MmPrmContext& ctx, const core::Vec3& p);

/// Samples and connects a roadmap.
Roadmap buildMmPrm(const MmPrmContext& ctx, const MmPrmParams& params);

/// Connects nodes [first_new, size) to every node within the radius (both directions),
/// keeping existing edges. Used by the builder and by repair(). `lazy`: the new edges get
/// their costs but no motion check (marked unchecked; see MmPrmParams::lazy_edges).
void connectNodes(const MmPrmContext& ctx, Roadmap& roadmap, std::size_t first_new, int threads,
                  bool lazy = false);

/// Validates every unchecked edge and drops the invalid ones: the roadmap is then the eager
/// one, array for array. Returns the number of pairs validated.
std::size_t validateAllEdges(const MmPrmContext& ctx, Roadmap& roadmap);

/// Repairs the roadmap where the map changed inside `changed`: drops nodes that became invalid,
/// re-validates every edge whose segment's bounding box meets the region, samples new nodes
/// there in proportion to its share of the world and connects them (lazily with
/// params.lazy_edges; a lazy roadmap's unchecked edges are validated first). Returns nodes
/// resampled.
std::size_t repairRoadmap(const MmPrmContext& ctx, Roadmap& roadmap, const core::Aabb& changed,
                          const MmPrmParams& params);

}  // namespace morphnav::planning
