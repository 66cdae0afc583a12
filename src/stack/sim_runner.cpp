#include "stack/sim_runner.hpp"

#include <poll.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/clock.hpp"
#include "drivers/mavlink/ardupilot_client.hpp"
#include "drivers/mcu/mcu_base_controller.hpp"
#include "drivers/transport/pty_pair.hpp"
#include "drivers/transport/serial_port.hpp"
#include "drivers/transport/udp_socket.hpp"
#include "sim/fc/sim_arducopter.hpp"
#include "sim/fc/vehicle_airframe.hpp"
#include "sim/mcu/simulated_mcu.hpp"
#include "sim/mcu/vehicle_base_hardware.hpp"
#include "stack/run_recorder.hpp"
#include "stack/slam_camera.hpp"

namespace morphnav::stack {

using mission::Executive;
using mission::policyName;

namespace {

/// The MCU's end of the serial line; cut() makes it a dead wire in both directions.
class CuttableStream final : public drivers::ByteStream {
 public:
  explicit CuttableStream(drivers::ByteStream& inner) : inner_(inner) {}
  std::size_t read(std::span<std::uint8_t> b) override {
    if (!cut_) return inner_.read(b);
    while (inner_.read(b) > 0) {
    }  // bytes the host sends vanish
    return 0;
  }
  std::size_t write(std::span<const std::uint8_t> d) override {
    return cut_ ? d.size() : inner_.write(d);
  }
  std::string describe() const override { return inner_.describe(); }
  void cut() { cut_ = true; }
  bool isCut() const { return cut_; }

 private:
  drivers::ByteStream& inner_;
  bool cut_ = false;
};

/// The vehicle's MCU face with one joint that may be jammed (ignores its targets).
class JammableBase final : public sim::mcu::SimBaseHardware {
 public:
  JammableBase(sim::Vehicle& v, std::optional<int> jammed) : hw_(v), jammed_(jammed) {}
  void setWheelSpeeds(const robot::WheelSpeeds& w) override { hw_.setWheelSpeeds(w); }
  sim::mcu::EncoderCounts encoderCounts() const override { return hw_.encoderCounts(); }
  void setJointTarget(int joint, double rad) override {
    if (jammed_ && *jammed_ == joint) return;
    hw_.setJointTarget(joint, rad);
  }
  robot::JointAngles jointAngles() const override { return hw_.jointAngles(); }
  double batteryVoltage() const override { return hw_.batteryVoltage(); }
  double batteryCurrent() const override { return hw_.batteryCurrent(); }

 private:
  sim::mcu::VehicleBaseHardware hw_;
  std::optional<int> jammed_;
};

OnlineMapReport mapReport(const OnlineMap& om, const mapping::ScenarioMaps& truth, int rebuilds) {
  OnlineMapReport r;
  r.stats = om.stats();
  r.roadmap_rebuilds = rebuilds;
  const auto ms = om.live().maps().occupancy.stats();
  r.occupied_voxels = ms.occupied_voxels;
  r.free_voxels = ms.free_voxels;
  const auto& live = om.live().maps().costmap.costmap();
  const auto& given = truth.costmap.costmap();
  if (live.sizeX() == given.sizeX() && live.sizeY() == given.sizeY()) {
    for (int y = 0; y < given.sizeY(); ++y) {
      for (int x = 0; x < given.sizeX(); ++x) {
        const bool t = given.cost(x, y) == mapping::kLethalObstacle;
        const bool l = live.cost(x, y) == mapping::kLethalObstacle;
        r.lethal_cells_truth += t;
        r.lethal_cells_seen += t && l;
        // Seen cells only: unknown cells next to a known obstacle are lethal by design (the
        // wall's assumed continuation), not a mapping error.
        r.lethal_cells_false += l && om.live().maps().costmap.cellKnown(x, y) &&
                                given.cost(x, y) == mapping::kFreeSpace;
      }
    }
  }
  return r;
}

}  // namespace

MissionWorld::MissionWorld(world::Scenario scenario)
    : scenario_(std::move(scenario)),
      maps_(std::make_unique<mapping::ScenarioMaps>(mapping::buildScenarioMaps(scenario_))) {}

const planning::MultiModalPlanner& MissionWorld::multimodal() {
  if (!mm_) {
    mm_ = std::make_unique<planning::MultiModalPlanner>(scenario_, *maps_);
    mm_->build();
  }
  return *mm_;
}

RunResult runSimMission(MissionWorld& mw, const RunOptions& opt) {
  core::RealClock wall;
  const world::Scenario& sc = mw.scenario();
  const bool use_slam = opt.perception == Perception::kSlam;
  const bool online = opt.map == MapSource::kOnline;
  // The SLAM and the live map see the profile's camera; a ground-truth run on the given map
  // renders nothing.
  const bool use_camera = use_slam || online;
  sim::SimParams sp = use_camera ? sim::simParamsForProfile(sc.robot) : sim::SimParams{};
  sp.seed = opt.seed;
  if (use_camera) {
    sp.camera.enabled = true;
    if (opt.camera_width > 0) sp.camera.width = opt.camera_width;
    if (opt.camera_height > 0) sp.camera.height = opt.camera_height;
  }
  if (opt.faults.battery_soc) sp.battery.initial_soc = *opt.faults.battery_soc;
  sim::Simulation sim = sim::Simulation::fromScenario(sc, sp);
  core::SimClock& clock = sim.clock();

  // Flight controller: simulated ArduCopter <-> real client over loopback UDP.
  auto fc_socket = drivers::UdpSocket::bind("127.0.0.1:0");
  auto client_socket =
      drivers::UdpSocket::connect("127.0.0.1:" + std::to_string(fc_socket.localPort()));
  sim::fc::VehicleAirframe airframe(sim.vehicle());
  sim::fc::SimFcConfig fc_config;
  // With the SLAM, the autopilot fuses the vision pose (EK3_SRC1_POSXY/POSZ/YAW = 6) instead of
  // its own ground-truth estimate, as an indoor ArduCopter without GPS does.
  if (use_slam) fc_config.ext_nav = sim::fc::ExtNavConfig::externalNav();
  sim::fc::SimArduCopter fc_sim(fc_socket, airframe, clock, fc_config);
  drivers::mavlink::ArdupilotClient fc(client_socket, clock);

  // MCU: firmware on the pty master <-> real host driver on the slave tty.
  drivers::PtyPair pty;
  CuttableStream mcu_line(pty);
  JammableBase hal(sim.vehicle(), opt.faults.jam_joint);
  drivers::SerialPort port(pty.slavePath(), 115200);
  drivers::mcu::McuBaseController base(port, clock,
                                       drivers::mcu::McuLinkConfig::fromProfile(sc.robot));
  sim::mcu::SimulatedMcu mcu(hal, clock, mcu_line, sim::mcu::firmwareConfigFor(sc.robot));

  SimPoseLocalization truth(sim, opt.localization_sigma_m, opt.seed);
  std::optional<SlamLocalization> slam_loc;
  if (use_slam) {
    robot::CameraProfile cam = sc.robot.camera;
    cam.width = sp.camera.width;
    cam.height = sp.camera.height;
    slam_loc.emplace(sim, slamCameraModel(cam));
  }
  LocalizationFaults lf;
  lf.drop_after_s = opt.faults.loc_drop_at;
  lf.jump_at_s = opt.faults.loc_jump_at;
  lf.reset_at_s = opt.faults.loc_reset_at;
  FaultyLocalization loc(use_slam ? static_cast<robot::Localization&>(*slam_loc) : truth, clock,
                         lf);

  RunResult out;
  // The map the executive plans on: the scenario's, or the robot's own, starting empty. A live
  // map gets its own roadmap (built on the empty map, repaired as the map fills in).
  std::optional<OnlineMap> online_map;
  std::unique_ptr<planning::MultiModalPlanner> live_mm;
  const double wall_start = wall.now();  // the given roadmap is built once per scenario
  if (online) {
    // The distance field is read by the roadmap and its plans only, never while driving: it is
    // brought up to date whenever the executive is not driving (below).
    mapping::LiveMapParams lp = mapping::LiveMapParams::fromScenario(sc);
    lp.lazy_distance_field = true;
    online_map.emplace(lp, opt.online);
    if (opt.policy == Policy::kEnergyOptimal) {
      const double t0 = core::threadCpuMs();
      live_mm = std::make_unique<planning::MultiModalPlanner>(sc, online_map->live().maps());
      live_mm->build();
      out.stages.roadmap_ms += core::threadCpuMs() - t0;
    }
  }
  const mapping::ScenarioMaps& maps = online ? online_map->live().maps() : mw.maps();
  const planning::MultiModalPlanner* mm = nullptr;
  if (opt.policy == Policy::kEnergyOptimal) mm = online ? live_mm.get() : &mw.multimodal();
  Executive exec({&clock, &fc, &base, &loc, &sc.robot, &maps, mm}, opt.policy, opt.executive);
  RunRecorder recorder(sc, opt.log_path);
  recorder.world(0.0, sim.world());
  if (mm) recorder.roadmap(0.0, *mm);
  bool map_changed_for_log = true;
  int rebuilds = 0;
  bool roadmap_stale = false;
  // After a loop closure: the live map re-assembled from the keyframes at their corrected poses.
  bool reanchored = false;
  if (online_map && slam_loc && opt.online.reanchor_on_loop_closure) {
    slam_loc->setLoopClosureCallback([&](const slam::SlamSystem& slam) {
      const int cloud_stride = std::max(1, slam.params().cloud_stride_px);
      const int ratio = std::max(1, opt.online.stride / cloud_stride);
      const std::size_t every = static_cast<std::size_t>(ratio) * static_cast<std::size_t>(ratio);
      std::vector<std::pair<core::Pose3, std::vector<Eigen::Vector3f>>> kfs;
      kfs.reserve(slam.keyframes().size());
      for (const auto& kf : slam.keyframes()) {
        std::vector<Eigen::Vector3f> pts;
        pts.reserve(kf.cloud.size() / every + 1);
        for (std::size_t i = 0; i < kf.cloud.size(); i += every)
          pts.push_back(kf.cloud[i]);
        kfs.emplace_back(kf.pose, std::move(pts));
      }
      online_map->reanchor(kfs);
      reanchored = true;
    });
  }

  double last_vision_s = -1.0;
  std::uint64_t frames_seen = 0;
  double total_at_frame = 0.0;
  const auto onboardTotal = [&] {
    double t = out.stages.slam_ms + out.stages.roadmap_ms + out.stages.executive_ms;
    if (online_map) t += online_map->stats().insert_ms + online_map->stats().layers_ms;
    return t;
  };
  auto pump = [&] {
    fc_sim.update();
    fc.update();
    mcu.update();
    base.update();
    // The kernel delivers pty bytes asynchronously: wait until both sides have everything,
    // so the run depends only on simulated time.
    for (int guard = 0; guard < 200 && !mcu_line.isCut(); ++guard) {
      if (base.stats().bytes_rx == mcu.bytesTx() && mcu.bytesRx() == base.stats().bytes_tx) break;
      pollfd fds[2] = {{port.fd(), POLLIN, 0}, {pty.masterFd(), POLLIN, 0}};
      ::poll(fds, 2, 50);
      mcu.update();
      base.update();
    }
    if (use_slam) {
      const double t0 = core::threadCpuMs();
      loc.update();
      out.stages.slam_ms += core::threadCpuMs() - t0;
    } else {
      loc.update();
    }
    // Depth into the live map at the camera pose the robot believes (the SLAM's), or at the
    // true one when the pose is ground truth.
    if (online_map) {
      bool framed = false;
      if (use_slam) {
        if (auto tf = slam_loc->takeTrackedFrame()) {
          online_map->addFrame(tf->frame, tf->camera_pose);
          framed = true;
        }
      } else if (auto f = sim.takeFrame()) {
        online_map->addFrame(*f, f->camera_pose);
        framed = true;
      }
      // Disarmed, the robot is on the ground: where its body stands (the UAS's after a landing:
      // it came down through that column) is free.
      if (framed && !fc.state().armed) {
        if (const auto e = loc.latest()) {
          const core::Pose3& b = e->pose;
          const bool uas = base.status().configuration == robot::LocomotionMode::kAir;
          online_map->robotStandsAt({b.position.x(), b.position.y(), b.yaw()},
                                    uas ? sc.robot.uas : sc.robot.ugv);
        }
      }
    }
    if (use_camera && sim.camera().framesRendered() > frames_seen) {
      frames_seen = sim.camera().framesRendered();
      const double total = onboardTotal();
      out.stages.per_frame_ms.push_back(static_cast<float>(total - total_at_frame));
      total_at_frame = total;
    }
    // The vision pose relay (mavros' vision_pose): every new SLAM pose to the autopilot, with
    // its capture time.
    if (slam_loc) {
      const auto e = slam_loc->latest();
      if (e && e->stamp_s > last_vision_s) {
        fc.sendVisionPose(e->pose, e->stamp_s);
        last_vision_s = e->stamp_s;
      }
    }
  };

  // One sample for the log and the report: truth, the pose the executive is given, the mode.
  const auto record = [&](double t) {
    const auto& v = sim.vehicle();
    RecorderSample smp;
    smp.t = t;
    smp.truth = v.pose();
    if (const auto e = loc.latest()) smp.estimate = e->pose;
    const auto m = v.morphState();
    smp.mode = !v.airState().landed ? "air" : !m.configuration ? "transition" : "ground";
    smp.energy_j = v.battery().energyDrawnJ();
    smp.power_w = v.powerW();
    smp.soc = v.battery().stateOfCharge();
    smp.voltage = v.battery().voltage();
    recorder.step(smp, exec);
    if (!recorder.linksDue(t)) return;
    const auto& ls = fc.linkStats();
    const auto& ps = fc.parserStats();
    const auto& ms = base.stats();
    recorder.links(t, {{{"frames_sent", ls.frames_sent},
                        {"frames_write_failed", ls.frames_write_failed},
                        {"vision_frames_sent", ls.vision_frames_sent},
                        {"frames_received", ps.frames_v2 + ps.frames_v1},
                        {"bad_crc", ps.bad_crc},
                        {"bytes_discarded", ps.bytes_discarded}},
                       {{"bytes_rx", ms.bytes_rx},
                        {"bytes_tx", ms.bytes_tx},
                        {"frames_tx", ms.frames_tx},
                        {"frames_lost", ms.frames_lost},
                        {"link_losses", ms.link_losses},
                        {"status_rx", ms.status_rx}}});
  };
  out.policy = std::string(policyName(opt.policy));
  out.scenario = sc.name;
  std::optional<double> takeoff_s;
  bool prev_air = false;
  std::size_t reached = 0;
  double energy_mark = 0.0;
  const std::int64_t tick_ns = core::secondsToNs(opt.executive.tick_s);
  std::int64_t next_tick = 0;
  std::vector<bool> placed(opt.world_changes.size(), false);
  FlightTrackingMeter tracking;
  pump();
  exec.start(sc.goals);
  while (!exec.finished() && sim.time() < opt.time_limit_s) {
    sim.step();
    const bool in_air = !sim.vehicle().airState().landed;
    if (in_air && !prev_air && !takeoff_s) takeoff_s = sim.time();
    prev_air = in_air;
    const double t = sim.time();
    for (std::size_t i = 0; i < opt.world_changes.size(); ++i) {
      const WorldChange& c = opt.world_changes[i];
      const std::optional<double> zero = c.after_takeoff ? takeoff_s : std::optional<double>(0.0);
      if (!placed[i] && zero && t >= *zero + c.at_s) {
        sim.addSolid(c.solid);
        placed[i] = true;
        recorder.world(t, sim.world());
      }
    }
    const auto& f = opt.faults;
    if (f.fc_mute_after_takeoff && takeoff_s && t >= *takeoff_s + *f.fc_mute_after_takeoff)
      fc_sim.faults().mute = true;
    if (f.fc_drop_acks_at && t >= *f.fc_drop_acks_at) fc_sim.faults().drop_acks = true;
    if (f.mcu_cut_at && t >= *f.mcu_cut_at) mcu_line.cut();
    if (f.loc_drop_after_takeoff && takeoff_s && !lf.drop_after_s) {
      lf.drop_after_s = *takeoff_s + *f.loc_drop_after_takeoff;
      loc.faults() = lf;
    }
    pump();
    if (clock.nowNs() >= next_tick) {
      next_tick = clock.nowNs() + tick_ns;
      if (reanchored) {
        reanchored = false;
        map_changed_for_log = true;
        roadmap_stale = live_mm != nullptr;
        ++out.map_changes;
        exec.notifyMapChanged("live map re-anchored after a loop closure");
      }
      if (online_map && online_map->flushIfDue(t)) {
        map_changed_for_log = true;
        roadmap_stale = live_mm != nullptr;
        ++out.map_changes;
        exec.notifyMapChanged("live map updated");
      }
      if (online_map && exec.state() != mission::State::kDriving) online_map->syncDistanceField();
      // The roadmap follows the live map when the executive is about to plan on it. Rebuilt, not
      // repaired: on a lazy roadmap repairRoadmap validates every edge and adds nodes each time
      // (cast_arena, 78 repairs: 55 ms for the first, 5 s on average), a lazy build 40-50 ms.
      if (roadmap_stale && exec.state() == mission::State::kPlanning) {
        const double t0 = core::threadCpuMs();
        live_mm->build();
        out.stages.roadmap_ms += core::threadCpuMs() - t0;
        recorder.roadmap(t, *live_mm);
        ++rebuilds;
        roadmap_stale = false;
      }
      const double t0 = core::threadCpuMs();
      exec.tick();
      out.stages.executive_ms += core::threadCpuMs() - t0;
      tracking.sample(t, sim.world(), sim.vehicle(), exec);
      std::size_t now_reached = 0;
      for (const auto& g : exec.goals())
        now_reached += g.reached;
      if (now_reached > reached) {
        reached = now_reached;
        const double e = sim.vehicle().battery().energyDrawnJ();
        out.goals.push_back({exec.goals()[reached - 1], e - energy_mark});
        energy_mark = e;
      }
      record(t);
      recorder.maps(t, maps, map_changed_for_log);
      map_changed_for_log = false;
    }
  }
  // Let the last commands settle (wheels stop on the watchdog) before reading the battery.
  for (int i = 0; i < 400; ++i) {
    sim.step();
    pump();
  }
  const auto& bat = sim.vehicle().battery();
  for (std::size_t i = out.goals.size(); i < exec.goals().size(); ++i)
    out.goals.push_back(
        {exec.goals()[i], i == out.goals.size() ? bat.energyDrawnJ() - energy_mark : 0.0});
  out.outcome = exec.finished() ? exec.outcome() : "failed:time_limit";
  out.transitions = exec.transitions();
  out.morphs = exec.morphCount();
  out.measured_ground_j = bat.energyJ(sim::EnergyBucket::kGround);
  out.measured_air_j = bat.energyJ(sim::EnergyBucket::kAir);
  out.measured_transition_j = bat.energyJ(sim::EnergyBucket::kTransition);
  for (const auto& g : exec.goals()) {
    out.predicted_ground_j += g.predicted_ground_j;
    out.predicted_air_j += g.predicted_air_j;
    out.predicted_transition_j += g.predicted_transition_j;
  }
  out.collisions = sim.collisionCount();
  out.flight = tracking.result();
  for (const auto& e : sim.eventLog())
    if (sim::isFailure(e.type)) {
      // Safety before success: the executive cannot know of a collision, fall or hard landing
      // the simulator recorded, and a run with one is never a success (the first one names it).
      if (out.outcome == "success")
        out.outcome = "failed:" + std::string(sim::eventTypeName(e.type));
      char where[96];
      std::snprintf(where, sizeof where, " at t=%.2f s (%.2f, %.2f, %.2f)",
                    1e-9 * static_cast<double>(e.stamp_ns), e.position.x(), e.position.y(),
                    e.position.z());
      out.sim_failures.push_back(std::string(sim::eventTypeName(e.type)) + where +
                                 (e.text.empty() ? "" : ": " + e.text));
    }
  out.sim_time_s = sim.time();
  out.wall_time_s = wall.now() - wall_start;
  out.trajectory_csv = sim.trajectoryCsv();
  if (online_map) {
    out.online_map = mapReport(*online_map, mw.maps(), rebuilds);
    out.stages.map_insert_ms = online_map->stats().insert_ms;
    out.stages.map_layers_ms = online_map->stats().layers_ms;
  }
  if (use_camera) out.stages.camera_frames = static_cast<int>(sim.camera().framesRendered());
  if (slam_loc) {
    out.slam = slam_loc->accuracy();
    out.slam_csv = slam_loc->traceCsv();
    out.slam_stats = slam_loc->slam().stats();
  }
  const sim::AirState air = sim.vehicle().airState();
  out.final_position = sim.vehicle().pose().position;
  out.final_speed = sim.vehicle().velocity().norm();
  out.final_landed = air.landed;
  out.final_armed = air.armed;
  out.final_configuration = sim.vehicle().morphState().configuration;
  record(sim.time());
  recorder.maps(sim.time(), maps, true, /*force=*/true);
  out.report = recorder.finish(sim.time(), exec);
  out.log = recorder.logCounts();
  return out;
}

bool FaultSpec::empty() const {
  return !fc_mute_after_takeoff && !fc_drop_acks_at && !mcu_cut_at && !loc_drop_at &&
         !loc_drop_after_takeoff && !loc_jump_at && !loc_reset_at && !battery_soc && !jam_joint;
}

FaultSpec parseFaultSpec(const std::string& text) {
  FaultSpec f;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, end - pos);
    pos = end + 1;
    if (item.empty()) continue;
    const auto num = [&](const std::string& v) {
      std::size_t used = 0;
      double x = 0.0;
      try {
        x = std::stod(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || v.empty() || !(x >= 0.0))
        throw std::invalid_argument("fault '" + item + "': expected a non-negative number");
      return x;
    };
    const auto at = item.find('@'), eq = item.find('=');
    const std::string key = item.substr(0, std::min(at, eq));
    if (at != std::string::npos) {
      const std::string when = item.substr(at + 1);
      const bool air = when.rfind("air+", 0) == 0;
      const double t = num(air ? when.substr(4) : when);
      if (key == "fc_mute" && air)
        f.fc_mute_after_takeoff = t;
      else if (key == "fc_drop_acks" && !air)
        f.fc_drop_acks_at = t;
      else if (key == "mcu_cut" && !air)
        f.mcu_cut_at = t;
      else if (key == "loc_drop")
        (air ? f.loc_drop_after_takeoff : f.loc_drop_at) = t;
      else if (key == "loc_jump" && !air)
        f.loc_jump_at = t;
      else if (key == "loc_reset" && !air)
        f.loc_reset_at = t;
      else
        throw std::invalid_argument("unknown fault '" + item + "'");
    } else if (eq != std::string::npos) {
      const double v = num(item.substr(eq + 1));
      if (key == "battery" && v <= 1.0)
        f.battery_soc = v;
      else if (key == "jam_joint" && v < robot::kJointCount && v == std::floor(v))
        f.jam_joint = static_cast<int>(v);
      else
        throw std::invalid_argument("unknown or out-of-range fault '" + item + "'");
    } else {
      throw std::invalid_argument("fault '" + item + "': expected NAME@TIME or NAME=VALUE");
    }
  }
  return f;
}

}  // namespace morphnav::stack
