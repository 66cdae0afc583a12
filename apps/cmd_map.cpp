// `morphnav map SCENARIO --out DIR [--json]`: the scenario's 3D map (OctoMap .bt), its 2.5D
// costmap (PGM + YAML, ROS map_server format), drivable surfaces and voxel/cell statistics.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "mapping/costmap_builder.hpp"
#include "mapping/distance_field.hpp"
#include "mapping/drivable_surfaces.hpp"
#include "mapping/occupancy_map.hpp"
#include "mapping/point_cloud_io.hpp"
#include "mapping/scenario_maps.hpp"
#include "world/scenario.hpp"

namespace morphnav::cli {
namespace {

struct MapArgs {
  std::string scenario;
  std::string out;
  bool json = false;
};

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// PGM (P5), top row = largest y as map_server expects; `pixel` maps a cell index to a byte.
template <typename Pixel>
void writePgm(const std::filesystem::path& path, const mapping::Costmap2D& cm, Pixel pixel) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n# morphnav costmap\n" << cm.sizeX() << " " << cm.sizeY() << "\n255\n";
  for (int my = cm.sizeY() - 1; my >= 0; --my) {
    for (int mx = 0; mx < cm.sizeX(); ++mx)
      out.put(static_cast<char>(pixel(cm.cost(mx, my))));
  }
  if (!out) throw InputError(path.string() + ": cannot write");
}

int runMap(const MapArgs& args) {
  const world::Scenario sc = [&] {
    try {
      return world::loadScenarioByNameOrPath(args.scenario);
    } catch (const mapping::PointCloudError& e) {
      throw InputError(e.what());
    }
  }();
  // The shared pipeline (mapping::buildScenarioMaps) for the 3D map and the costmap; surfaces
  // and the distance field are timed separately here.
  const auto t_map = std::chrono::steady_clock::now();
  mapping::ScenarioMaps maps = [&] {
    try {
      return mapping::buildScenarioMaps(sc, {false, false});
    } catch (const mapping::MapInputError& e) {
      throw InputError(e.what());
    }
  }();
  const double map_ms = msSince(t_map);
  const mapping::OccupancyMap& map = maps.occupancy;
  const mapping::CostmapBuilder& builder = maps.costmap;
  const std::size_t cloud_points = maps.cloud_points;
  const auto t_surf = std::chrono::steady_clock::now();
  const auto surfaces =
      mapping::DrivableSurfaces::extract(builder, sc.robot.ugv.circumscribedRadius());
  const double surfaces_ms = msSince(t_surf);
  const auto t_esdf = std::chrono::steady_clock::now();
  const auto esdf = mapping::DistanceField::fromMap(map, sc.world.bounds());
  const double esdf_ms = msSince(t_esdf);

  const std::filesystem::path dir(args.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create directory: " + ec.message());
  try {
    map.saveBt(dir / "map.bt");
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  const mapping::Costmap2D& cm = builder.costmap();
  // Trinary image: lethal black, unknown 205, else white; the raw image keeps every cost.
  writePgm(dir / "costmap.pgm", cm, [](std::uint8_t c) {
    return c == mapping::kLethalObstacle ? 0 : (c == mapping::kNoInformation ? 205 : 254);
  });
  writePgm(dir / "costmap_raw.pgm", cm, [](std::uint8_t c) { return c; });
  {
    std::ofstream y(dir / "costmap.yaml");
    y << "image: costmap.pgm\nmode: trinary\nresolution: " << cm.resolution() << "\norigin: ["
      << cm.origin().x() << ", " << cm.origin().y() << ", 0.0]\nnegate: 0\n"
      << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    if (!y) throw InputError((dir / "costmap.yaml").string() + ": cannot write");
  }

  std::size_t lethal = 0, inscribed = 0, inflated = 0, free_cells = 0, unknown = 0;
  for (std::size_t i = 0; i < cm.cellCount(); ++i) {
    const std::uint8_t c = cm.data()[i];
    if (c == mapping::kLethalObstacle)
      ++lethal;
    else if (c == mapping::kInscribedInflatedObstacle)
      ++inscribed;
    else if (c == mapping::kNoInformation)
      ++unknown;
    else if (c > 0)
      ++inflated;
    else
      ++free_cells;
  }
  const mapping::MapStats st = map.stats();
  nlohmann::json surf = nlohmann::json::array();
  for (const auto& s : surfaces.surfaces()) {
    surf.push_back({{"id", s.id},
                    {"height_m", s.height},
                    {"area_m2", s.area_m2},
                    {"cells", s.cells.size()},
                    {"max_clearance_m", s.max_clearance},
                    {"min_xy", {s.min_xy.x(), s.min_xy.y()}},
                    {"max_xy", {s.max_xy.x(), s.max_xy.y()}}});
  }
  nlohmann::json doc = {
      {"scenario", sc.name},
      {"source", sc.source},
      {"resolution_m", map.resolution()},
      {"voxels",
       {{"occupied", st.occupied_voxels},
        {"free", st.free_voxels},
        {"leaf_nodes", st.leaf_nodes},
        {"memory_bytes", st.memory_bytes},
        {"cloud_points", cloud_points}}},
      {"costmap",
       {{"size", {cm.sizeX(), cm.sizeY()}},
        {"origin", {cm.origin().x(), cm.origin().y()}},
        {"cells", cm.cellCount()},
        {"lethal", lethal},
        {"inscribed", inscribed},
        {"inflated", inflated},
        {"free", free_cells},
        {"unknown", unknown}}},
      {"surfaces", surf},
      {"distance_field", {{"size", {esdf.sizeX(), esdf.sizeY(), esdf.sizeZ()}}}},
      {"timings_ms", {{"map_and_costmap", map_ms}, {"surfaces", surfaces_ms}, {"esdf", esdf_ms}}},
      {"files",
       {(dir / "map.bt").string(), (dir / "costmap.pgm").string(),
        (dir / "costmap_raw.pgm").string(), (dir / "costmap.yaml").string()}},
  };
  if (args.json) {
    printJson(doc);
    return kExitOk;
  }
  std::cout << "Map of scenario '" << sc.name << "' (" << sc.source << "), "
            << fmt(map.resolution(), 3) << " m resolution -> " << dir.string() << "\n\n";
  Table t({"item", "count", "note"});
  t.row({"occupied voxels", std::to_string(st.occupied_voxels), "full resolution"});
  t.row(
      {"octree leaves", std::to_string(st.leaf_nodes), fmt(st.memory_bytes / 1024.0, 0) + " KiB"});
  t.row({"costmap cells", std::to_string(cm.cellCount()),
         std::to_string(cm.sizeX()) + " x " + std::to_string(cm.sizeY())});
  t.row({"  lethal (254)", std::to_string(lethal), ""});
  t.row({"  inscribed (253)", std::to_string(inscribed), ""});
  t.row({"  inflated (1-252)", std::to_string(inflated), ""});
  t.row({"  free (0)", std::to_string(free_cells), ""});
  t.row({"  unknown (255)", std::to_string(unknown), ""});
  t.print(std::cout);
  std::cout << "\n";
  Table s({"surface", "height m", "area m2", "max clearance m"});
  for (const auto& x : surfaces.surfaces()) {
    s.row({std::to_string(x.id), fmt(x.height, 2), fmt(x.area_m2, 2), fmt(x.max_clearance, 2)});
  }
  s.print(std::cout);
  std::cout << "\ntimings: 3D map + costmap " << fmt(map_ms, 1) << " ms, surfaces "
            << fmt(surfaces_ms, 1) << " ms, distance field " << fmt(esdf_ms, 1) << " ms\n";
  return kExitOk;
}

}  // namespace

void registerMapCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MapArgs>();
  auto* cmd = app.add_subcommand("map", "OctoMap .bt, costmap PGM + YAML (map_server), surfaces");
  cmd->add_option("scenario", args->scenario, "scenario YAML or builtin name (e.g. cast_arena)")
      ->required();
  cmd->add_option("--out", args->out, "output directory")->required();
  cmd->add_flag("--json", args->json, "print one JSON document on stdout");
  cmd->callback([args, &exit_code] { exit_code = runGuarded([&] { return runMap(*args); }); });
}

}  // namespace morphnav::cli
