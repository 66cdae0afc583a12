#include "sim/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace morphnav::sim {

using core::Vec3;

namespace {
std::int64_t periodNs(double rate_hz) {
  return core::secondsToNs(1.0 / rate_hz);
}
}  // namespace

Simulation::Simulation(world::World world, const robot::RobotProfile& profile,
                       const core::Pose3& start, SimParams params)
    : world_(std::move(world)),
      params_(params),
      step_ns_(core::secondsToNs(params.step_s)),
      imu_(params.imu, profile.gravity, params.seed),
      imu_period_ns_(periodNs(params.imu.rate_hz)),
      frame_period_ns_(periodNs(params.camera.rate_hz)),
      log_period_ns_(periodNs(params.log_rate_hz)) {
  if (!(params.step_s > 0.0) || step_ns_ <= 0 || params.step_s > 0.05)
    throw std::invalid_argument("sim step must be in (0, 0.05] s");
  const double z = world_.surfaceHeightAt(start.position.x(), start.position.y());
  vehicle_ = std::make_unique<Vehicle>(
      profile, params_, core::Pose2{start.position.x(), start.position.y(), start.yaw()}, z);
  if (world_.boxCollides(vehicle_->collisionCenter(), vehicle_->collisionHalfExtents(),
                         start.yaw()))
    throw std::invalid_argument("the start pose collides with the world");
  camera_ = std::make_unique<RgbdCamera>(params_.camera, params_.seed);
  trajectory_ = trajectoryHeader();
  logRow();
}

Simulation Simulation::fromScenario(const world::Scenario& scenario) {
  return fromScenario(scenario, simParamsForProfile(scenario.robot));
}

Simulation Simulation::fromScenario(const world::Scenario& scenario, SimParams params) {
  return Simulation(scenario.world, scenario.robot, scenario.start, params);
}

const char* Simulation::trajectoryHeader() {
  return "t_s,x,y,z,yaw,vx,vy,vz,config,phase,morph,power_w,energy_j,soc,voltage\n";
}

void Simulation::step() {
  if (params_.real_time) pace();
  const core::Pose3 before = vehicle_->pose();
  clock_.advanceNs(step_ns_);
  const std::int64_t now = clock_.nowNs();
  const Vec3& p = before.position;
  vehicle_->step(now, params_.step_s, world_.surfaceHeightAt(p.x(), p.y()));
  checkCollision(before);
  for (SimEvent& e : vehicle_->takeEvents())
    record(e);

  if (now >= next_imu_ns_) {
    imu_samples_.push_back(
        imu_.sample(now, 1e-9 * static_cast<double>(now - last_imu_ns_), vehicle_->kinematics()));
    last_imu_ns_ = now;
    next_imu_ns_ += imu_period_ns_;
  }
  if (params_.camera.enabled && now >= next_frame_ns_) {
    frame_ = camera_->render(world_, vehicle_->pose(), now);
    next_frame_ns_ += frame_period_ns_;
  }
  if (now >= next_log_ns_) logRow();
}

void Simulation::runFor(double seconds) {
  const std::int64_t end = clock_.nowNs() + core::secondsToNs(seconds);
  while (clock_.nowNs() < end)
    step();
}

void Simulation::checkCollision(const core::Pose3& before) {
  const double yaw = vehicle_->pose().yaw();
  if (world_.boxCollides(vehicle_->collisionCenter(), vehicle_->collisionHalfExtents(), yaw)) {
    if (!in_contact_) {
      ++collisions_;
      const auto cfg = vehicle_->morphState().configuration;
      const std::string what =
          cfg ? std::string(robot::configurationName(*cfg)) + " box" : std::string("morphing box");
      record({SimEventType::kCollision, clock_.nowNs(), vehicle_->pose().position,
              what + " intersects the world"});
    }
    in_contact_ = true;
    vehicle_->blockAt(before);  // the obstacle stops the robot where it touched
    return;
  }
  // Contact ends once the robot has backed off a little (no event per creeping step).
  if (in_contact_ &&
      !world_.boxCollides(vehicle_->collisionCenter(),
                          vehicle_->collisionHalfExtents() + Vec3::Constant(0.02), yaw))
    in_contact_ = false;
}

void Simulation::record(const SimEvent& e) {
  if (isFailure(e.type)) failed_ = true;
  pending_events_.push_back(e);
  log_events_.push_back(e);
}

std::vector<SimEvent> Simulation::takeEvents() {
  std::vector<SimEvent> out;
  out.swap(pending_events_);
  return out;
}

std::vector<ImuSample> Simulation::takeImuSamples() {
  std::vector<ImuSample> out;
  out.swap(imu_samples_);
  return out;
}

std::optional<RgbdFrame> Simulation::takeFrame() {
  std::optional<RgbdFrame> out;
  out.swap(frame_);
  return out;
}

void Simulation::addSolid(const world::Solid& solid) {
  std::vector<world::Solid> solids = world_.solids();
  solids.push_back(solid);
  world::World changed(world_.bounds(), world_.groundHeight(), std::move(solids));
  const double yaw = vehicle_->pose().yaw();
  if (changed.boxCollides(vehicle_->collisionCenter(), vehicle_->collisionHalfExtents(), yaw))
    throw std::invalid_argument("Simulation::addSolid: the new solid intersects the vehicle");
  world_ = std::move(changed);
}

RgbdFrame Simulation::renderFrame() {
  return camera_->render(world_, vehicle_->pose(), clock_.nowNs());
}

void Simulation::logRow() {
  const Vehicle& v = *vehicle_;
  const auto& p = v.pose().position;
  const auto& vel = v.velocity();
  const auto m = v.morphState();
  const char* cfg = m.configuration ? robot::configurationName(*m.configuration).data() : "-";
  char row[320];
  std::snprintf(row, sizeof row,
                "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%s,%.4f,%.3f,%.4f,%.6f,%.4f\n",
                clock_.now(), p.x(), p.y(), p.z(), v.pose().yaw(), vel.x(), vel.y(), vel.z(), cfg,
                flightPhaseName(v.air().phase()), m.progress, v.powerW(),
                v.battery().energyDrawnJ(), v.battery().stateOfCharge(), v.battery().voltage());
  trajectory_ += row;
  next_log_ns_ += log_period_ns_;
}

void Simulation::pace() {
  core::Clock& clock = pacing_clock_ ? *pacing_clock_ : own_wall_;
  const std::int64_t wall = clock.nowNs();
  if (pace_sim_origin_ < 0) {
    pace_sim_origin_ = clock_.nowNs();
    pace_wall_origin_ = wall;
  }
  const double sim_elapsed = 1e-9 * static_cast<double>(clock_.nowNs() - pace_sim_origin_);
  const double wall_elapsed = 1e-9 * static_cast<double>(wall - pace_wall_origin_);
  const double ahead = sim_elapsed / params_.real_time_factor - wall_elapsed;
  if (ahead > 0.0) clock.sleepFor(ahead);
}

}  // namespace morphnav::sim
