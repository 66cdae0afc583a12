#include "stack/run_recorder.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <sstream>

#include "bridge/foxglove.hpp"
#include "core/clock.hpp"

namespace morphnav::stack {

using nlohmann::json;
namespace fg = bridge::foxglove;

namespace {

/// Adds the calling thread's CPU time of its scope to `total_ms` (what recording costs).
class CpuTimer {
 public:
  explicit CpuTimer(double& total_ms) : total_(total_ms), t0_(core::threadCpuMs()) {}
  ~CpuTimer() { total_ += core::threadCpuMs() - t0_; }
  CpuTimer(const CpuTimer&) = delete;
  CpuTimer& operator=(const CpuTimer&) = delete;

 private:
  double& total_;
  double t0_;
};

constexpr const char* kMapFrame = "map";
// The report's colour contract (web/report/DATA_FORMAT.md), also used in the log.
const fg::Rgba kGround = fg::Rgba::hex("#1f77b4"), kAir = fg::Rgba::hex("#d62728"),
               kTransition = fg::Rgba::hex("#2ca02c"), kWall = fg::Rgba::hex("#9e9e9e", 0.6),
               kGoal = fg::Rgba::hex("#ff7f0e"), kTrajectory = fg::Rgba::hex("#ff7f0e");

double r3(double v) {
  return std::round(v * 1000.0) / 1000.0;
}
json xyz(const core::Vec3& p) {
  return json::array({r3(p.x()), r3(p.y()), r3(p.z())});
}
const fg::Rgba& modeColour(const std::string& mode) {
  return mode == "air" ? kAir : mode == "transition" ? kTransition : kGround;
}

/// Schemas of our own topics (JSON Schema; Foxglove plots their fields by path).
json ownSchema(const std::string& name) {
  const json num = {{"type", "number"}}, str = {{"type", "string"}}, obj = {{"type", "object"}};
  if (name == "morphnav.ExecutiveState")
    return {{"title", name},
            {"type", "object"},
            {"properties",
             {{"t", num},
              {"state", str},
              {"mode", str},
              {"goal", num},
              {"leg", num},
              {"reference", {{"type", {"array", "null"}}}}}}};
  if (name == "morphnav.Battery")
    return {{"title", name},
            {"type", "object"},
            {"properties",
             {{"t", num}, {"energy_j", num}, {"power_w", num}, {"soc", num}, {"voltage", num}}}};
  return {{"title", name},
          {"type", "object"},
          {"properties", {{"t", num}, {"mavlink", obj}, {"mcu", obj}}}};
}

json columns(std::initializer_list<const char*> names) {
  json o = json::object();
  for (const char* n : names)
    o[n] = json::array();
  return o;
}

/// The legs as segments coloured by mode; a drive leg along its grid A* path once it has one.
json planSegments(const std::vector<mission::Leg>& legs, const core::Vec3& start,
                  const std::map<std::size_t, std::vector<core::Vec2>>& drive_paths) {
  json segs = json::array();
  core::Vec3 prev = start;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const mission::Leg& l = legs[i];
    json pts = json::array();
    std::string mode = "ground";
    switch (l.kind) {
      case mission::Leg::Kind::kDrive: {
        pts.push_back(xyz(prev));
        const auto path = drive_paths.find(i);
        if (path != drive_paths.end())
          for (const auto& p : path->second)
            pts.push_back(xyz({p.x(), p.y(), l.target.z()}));
        pts.push_back(xyz(l.target));
        break;
      }
      case mission::Leg::Kind::kMorph:
        mode = "transition";
        pts.push_back(xyz(l.target));
        break;
      case mission::Leg::Kind::kFly:
        mode = "air";
        pts.push_back(xyz(prev));
        pts.push_back(xyz(prev + core::Vec3(0, 0, l.takeoff_altitude)));
        for (const auto& p : l.route)
          pts.push_back(xyz(p));
        pts.push_back(xyz(l.target));
        break;
    }
    segs.push_back({{"mode", mode}, {"points", std::move(pts)}});
    prev = l.target;
  }
  return segs;
}

std::vector<core::Vec3> points(const json& pts) {
  std::vector<core::Vec3> v;
  for (const auto& p : pts)
    v.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  return v;
}

}  // namespace

RunRecorder::RunRecorder(const world::Scenario& scenario, const std::filesystem::path& mcap_path,
                         RecorderParams params)
    : scenario_(scenario), params_(params) {
  traj_ = columns({"t", "x", "y", "z", "yaw", "mode", "state", "ref_x", "ref_y", "ref_z",
                   "energy_j", "power_w"});
  est_ = columns({"t", "x", "y", "z", "yaw"});
  if (!mcap_path.empty()) mcap_ = std::make_unique<bridge::McapWriter>(mcap_path);
}

RunRecorder::~RunRecorder() = default;

json RunRecorder::logCounts() const {
  if (!mcap_) return nullptr;
  json topics = json::object();
  for (const auto& [topic, id] : channels_)
    topics[topic] = mcap_->messageCount(id);
  return {{"file", "log.mcap"},
          {"messages", mcap_->messageCount()},
          {"schemas", mcap_->schemaCount()},
          {"channels", channels_.size()},
          {"chunks", mcap_->chunkCount()},
          {"bytes", mcap_->bytesWritten()},
          {"recorder_cpu_ms", cpu_ms_},
          {"topics", topics}};
}

std::uint16_t RunRecorder::channel(const std::string& topic, const std::string& schema_name) {
  const auto c = channels_.find(topic);
  if (c != channels_.end()) return c->second;
  auto s = schemas_.find(schema_name);
  if (s == schemas_.end()) {
    const bool ours = schema_name.rfind("morphnav.", 0) == 0;
    const std::string text = ours ? ownSchema(schema_name).dump() : fg::schema(schema_name);
    s = schemas_.emplace(schema_name, mcap_->addSchema(schema_name, "jsonschema", text)).first;
  }
  return channels_[topic] = mcap_->addChannel(topic, s->second, "json");
}

void RunRecorder::logJson(std::uint16_t ch, double t, const json& msg) {
  mcap_->write(ch, static_cast<std::uint64_t>(std::llround(std::max(0.0, t) * 1e9)), msg.dump());
}

void RunRecorder::world(double t, const world::World& w) {
  json solids = json::array();
  std::vector<json> entities;
  json walls = fg::entity(t, kMapFrame, "world");
  for (const auto& s : w.solids()) {
    const core::Vec3 size = 2.0 * s.half_extents;
    const bool cylinder = s.kind == world::ShapeKind::kCylinder;
    solids.push_back({{"name", s.name},
                      {"kind", cylinder ? "cylinder" : "box"},
                      {"center", xyz(s.center)},
                      {"size", xyz(size)},
                      {"yaw", r3(s.yaw)}});
    if (cylinder) {
      walls["cylinders"].push_back(fg::cylinder(s.center, size, kWall));
    } else {
      walls["cubes"].push_back(fg::cube(s.center, size, s.yaw, kWall));
    }
  }
  entities.push_back(std::move(walls));
  json goals = fg::entity(t, kMapFrame, "goals");
  for (const auto& g : scenario_.goals) {
    goals["spheres"].push_back(fg::sphere(g.position, 0.2, kGoal));
    goals["texts"].push_back(fg::text(g.position + core::Vec3(0, 0, 0.3), g.name, kGoal, 14));
  }
  entities.push_back(std::move(goals));
  const core::Aabb& b = w.bounds();
  world_ = {{"bounds", {{"min", xyz(b.min)}, {"max", xyz(b.max)}}}, {"solids", std::move(solids)}};
  if (mcap_)
    logJson(channel("/world", "foxglove.SceneUpdate"), t, fg::sceneUpdate(t, entities, true));
}

void RunRecorder::step(const RecorderSample& s, const mission::Executive& exec) {
  const CpuTimer timer(cpu_ms_);
  // Transitions as they happen (foxglove.Log: the Log panel lists the mission's story).
  const auto& log = exec.transitions();
  for (; transitions_logged_ < log.size(); ++transitions_logged_) {
    const auto& tr = log[transitions_logged_];
    if (!mcap_) continue;
    const int level = tr.to == mission::State::kAborted ? 4 : 2;
    logJson(channel("/executive/transitions", "foxglove.Log"), tr.time_s,
            fg::log(tr.time_s, level, "executive",
                    std::string(mission::stateName(tr.from)) + " -> " +
                        std::string(mission::stateName(tr.to)) + ": " + tr.reason));
  }
  plan(s.t, exec);
  if (mcap_ && s.t >= next_flush_t_) {
    // A killed run loses at most this much of its log.
    mcap_->flush();
    next_flush_t_ = s.t + params_.flush_period_s;
  }
  if (s.t + 1e-9 < next_pose_t_) return;
  next_pose_t_ = s.t + 1.0 / params_.pose_rate_hz;
  const auto ref = exec.reference();
  const std::string state(mission::stateName(exec.state()));
  traj_["t"].push_back(r3(s.t));
  traj_["x"].push_back(r3(s.truth.position.x()));
  traj_["y"].push_back(r3(s.truth.position.y()));
  traj_["z"].push_back(r3(s.truth.position.z()));
  traj_["yaw"].push_back(r3(s.truth.yaw()));
  traj_["mode"].push_back(s.mode);
  traj_["state"].push_back(state);
  traj_["ref_x"].push_back(ref ? json(r3(ref->x())) : json(nullptr));
  traj_["ref_y"].push_back(ref ? json(r3(ref->y())) : json(nullptr));
  traj_["ref_z"].push_back(ref ? json(r3(ref->z())) : json(nullptr));
  traj_["energy_j"].push_back(r3(s.energy_j));
  traj_["power_w"].push_back(r3(s.power_w));
  if (s.estimate) {
    est_["t"].push_back(r3(s.t));
    est_["x"].push_back(r3(s.estimate->position.x()));
    est_["y"].push_back(r3(s.estimate->position.y()));
    est_["z"].push_back(r3(s.estimate->position.z()));
    est_["yaw"].push_back(r3(s.estimate->yaw()));
  }
  if (!mcap_) return;
  logJson(channel("/pose/truth", "foxglove.PoseInFrame"), s.t,
          fg::poseInFrame(s.t, kMapFrame, s.truth));
  trajectoryPiece(s.t, s.truth.position, false);
  const core::Pose3 believed = s.estimate ? *s.estimate : s.truth;
  if (s.estimate)
    logJson(channel("/pose/estimate", "foxglove.PoseInFrame"), s.t,
            fg::poseInFrame(s.t, kMapFrame, *s.estimate));
  // TF: map -> base_link where the robot believes it is (what its planners act on).
  logJson(channel("/tf", "foxglove.FrameTransform"), s.t,
          fg::frameTransform(s.t, kMapFrame, "base_link", believed));
  logJson(channel("/executive/state", "morphnav.ExecutiveState"), s.t,
          {{"t", s.t},
           {"state", state},
           {"mode", s.mode},
           {"goal", exec.goals().size()},
           {"leg", exec.legIndex()},
           {"reference", ref ? xyz(*ref) : json(nullptr)}});
  logJson(channel("/battery", "morphnav.Battery"), s.t,
          {{"t", s.t},
           {"energy_j", s.energy_j},
           {"power_w", s.power_w},
           {"soc", s.soc},
           {"voltage", s.voltage}});
}

void RunRecorder::trajectoryPiece(double t, const core::Vec3& p, bool last) {
  // The executed path as one entity per second of it (entities stay until deleted), so the log
  // grows with the path instead of re-sending it whole.
  piece_.push_back(p);
  if (piece_.size() < 2 || (!last && t + 1e-9 < next_piece_t_)) return;
  next_piece_t_ = t + 1.0;
  json e = fg::entity(t, kMapFrame, "trajectory/" + std::to_string(pieces_++));
  e["lines"].push_back(fg::line(piece_, kTrajectory, 0.03));
  logJson(channel("/trajectory", "foxglove.SceneUpdate"), t,
          fg::sceneUpdate(t, {std::move(e)}, false));
  piece_ = {piece_.back()};  // the next piece starts where this one ends
}

void RunRecorder::plan(double t, const mission::Executive& exec) {
  const auto& legs = exec.legs();
  if (legs.empty()) return;
  // A new plan: other legs (a goal's plan, or a re-plan). The same plan refined: the grid A*
  // path of a drive leg once it starts (or is re-planned) — kept per leg, so that the record a
  // goal ends with shows every drive as driven.
  std::ostringstream key;
  for (const auto& l : legs) {
    key << static_cast<int>(l.kind) << ',' << r3(l.target.x()) << ',' << r3(l.target.y()) << ','
        << r3(l.target.z()) << ',' << l.route.size() << '|';
  }
  const bool new_plan = key.str() != plan_key_;
  bool refined = false;
  if (new_plan) {
    plan_key_ = key.str();
    drive_paths_.clear();
    plan_start_ = traj_["t"].empty()
                      ? scenario_.start.position
                      : core::Vec3(traj_["x"].back().get<double>(), traj_["y"].back().get<double>(),
                                   traj_["z"].back().get<double>());
  }
  const std::size_t i = exec.legIndex();
  if (i < legs.size() && legs[i].kind == mission::Leg::Kind::kDrive && !exec.drivePath().empty()) {
    auto& known = drive_paths_[i];
    if (known != exec.drivePath()) {
      known = exec.drivePath();
      refined = true;
    }
  }
  if (!new_plan && !refined) return;
  std::size_t goal = 0;
  while (goal < exec.goals().size() && exec.goals()[goal].reached)
    ++goal;
  json segs = planSegments(legs, plan_start_, drive_paths_);
  if (mcap_) {
    json e = fg::entity(t, kMapFrame, "plan");
    for (const auto& sg : segs) {
      const auto pts = points(sg["points"]);
      const std::string mode = sg["mode"];
      if (pts.size() == 1) {
        e["spheres"].push_back(fg::sphere(pts.front(), 0.25, modeColour(mode)));
      } else {
        e["lines"].push_back(fg::line(pts, modeColour(mode), 0.05));
      }
    }
    logJson(channel("/plan", "foxglove.SceneUpdate"), t, fg::sceneUpdate(t, {std::move(e)}, true));
  }
  if (new_plan || plans_.empty()) {
    const auto& log = exec.transitions();
    plans_.push_back({{"t", r3(t)},
                      {"goal", goal},
                      {"reason", log.empty() ? "" : log.back().reason},
                      {"segments", std::move(segs)}});
  } else {
    plans_.back()["segments"] = std::move(segs);
  }
}

void RunRecorder::maps(double t, const mapping::ScenarioMaps& maps, bool changed, bool force) {
  map_pending_ = map_pending_ || changed;
  // Without a log only the end matters (the report's occupancy).
  if (!force && (!mcap_ || !map_pending_ || t + 1e-9 < next_map_t_)) return;
  const CpuTimer timer(cpu_ms_);
  map_pending_ = false;
  next_map_t_ = t + params_.map_period_s;
  std::vector<Eigen::Vector3f> cloud;
  const auto& tree = maps.occupancy.tree();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it))
      cloud.emplace_back(static_cast<float>(it.getX()), static_cast<float>(it.getY()),
                         static_cast<float>(it.getZ()));
  if (cloud.size() > params_.max_cloud_points) {
    const std::size_t stride =
        (cloud.size() + params_.max_cloud_points - 1) / params_.max_cloud_points;
    std::vector<Eigen::Vector3f> sub;
    for (std::size_t i = 0; i < cloud.size(); i += stride)
      sub.push_back(cloud[i]);
    cloud.swap(sub);
  }
  if (force) {
    json pts = json::array();
    for (const auto& p : cloud)
      pts.push_back(xyz(p.cast<double>()));
    occupancy_ = {{"resolution", maps.occupancy.resolution()}, {"points", std::move(pts)}};
  }
  if (!mcap_) return;
  logJson(channel("/map/occupancy", "foxglove.PointCloud"), t, fg::pointCloud(t, kMapFrame, cloud));
  const auto& cm = maps.costmap.costmap();
  const std::vector<std::uint8_t> cells(cm.data(), cm.data() + cm.cellCount());
  logJson(channel("/map/costmap", "foxglove.Grid"), t,
          fg::grid(t, kMapFrame, {cm.origin().x(), cm.origin().y(), maps.costmap.groundHeight()},
                   cm.resolution(), static_cast<std::uint32_t>(cm.sizeX()), cells, "cost"));
}

void RunRecorder::roadmap(double t, const planning::MultiModalPlanner& mm) {
  const CpuTimer timer(cpu_ms_);
  roadmap_src_ = &mm;
  roadmap_pending_ = true;
  logRoadmap(t, false);
}

void RunRecorder::logRoadmap(double t, bool force) {
  // A live roadmap is rebuilt before most plans: logged at most every map period, the last one
  // always (finish).
  if (!mcap_ || !roadmap_pending_ || !roadmap_src_ || (!force && t + 1e-9 < next_roadmap_t_))
    return;
  roadmap_pending_ = false;
  next_roadmap_t_ = t + params_.map_period_s;
  json e = fg::entity(t, kMapFrame, "roadmap");
  const auto lists = roadmapEdges(roadmap_src_->roadmap());
  for (int air = 0; air < 2; ++air) {
    std::vector<core::Vec3> seg;
    for (const auto& [a, b] : lists[air]) {
      seg.push_back(roadmap_src_->roadmap().nodes[a].position);
      seg.push_back(roadmap_src_->roadmap().nodes[b].position);
    }
    const fg::Rgba& c = air ? kAir : kGround;
    if (!seg.empty()) e["lines"].push_back(fg::line(seg, {c.r, c.g, c.b, 0.25}, 0.01, 2));
  }
  logJson(channel("/roadmap", "foxglove.SceneUpdate"), t, fg::sceneUpdate(t, {std::move(e)}, true));
}

RunRecorder::EdgeLists RunRecorder::roadmapEdges(const planning::Roadmap& rm) const {
  // Each undirected edge once per mode, subsampled evenly to the drawing budget.
  EdgeLists lists;
  for (int air = 0; air < 2; ++air) {
    const auto& adj = rm.adjacency(air == 1);
    for (std::size_t i = 0; i + 1 < adj.offsets.size(); ++i)
      for (const auto* e = adj.begin(i); e != adj.end(i); ++e)
        if (e->to > i) lists[air].emplace_back(static_cast<std::uint32_t>(i), e->to);
  }
  const std::size_t total = lists[0].size() + lists[1].size();
  const std::size_t budget = std::max<std::size_t>(1, params_.max_roadmap_edges);
  const std::size_t stride = (total + budget - 1) / budget;
  if (stride <= 1) return lists;
  for (auto& l : lists) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> kept;
    for (std::size_t k = 0; k < l.size(); k += stride)
      kept.push_back(l[k]);
    l.swap(kept);
  }
  return lists;
}

json RunRecorder::roadmapJson() const {
  if (!roadmap_src_) return nullptr;
  const auto& rm = roadmap_src_->roadmap();
  json nodes = json::array();
  for (const auto& n : rm.nodes) {
    json v = xyz(n.position);
    v.push_back(n.kind == planning::NodeKind::kAir ? 1 : 0);
    nodes.push_back(std::move(v));
  }
  json list = json::array();
  for (const auto& l : roadmapEdges(rm))
    for (const auto& [a, b] : l)
      list.push_back({a, b});
  return {{"nodes", std::move(nodes)}, {"edges", std::move(list)}};
}

void RunRecorder::links(double t, const RecorderLinks& l) {
  if (!linksDue(t)) return;
  const CpuTimer timer(cpu_ms_);
  next_link_t_ = t + params_.link_period_s;
  logJson(channel("/links", "morphnav.LinkStats"), t,
          {{"t", t}, {"mavlink", l.mavlink}, {"mcu", l.mcu}});
}

json RunRecorder::finish(double t, const mission::Executive& exec) {
  const CpuTimer timer(cpu_ms_);
  plan(t, exec);
  if (mcap_ && !traj_["t"].empty())
    trajectoryPiece(t,
                    {traj_["x"].back().get<double>(), traj_["y"].back().get<double>(),
                     traj_["z"].back().get<double>()},
                    true);
  logRoadmap(t, true);
  roadmap_ = roadmapJson();
  const auto& p = exec.params();
  if (mcap_) {
    mcap_->close();
  }
  return {{"world", world_},        {"tolerance", {{"xy", p.arrival_xy_m}, {"z", p.arrival_z_m}}},
          {"trajectory", traj_},    {"estimate", est_["t"].empty() ? json(nullptr) : est_},
          {"plans", plans_},        {"roadmap", roadmap_},
          {"occupancy", occupancy_}};
}

}  // namespace morphnav::stack
