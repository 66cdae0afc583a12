#include "planning/multimodal_planner.hpp"
#include "core/clock.hpp"

#include <stdexcept>

namespace morphnav::planning {
namespace {
const mapping::DrivableSurfaces& surfacesOf(const mapping::ScenarioMaps& maps) {
  if (!maps.surfaces) throw std::invalid_argument("MultiModalPlanner needs drivable surfaces");
  return *maps.surfaces;
}
const mapping::DistanceField& fieldOf(const mapping::ScenarioMaps& maps) {
  if (!maps.distance_field) throw std::invalid_argument("MultiModalPlanner needs a distance field");
  return *maps.distance_field;
}
}  // namespace

MultiModalPlanner::MultiModalPlanner(const world::Scenario& scenario,
                                     const mapping::ScenarioMaps& maps, const MmPrmParams& params)
    : energy_(scenario.robot),
      ground_(maps.costmap, surfacesOf(maps)),
      air_(fieldOf(maps), scenario.robot.uas.circumscribedRadius()),
      params_(params) {
  ctx_.ground = &ground_;
  ctx_.air = &air_;
  ctx_.energy = &energy_;
  ctx_.bounds = scenario.world.bounds();
  ctx_.ground_height = scenario.world.groundHeight();
}

double MultiModalPlanner::build() {
  const core::RealClock stopwatch;  // measures computation time only
  roadmap_ = buildMmPrm(ctx_, params_);
  landmarks_ = RoadmapLandmarks::build(roadmap_, ctx_, params_.landmarks);
  return stopwatch.now() * 1e3;
}

MultiModalPlan MultiModalPlanner::plan(const MultiModalQuery& query, bool smooth) const {
  return planMultiModalLazy(roadmap_, ctx_, query, smooth, &landmarks_);
}

void MultiModalPlanner::save(const std::filesystem::path& path) const {
  validateAllEdges(ctx_, roadmap_);
  roadmap_.save(path);
}

std::size_t MultiModalPlanner::repair(const core::Aabb& region) {
  const std::size_t resampled = repairRoadmap(ctx_, roadmap_, region, params_);
  landmarks_ = RoadmapLandmarks::build(roadmap_, ctx_, params_.landmarks);
  return resampled;
}

void MultiModalPlanner::load(const std::filesystem::path& path) {
  roadmap_ = Roadmap::load(path);
  landmarks_ = RoadmapLandmarks::build(roadmap_, ctx_, params_.landmarks);
}

}  // namespace morphnav::planning
