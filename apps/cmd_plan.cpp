// `morphnav plan SCENARIO [--from X,Y,Z] [--to X,Y,Z] [--json]`: energy-optimal multi-modal
// plan on the MM-PRM, with the ground-only plan and the paper's experiment policy for comparison.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "mission/mission_types.hpp"
#include "planning/grid_astar.hpp"
#include "planning/multimodal_planner.hpp"

namespace morphnav::cli {
namespace {

struct PlanArgs {
  std::string scenario;
  std::string from, to;
  int ground_nodes = -1, air_nodes = -1;
  double radius = -1.0;
  std::uint64_t seed = 1;
  std::string roadmap_in, roadmap_out;
  bool lazy = false;
  bool json = false;
};

nlohmann::json planJson(const planning::MultiModalPlan& p) {
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : p.segments) {
    nlohmann::json wps = nlohmann::json::array();
    for (const auto& w : s.waypoints)
      wps.push_back({w.x(), w.y(), w.z()});
    nlohmann::json js = {{"mode", std::string(planning::segmentModeWord(s.mode))},
                         {"length_m", s.length_m},
                         {"energy_j", s.energy_j},
                         {"waypoints", wps}};
    if (s.mode == planning::SegmentMode::kTransition) {
      js["to"] = std::string(robot::configurationName(s.morph_to));
    }
    segs.push_back(js);
  }
  nlohmann::json j = {{"feasible", p.feasible},
                      {"energy_j",
                       {{"total", p.energyTotal()},
                        {"ground", p.energy_ground_j},
                        {"air", p.energy_air_j},
                        {"transition", p.energy_transition_j}}},
                      {"transitions", p.transitions},
                      {"segments", segs},
                      {"plan_time_ms", p.plan_time_ms},
                      {"expansions", p.expansions}};
  if (!p.feasible) j["reason"] = p.reason;
  return j;
}

/// The paper's experiment: drive when the ground planner finds a path, else morph, take off to
/// the fixed height, fly straight to the target, land.
nlohmann::json paperPolicy(const world::Scenario& sc, const mapping::ScenarioMaps& maps,
                           const planning::MultiModalPlanner& mm, const core::Vec3& from,
                           const core::Vec3& to) {
  planning::GridAStar astar;
  const auto ground = astar.plan(maps.costmap.costmap(), from.head<2>(), to.head<2>());
  const auto& e = mm.energy();
  if (ground.ok()) {
    return {{"mode", "ground"},
            {"feasible", true},
            {"length_m", ground.length_m},
            {"energy_j", e.groundCostPerMetre() * ground.length_m}};
  }
  const double h = sc.world.groundHeight() + sc.robot.air.takeoff_altitude;
  const core::Vec3 up(from.x(), from.y(), h), over(to.x(), to.y(), h);
  const double energy =
      e.transitionCost(robot::LocomotionMode::kGround, robot::LocomotionMode::kAir) +
      e.flyingEdgeCost(from, up) + e.flyingEdgeCost(up, over) + e.flyingEdgeCost(over, to);
  // The whole flight, not the level leg alone: the climb from above the take-off point and the
  // descent to above the target too (a roof over the target). From the roadmap's take-off
  // height, where the UAS sphere (with its clearance margin) is clear of the surface it stands
  // on, and at least the executive's LAND hand-over height.
  const double hop = std::max(mission::ExecutiveParams{}.land_handover_height_m,
                              planning::takeoffHeight(mm.context()));
  const auto& air = *mm.context().air;
  const bool climb = air.motionValid(from + core::Vec3(0, 0, hop), up);
  const bool level = air.motionValid(up, over);
  const bool descent = air.motionValid(over, to + core::Vec3(0, 0, hop));
  const bool clear = climb && level && descent;
  const char* note = clear    ? "straight flight at the fixed height is clear"
                     : !climb ? "the climb of the straight flight hits an obstacle (UAS sphere)"
                     : !level ? "straight flight at the fixed height hits an obstacle (UAS sphere)"
                              : "the descent of the straight flight hits an obstacle (UAS sphere)";
  return {{"mode", "air"},
          {"feasible", clear},
          {"altitude_m", h},
          {"length_m", (up - from).norm() + (over - up).norm() + (to - over).norm()},
          {"energy_j", energy},
          {"note", note}};
}

core::Vec3 pointArg(const std::string& text, const std::string& option) {
  const auto v = parseNumbers(text, 3, option);
  return {v[0], v[1], v[2]};
}

int runPlan(const PlanArgs& args) {
  const world::Scenario sc = loadScenarioArg(args.scenario);
  core::Vec3 from = sc.start.position;
  if (!args.from.empty()) from = pointArg(args.from, "--from");
  if (args.to.empty() && sc.goals.empty()) throw InputError("--to is required: no scenario goals");
  core::Vec3 to = args.to.empty() ? sc.goals.front().position : pointArg(args.to, "--to");
  const mapping::ScenarioMaps maps = [&] {
    try {
      return mapping::buildScenarioMaps(sc);
    } catch (const mapping::MapInputError& e) {
      throw InputError(e.what());
    }
  }();
  planning::MmPrmParams params;
  if (args.ground_nodes >= 0) params.ground_nodes = args.ground_nodes;
  if (args.air_nodes >= 0) params.air_nodes = args.air_nodes;
  if (args.radius > 0) params.radius = args.radius;
  params.seed = args.seed;
  if (args.lazy) {
    // One query on a fresh roadmap: its edges are validated as the search needs them, and
    // landmarks (a Dijkstra each over the whole roadmap) would cost more than they save.
    params.lazy_edges = true;
    params.landmarks = 0;
  }
  if (!args.roadmap_out.empty()) {
    // Checked before the roadmap is built (it can take minutes), not after.
    const std::filesystem::path out(args.roadmap_out);
    std::error_code ec;
    if (std::filesystem::is_directory(out, ec))
      throw InputError("--roadmap-out: " + out.string() + " is a directory");
    const bool existed = std::filesystem::exists(out, ec);
    if (!std::ofstream(out, std::ios::app))
      throw InputError("--roadmap-out: cannot write " + out.string());
    if (!existed) std::filesystem::remove(out, ec);
  }
  planning::MultiModalPlanner mm(sc, maps, params);
  double build_ms = 0.0;
  if (!args.roadmap_in.empty()) {
    try {
      mm.load(args.roadmap_in);
    } catch (const planning::RoadmapFileError& e) {
      throw InputError(e.what());
    }
  } else {
    try {
      build_ms = mm.build();
    } catch (const planning::RoadmapBudgetError& e) {
      throw InputError(e.what());
    }
  }
  if (!args.roadmap_out.empty()) mm.save(args.roadmap_out);
  planning::MultiModalQuery q;
  q.start = from;
  q.goal = to;
  const auto plan = mm.plan(q);

  nlohmann::json doc = planJson(plan);
  doc["scenario"] = sc.name;
  doc["from"] = {from.x(), from.y(), from.z()};
  doc["to"] = {to.x(), to.y(), to.z()};
  doc["roadmap"] = {
      {"ground_nodes", mm.roadmap().countNodes(planning::NodeKind::kGround)},
      {"air_nodes", mm.roadmap().countNodes(planning::NodeKind::kAir)},
      {"landing_spots", std::count_if(mm.roadmap().nodes.begin(), mm.roadmap().nodes.end(),
                                      [](const planning::RoadmapNode& n) { return n.landing; })},
      {"ground_edges", mm.roadmap().countEdges(true)},
      {"air_edges", mm.roadmap().countEdges(false)},
      {"radius_m", mm.roadmap().radius},
      {"lazy", args.lazy},
      {"edges_unchecked", mm.roadmap().countUnchecked(true) + mm.roadmap().countUnchecked(false)},
      {"build_ms", build_ms}};
  planning::GridAStar astar;
  const auto ground = astar.plan(maps.costmap.costmap(), from.head<2>(), to.head<2>());
  doc["compare"] = {
      {"ground_only",
       ground.ok()
           ? nlohmann::json{{"feasible", true},
                            {"length_m", ground.length_m},
                            {"energy_j", mm.energy().groundCostPerMetre() * ground.length_m}}
           : nlohmann::json{{"feasible", false},
                            {"reason", std::string(planning::gridPlanStatusName(ground.status))}}},
      {"paper_policy", paperPolicy(sc, maps, mm, from, to)}};
  if (args.json) {
    printJson(doc);
    return plan.feasible ? kExitOk : kExitFailed;
  }
  std::cout << "multi-modal plan in '" << sc.name << "' (" << doc["roadmap"]["ground_nodes"]
            << " ground + " << doc["roadmap"]["air_nodes"]
            << " air nodes, R = " << fmt(mm.roadmap().radius) << " m, built in " << fmt(build_ms, 0)
            << " ms)\n";
  if (!plan.feasible) {
    std::cout << "no plan: " << plan.reason << "\n";
  } else {
    Table t({"#", "mode", "length m", "energy J", "from", "to"});
    int i = 0;
    for (const auto& s : plan.segments) {
      auto p = [](const core::Vec3& v) {
        return "(" + fmt(v.x(), 1) + ", " + fmt(v.y(), 1) + ", " + fmt(v.z(), 1) + ")";
      };
      t.row({std::to_string(++i),
             s.mode == planning::SegmentMode::kTransition
                 ? "morph to " + std::string(robot::configurationName(s.morph_to))
                 : std::string(planning::segmentModeWord(s.mode)),
             fmt(s.length_m), fmt(s.energy_j, 0), p(s.waypoints.front()), p(s.waypoints.back())});
    }
    t.print(std::cout);
    std::cout << "energy: total " << fmt(plan.energyTotal(), 0) << " J (ground "
              << fmt(plan.energy_ground_j, 0) << ", air " << fmt(plan.energy_air_j, 0)
              << ", transitions " << fmt(plan.energy_transition_j, 0) << " x" << plan.transitions
              << "), planned in " << fmt(plan.plan_time_ms, 2) << " ms\n";
  }
  const auto& cmp = doc["compare"];
  std::cout << "compare: ground only "
            << (cmp["ground_only"]["feasible"].get<bool>()
                    ? fmt(cmp["ground_only"]["energy_j"].get<double>(), 0) + " J"
                    : "infeasible (" + cmp["ground_only"]["reason"].get<std::string>() + ")")
            << "; paper policy (" << cmp["paper_policy"]["mode"].get<std::string>() << ") "
            << fmt(cmp["paper_policy"]["energy_j"].get<double>(), 0) << " J"
            << (cmp["paper_policy"]["feasible"].get<bool>() ? "" : " [in collision]") << "\n";
  return plan.feasible ? kExitOk : kExitFailed;
}

}  // namespace

void registerPlanCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<PlanArgs>();
  auto* cmd =
      app.add_subcommand("plan", "Energy-optimal multi-modal plan (MM-PRM + multi-modal A*)");
  cmd->add_option("scenario", args->scenario, "scenario file or builtin name")->required();
  cmd->add_option("--from", args->from, "start X,Y,Z (default: scenario start)");
  cmd->add_option("--to", args->to, "goal X,Y,Z (default: the scenario's first goal)");
  cmd->add_option("--ground-nodes", args->ground_nodes, "N_w ground nodes")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--air-nodes", args->air_nodes, "N_f air nodes")->check(CLI::Range(0, 1000000));
  cmd->add_option("--radius", args->radius, "connection radius R, m")
      ->check(CLI::Range(0.05, 100.0));
  cmd->add_option("--seed", args->seed, "sampling seed")->check(decimalUnsigned());
  cmd->add_option("--roadmap-in", args->roadmap_in, "load a saved roadmap instead of building");
  cmd->add_option("--roadmap-out", args->roadmap_out, "save the roadmap to this file");
  cmd->add_flag("--lazy", args->lazy,
                "Lazy PRM: validate only the edges the query needs, no landmarks (one query on a "
                "fresh roadmap)");
  cmd->add_flag("--json", args->json, "print one JSON document on stdout");
  cmd->callback([args, &exit_code] { exit_code = runGuarded([&] { return runPlan(*args); }); });
}

}  // namespace morphnav::cli
