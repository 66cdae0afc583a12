// `morphnav plan-ground SCENARIO [--from X,Y] [--to X,Y] [--json]`: ground-only A* on the
// scenario's 2.5D costmap (the paper's move_base global planner).

#include <chrono>
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "mapping/scenario_maps.hpp"
#include "planning/grid_astar.hpp"
#include "planning/grid_path_smoother.hpp"

namespace morphnav::cli {
namespace {

struct PlanGroundArgs {
  std::string scenario;
  std::string from, to;
  bool smooth = false;
  bool json = false;
};

int runPlanGround(const PlanGroundArgs& args) {
  const world::Scenario sc = loadScenarioArg(args.scenario);
  core::Vec2 from = sc.start.position.head<2>();
  if (!args.from.empty()) {
    const auto v = parseNumbers(args.from, 2, "--from");
    from = {v[0], v[1]};
  }
  if (args.to.empty() && sc.goals.empty()) {
    throw InputError("--to is required: scenario '" + sc.name + "' has no goals");
  }
  core::Vec2 to = args.to.empty() ? core::Vec2(sc.goals.front().position.head<2>()) : core::Vec2();
  if (!args.to.empty()) {
    const auto v = parseNumbers(args.to, 2, "--to");
    to = {v[0], v[1]};
  }
  mapping::ScenarioMaps maps = [&] {
    try {
      return mapping::buildScenarioMaps(sc, {false, false});
    } catch (const mapping::MapInputError& e) {
      throw InputError(e.what());
    }
  }();
  const mapping::Costmap2D& costmap = maps.costmap.costmap();
  planning::GridAStar astar;
  const auto t0 = std::chrono::steady_clock::now();
  const planning::GridPlanResult r = astar.plan(costmap, from, to);
  std::vector<core::Vec2> path = r.points;
  if (r.ok() && args.smooth) path = planning::smoothGridPath(astar, costmap, r, {});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += (path[i] - path[i - 1]).norm();
  if (args.json) {
    nlohmann::json doc = {{"scenario", sc.name},    {"from", {from.x(), from.y()}},
                          {"to", {to.x(), to.y()}}, {"feasible", r.ok()},
                          {"plan_time_ms", ms},     {"expansions", r.expansions}};
    if (r.ok()) {
      doc["length_m"] = length;
      doc["cost"] = r.cost;
      nlohmann::json pts = nlohmann::json::array();
      for (const auto& p : path)
        pts.push_back({p.x(), p.y()});
      doc["path"] = pts;
    } else {
      doc["reason"] = std::string(planning::gridPlanStatusName(r.status));
    }
    printJson(doc);
  } else if (r.ok()) {
    std::cout << "ground path in '" << sc.name << "' from (" << fmt(from.x()) << ", "
              << fmt(from.y()) << ") to (" << fmt(to.x()) << ", " << fmt(to.y()) << ")\n";
    Table t({"field", "value"});
    t.row({"length", fmt(length) + " m"});
    t.row({"cost", fmt(r.cost, 3)});
    t.row({"waypoints", std::to_string(path.size())});
    t.row({"expanded cells", std::to_string(r.expansions)});
    t.row({"plan time", fmt(ms, 2) + " ms"});
    t.print(std::cout);
  } else {
    std::cout << "no ground path in '" << sc.name << "': " << planning::gridPlanStatusName(r.status)
              << " (" << r.expansions << " cells expanded in " << fmt(ms, 2) << " ms)\n";
  }
  return r.ok() ? kExitOk : kExitFailed;
}

}  // namespace

void registerPlanGroundCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<PlanGroundArgs>();
  auto* cmd = app.add_subcommand("plan-ground", "Ground-only A* on the scenario's 2.5D costmap");
  cmd->add_option("scenario", args->scenario, "scenario file or builtin name (e.g. cast_arena)")
      ->required();
  cmd->add_option("--from", args->from, "start X,Y (default: the scenario's start)");
  cmd->add_option("--to", args->to, "goal X,Y (default: the scenario's first goal)");
  cmd->add_flag("--smooth", args->smooth, "shortcut-smooth the grid path");
  cmd->add_flag("--json", args->json, "print one JSON document on stdout");
  cmd->callback(
      [args, &exit_code] { exit_code = runGuarded([&] { return runPlanGround(*args); }); });
}

}  // namespace morphnav::cli
