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
/// FNV-1a 64 over the bytes of the values fed in, in order.
class Fnv {
 public:
  template <typename T>
  Fnv& operator<<(const T& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    for (std::size_t i = 0; i < sizeof(T); ++i)
      h_ = (h_ ^ p[i]) * 0x100000001b3ull;
    return *this;
  }
  Fnv& operator<<(const std::string& s) {
    for (unsigned char c : s)
      h_ = (h_ ^ c) * 0x100000001b3ull;
    return *this << s.size();
  }
  Fnv& operator<<(const core::Vec3& v) { return *this << v.x() << v.y() << v.z(); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

RoadmapFingerprint fingerprintOf(const world::Scenario& sc, const mapping::ScenarioMaps& maps,
                                 const robot::EnergyModel& energy, const MmPrmParams& p) {
  RoadmapFingerprint f;
  Fnv w;
  w << sc.world.bounds().min << sc.world.bounds().max << sc.world.groundHeight();
  for (const auto& s : sc.world.solids())
    w << static_cast<int>(s.kind) << s.center << s.half_extents << s.yaw << s.platform;
  w << (sc.point_cloud ? sc.point_cloud->string() : std::string())
    << (sc.octomap ? sc.octomap->string() : std::string());
  f.world = w.value();
  Fnv m;
  m << maps.occupancy.resolution() << maps.costmap.costmap().resolution()
    << (maps.distance_field ? maps.distance_field->resolution() : 0.0);
  f.map = m.value();
  Fnv r;
  const auto& prof = sc.robot;
  r << prof.ugv.circumscribedRadius() << prof.uas.circumscribedRadius()
    << prof.uas.boundingSphereRadius() << prof.air.max_altitude << prof.air.takeoff_altitude
    << energy.groundCostPerMetre()
    << energy.transitionCost(robot::LocomotionMode::kGround, robot::LocomotionMode::kAir)
    << energy.transitionCost(robot::LocomotionMode::kAir, robot::LocomotionMode::kGround)
    << energy.flyingEdgeCost({0, 0, 1}, {1, 0, 1}) << energy.flyingEdgeCost({0, 0, 1}, {0, 0, 2})
    << energy.flyingEdgeCost({0, 0, 2}, {0, 0, 1});
  f.robot = r.value();
  Fnv q;
  q << p.ground_nodes << p.air_nodes << p.radius << p.seed << p.min_air_height << p.max_air_height
    << p.air_clearance_margin_m;
  f.params = q.value();
  return f;
}
}  // namespace

MultiModalPlanner::MultiModalPlanner(const world::Scenario& scenario,
                                     const mapping::ScenarioMaps& maps, const MmPrmParams& params)
    : energy_(scenario.robot),
      ground_(maps.costmap, surfacesOf(maps)),
      air_(fieldOf(maps),
           scenario.robot.uas.boundingSphereRadius() + params.air_clearance_margin_m),
      params_(params),
      fingerprint_(fingerprintOf(scenario, maps, energy_, params)) {
  ctx_.ground = &ground_;
  ctx_.air = &air_;
  ctx_.energy = &energy_;
  ctx_.bounds = scenario.world.bounds();
  ctx_.ground_height = scenario.world.groundHeight();
}

double MultiModalPlanner::build() {
  const core::RealClock stopwatch;  // measures computation time only
  roadmap_ = buildMmPrm(ctx_, params_);
  roadmap_.fingerprint = fingerprint_;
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
  Roadmap r = Roadmap::load(path);
  if (r.fingerprint.known()) {
    const std::string differ = r.fingerprint.differences(fingerprint_);
    if (!differ.empty())
      throw RoadmapFileError(path.string() + ": was built with a different " + differ +
                             " than this scenario's (build a new roadmap: omit --roadmap-in)");
  } else {
    // No fingerprint (a file from before version 3): it could be any world's, so every edge is
    // checked on these maps before use, and the invalid ones dropped.
    r.markAllUnchecked();
    validateAllEdges(ctx_, r);
  }
  roadmap_ = std::move(r);
  landmarks_ = RoadmapLandmarks::build(roadmap_, ctx_, params_.landmarks);
}

}  // namespace morphnav::planning
