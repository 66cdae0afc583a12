#pragma once
// Facade over the MM-PRM for a scenario's map stack: owns the validators, the energy model and
// the roadmap, answers queries, and repairs or reloads the roadmap. Nav2-style: the algorithm
// cores (mm_prm, multimodal_astar) stay free of this wiring.

#include <filesystem>
#include <memory>

#include "mapping/scenario_maps.hpp"
#include "planning/multimodal_astar.hpp"

namespace morphnav::planning {

class MultiModalPlanner {
 public:
  /// `maps` must outlive the planner and contain surfaces and a distance field.
  MultiModalPlanner(const world::Scenario& scenario, const mapping::ScenarioMaps& maps,
                    const MmPrmParams& params = {});

  /// Builds the roadmap (replacing any) and its landmarks. Returns the build time in ms.
  double build();
  /// On a lazy roadmap (params.lazy_edges) this validates the edges the query needs, in
  /// place: a cache of motion checks that never changes an answer, but no two plan() calls may
  /// then run at once.
  MultiModalPlan plan(const MultiModalQuery& query, bool smooth = true) const;
  /// After the maps changed inside `region` (maps rebuilt/updated in place by the caller).
  std::size_t repair(const core::Aabb& region);
  /// Validates a lazy roadmap's remaining edges first (the file holds validated edges only).
  void save(const std::filesystem::path& path) const;
  /// Loads a roadmap saved for the same world. Throws RoadmapFileError naming what differs when
  /// the file's fingerprint is another world's, map resolution's, robot's or parameters'; a
  /// file without one (versions 1, 2) has every edge validated again on these maps.
  void load(const std::filesystem::path& path);
  const RoadmapFingerprint& fingerprint() const { return fingerprint_; }

  const Roadmap& roadmap() const { return roadmap_; }
  const RoadmapLandmarks& landmarks() const { return landmarks_; }
  const MmPrmContext& context() const { return ctx_; }
  const robot::EnergyModel& energy() const { return energy_; }
  const MmPrmParams& params() const { return params_; }

 private:
  robot::EnergyModel energy_;
  GroundMotionValidator ground_;
  AirMotionValidator air_;
  MmPrmContext ctx_;
  MmPrmParams params_;
  RoadmapFingerprint fingerprint_;  ///< of this scenario, maps, profile and params
  mutable Roadmap roadmap_;         // mutable: a lazy roadmap's edge checks are filled in by plan()
  RoadmapLandmarks landmarks_;      // derived from roadmap_: rebuilt whenever it changes
};

}  // namespace morphnav::planning
