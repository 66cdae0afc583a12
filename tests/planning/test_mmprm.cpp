// MM-PRM and multi-modal A*: exactness against Dijkstra on the same (node, mode) graph, the
// heuristic against exact costs-to-go, the paper's behaviours on the shipped scenarios, and
// roadmap persistence and repair.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <queue>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mmprm_fixture.hpp"
#include "planning/multimodal_planner.hpp"

using namespace morphnav;
using planning::GoalMode;
using planning::MultiModalQuery;
using planning::SegmentMode;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Textbook Dijkstra over n states from `sources`, independent of the A* code;
// neighbours(u, relax) calls relax(v, cost) for every edge u -> v.
template <typename Neighbours>
std::vector<double> dijkstra(std::size_t n, const std::vector<std::uint32_t>& sources,
                             Neighbours neighbours) {
  std::vector<double> d(n, kInf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  for (std::uint32_t s : sources) {
    d[s] = 0;
    pq.push({0, s});
  }
  while (!pq.empty()) {
    const double du = pq.top().first;
    const std::uint32_t u = pq.top().second;
    pq.pop();
    if (du > d[u]) continue;
    neighbours(u, [&](std::uint32_t v, double c) {
      if (du + c < d[v]) {
        d[v] = du + c;
        pq.push({d[v], v});
      }
    });
  }
  return d;
}

// Costs from a start state over the query graph's states (node * 2 + air).
// Both modes' CSR arrays equal, edge by edge (targets and costs, in order).
void expectSameGraph(const planning::Roadmap& a, const planning::Roadmap& b) {
  for (bool air : {false, true}) {
    const auto &ma = a.adjacency(air), &mb = b.adjacency(air);
    EXPECT_EQ(ma.offsets, mb.offsets) << (air ? "air" : "ground");
    ASSERT_EQ(ma.edges.size(), mb.edges.size()) << (air ? "air" : "ground");
    for (std::size_t i = 0; i < ma.edges.size(); ++i) {
      EXPECT_EQ(ma.edges[i].to, mb.edges[i].to);
      EXPECT_EQ(ma.edges[i].cost, mb.edges[i].cost);
    }
  }
}

std::vector<double> dijkstraFrom(const planning::QueryGraph& g, std::uint32_t start_state) {
  return dijkstra(g.nodeCount() * 2, {start_state}, [&](std::uint32_t u, auto&& relax) {
    g.forEachEdge(u / 2, u % 2, [&](std::uint32_t to, bool air, double c) {
      relax(to * 2 + (air ? 1u : 0u), c);
    });
  });
}

// Exact cost-to-go to the goal node (either mode, or ground mode only) for every state:
// Dijkstra on reversed edges.
std::vector<double> costToGo(const planning::QueryGraph& g, bool ground_only = false) {
  const std::size_t n = g.nodeCount() * 2;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> rev(n);
  for (std::uint32_t s = 0; s < n; ++s) {
    g.forEachEdge(s / 2, s % 2, [&](std::uint32_t to, bool air, double c) {
      rev[to * 2 + (air ? 1u : 0u)].emplace_back(s, c);
    });
  }
  std::vector<std::uint32_t> goals{g.goalNode() * 2};
  if (!ground_only) goals.push_back(g.goalNode() * 2 + 1);
  return dijkstra(n, goals, [&](std::uint32_t u, auto&& relax) {
    for (const auto& [v, c] : rev[u])
      relax(v, c);
  });
}

std::string randomWorldYaml(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5), s(0.3, 1.0), h(0.3, 1.6), yaw(0, 3.14);
  std::ostringstream y;
  y << "scenario: {name: random_" << seed << ", robot: m4}\n"
    << "world:\n  bounds_m: {min: [-3, -3, 0], max: [3, 3, 3]}\n  ground_height_m: 0.0\n"
    << "  obstacles:\n";
  // A wall across the middle with a random height, plus clutter.
  y << "    - {name: wall, center_m: [0.0, " << u(rng) * 0.3 << "], size_m: [6.0, 0.1, "
    << 0.6 + 0.2 * (seed % 5) << "]}\n";
  for (int i = 0; i < 4; ++i) {
    y << "    - {name: box" << i << ", center_m: [" << u(rng) << ", " << u(rng) << "], size_m: ["
      << s(rng) << ", " << s(rng) << ", " << h(rng) << "], yaw_rad: " << yaw(rng) << "}\n";
  }
  if (seed % 3 == 0) {
    y << "  platforms:\n    - {name: top, center_m: [" << u(rng) * 0.5
      << ", 1.8], size_m: [1.8, 1.6, " << 0.8 + 0.1 * (seed % 4) << "]}\n";
  }
  y << "start: {position_m: [-2.4, -2.4], yaw_rad: 0.0}\n"
    << "goals:\n  - {name: g, position_m: [2.4, 2.4]}\n"
    << "mapping: {resolution_m: 0.1}\n";
  return y.str();
}

// A small roadmap for a random world (~300 nodes).
planning::MmPrmParams randomWorldParams(std::uint32_t seed) {
  planning::MmPrmParams p;
  p.ground_nodes = 120;
  p.air_nodes = 180;
  p.radius = 1.4;
  p.seed = seed;
  return p;
}

}  // namespace

// With and without ALT landmarks: A* = Dijkstra, h <= exact cost-to-go on every state, and h
// consistent on every edge (h(u) <= c(u, v) + h(v)), on 100 random worlds.
TEST(MultiModalAStar, EqualsDijkstraAndHeuristicBoundsCostToGo) {
  int solved = 0, checked_states = 0, checked_edges = 0, landmark_tighter = 0;
  for (std::uint32_t seed = 1; seed <= 100; ++seed) {
    const auto w = testutil::MmPrmWorld::fromYaml(randomWorldYaml(seed));
    planning::MmPrmParams p = randomWorldParams(seed);
    const auto roadmap = planning::buildMmPrm(w->ctx, p);
    const auto landmarks = planning::RoadmapLandmarks::build(roadmap, w->ctx, 4);
    ASSERT_EQ(landmarks.count(), 4) << "seed " << seed;
    MultiModalQuery q;
    q.start = w->sc.start.position;
    q.goal = w->sc.goals.front().position;
    // Alternate the goal-mode rule so each landmark goal cost form is exercised.
    q.goal_mode = seed % 4 == 0 ? planning::GoalMode::kGround : planning::GoalMode::kAny;
    const planning::QueryGraph plain(roadmap, w->ctx, q);
    const planning::QueryGraph alt(roadmap, w->ctx, q, &landmarks);
    const auto dist = dijkstraFrom(plain, plain.startNode() * 2);
    const bool ground_only = q.goal_mode == planning::GoalMode::kGround;
    const double ref = ground_only
                           ? dist[plain.goalNode() * 2]
                           : std::min(dist[plain.goalNode() * 2], dist[plain.goalNode() * 2 + 1]);
    const auto h_star = costToGo(plain, ground_only);
    for (const planning::QueryGraph* graph : {&plain, &alt}) {
      const auto astar = planning::searchMultiModal(*graph, q, true);
      ASSERT_EQ(astar.found, std::isfinite(ref)) << "seed " << seed;
      if (astar.found) {
        ++solved;
        EXPECT_NEAR(astar.cost, ref, 1e-6 * ref) << "seed " << seed;
      }
      for (std::uint32_t s = 0; s < h_star.size(); ++s) {
        const double hs = planning::multiModalHeuristic(*graph, q, s / 2, s % 2);
        if (graph == &alt && hs > planning::multiModalHeuristic(plain, q, s / 2, s % 2) + 1e-9) {
          ++landmark_tighter;
        }
        graph->forEachEdge(s / 2, s % 2, [&](std::uint32_t to, bool air, double c) {
          ++checked_edges;
          // Edge costs are stored as float: allow their rounding (~6e-8 relative).
          EXPECT_LE(hs, c + planning::multiModalHeuristic(*graph, q, to, air) + 1e-6 * (1 + hs))
              << "seed " << seed << " inconsistent at state " << s;
        });
        if (!std::isfinite(h_star[s])) continue;
        ++checked_states;
        EXPECT_LE(hs, h_star[s] * (1 + 1e-6) + 1e-6) << "seed " << seed << " state " << s;
      }
    }
  }
  EXPECT_GT(solved, 120);
  EXPECT_GT(checked_states, 20000);
  EXPECT_GT(checked_edges, 100000);
  EXPECT_GT(landmark_tighter, 1000);  // the landmarks do add information
}

// The lazy search (validating edges as it pops them) against Dijkstra on the eager roadmap of
// the same nodes, with and without landmarks built on the lazy graph, on 100 random worlds.
TEST(MultiModalAStar, LazySearchEqualsDijkstraOnTheEagerRoadmap) {
  int solved = 0;
  std::size_t invalid = 0;
  for (std::uint32_t seed = 1; seed <= 100; ++seed) {
    const auto w = testutil::MmPrmWorld::fromYaml(randomWorldYaml(seed));
    planning::MmPrmParams p = randomWorldParams(seed);
    const auto eager = planning::buildMmPrm(w->ctx, p);
    p.lazy_edges = true;
    MultiModalQuery q;
    q.start = w->sc.start.position;
    q.goal = w->sc.goals.front().position;
    q.goal_mode = seed % 4 == 0 ? planning::GoalMode::kGround : planning::GoalMode::kAny;
    const planning::QueryGraph plain(eager, w->ctx, q);
    const auto dist = dijkstraFrom(plain, plain.startNode() * 2);
    const double ref = q.goal_mode == planning::GoalMode::kGround
                           ? dist[plain.goalNode() * 2]
                           : std::min(dist[plain.goalNode() * 2], dist[plain.goalNode() * 2 + 1]);
    for (const bool with_landmarks : {false, true}) {
      auto lazy = planning::buildMmPrm(w->ctx, p);
      const auto landmarks = planning::RoadmapLandmarks::build(lazy, w->ctx, 4);
      const planning::QueryGraph graph(lazy, w->ctx, q, with_landmarks ? &landmarks : nullptr);
      const auto found = planning::searchMultiModalLazy(graph, q, lazy);
      ASSERT_EQ(found.found, std::isfinite(ref)) << "seed " << seed;
      invalid += found.edges_invalid;
      if (!found.found) continue;
      ++solved;
      EXPECT_NEAR(found.cost, ref, 1e-6 * ref) << "seed " << seed;
    }
  }
  EXPECT_GT(solved, 120);
  EXPECT_GT(invalid, 100u);  // the searches do meet (and route around) invalid edges
}

TEST(MmPrmBehaviour, OpenFieldNeverFlies) {
  const auto w = testutil::MmPrmWorld::builtin("open_field");
  const auto roadmap = planning::buildMmPrm(w->ctx, {});
  core::Vec3 from = w->sc.start.position;
  for (const auto& goal : w->sc.goals) {
    MultiModalQuery q;
    q.start = from;
    q.goal = goal.position;
    const auto plan = planning::planMultiModal(roadmap, w->ctx, q);
    ASSERT_TRUE(plan.feasible) << goal.name << ": " << plan.reason;
    EXPECT_EQ(plan.transitions, 0) << goal.name;
    EXPECT_EQ(plan.energy_air_j, 0.0) << goal.name;
    from = goal.position;
  }
}

// The goal inside the closed enclosure is reachable only by air: the energy bound alone sees a
// cheap straight drive, so A* settles most of the outside ground layer; the landmark bound
// contains the flight. Same optimum, a fraction of the expansions (deterministic for a seed).
TEST(MultiModalAStar, LandmarksCutExpansionsWhenTheGoalNeedsAFlight) {
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  const auto roadmap = planning::buildMmPrm(w->ctx, {});
  const auto landmarks =
      planning::RoadmapLandmarks::build(roadmap, w->ctx, planning::MmPrmParams{}.landmarks);
  MultiModalQuery q;
  q.start = w->sc.goals[0].position;
  q.goal = w->sc.goals[1].position;
  const planning::QueryGraph plain(roadmap, w->ctx, q), alt(roadmap, w->ctx, q, &landmarks);
  const auto a = planning::searchMultiModal(plain, q), b = planning::searchMultiModal(alt, q);
  const auto d = planning::searchMultiModal(plain, q, false);
  ASSERT_TRUE(a.found && b.found && d.found);
  EXPECT_NEAR(b.cost, d.cost, 1e-6 * d.cost);
  EXPECT_NEAR(a.cost, d.cost, 1e-6 * d.cost);
  EXPECT_LT(b.expansions * 4, a.expansions) << b.expansions << " vs " << a.expansions;
}

// Landmarks of another roadmap would make the heuristic meaningless: refused with a reason.
TEST(MultiModalAStar, LandmarksOfAnotherRoadmapAreRefused) {
  const auto w = testutil::MmPrmWorld::builtin("open_field");
  planning::MmPrmParams small;
  small.ground_nodes = 100;
  small.air_nodes = 100;
  const auto other = planning::buildMmPrm(w->ctx, small);
  const auto roadmap = planning::buildMmPrm(w->ctx, {});
  const auto landmarks = planning::RoadmapLandmarks::build(other, w->ctx, 4);
  MultiModalQuery q;
  q.start = w->sc.start.position;
  q.goal = w->sc.goals.front().position;
  const auto plan = planning::planMultiModal(roadmap, w->ctx, q, true, &landmarks);
  EXPECT_FALSE(plan.feasible);
  EXPECT_NE(plan.reason.find("landmarks were built for another roadmap"), std::string::npos)
      << plan.reason;
}

TEST(MmPrmBehaviour, CastArenaTakesOffNearTheWallAndLandsInside) {
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  const auto roadmap = planning::buildMmPrm(w->ctx, {});
  MultiModalQuery q;
  q.start = w->sc.goals[0].position;  // waypoint 1, outside
  q.goal = w->sc.goals[1].position;   // waypoint 2, inside the enclosure
  const auto plan = planning::planMultiModal(roadmap, w->ctx, q);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  EXPECT_EQ(plan.transitions, 1);  // morph to UAS; the goal may be held landed
  // Drive first, then morph, then one flight.
  ASSERT_GE(plan.segments.size(), 3u);
  EXPECT_EQ(plan.segments[0].mode, SegmentMode::kGround);
  const auto& flight = plan.segments.back();
  ASSERT_EQ(flight.mode, SegmentMode::kAir);
  const core::Vec3 takeoff = flight.waypoints.front(), landing = flight.waypoints.back();
  // Take-off outside the enclosure (x in [0.5, 4], |y| < 1.75 inside), within 1.5 m of it.
  const bool takeoff_inside =
      takeoff.x() > 0.4 && takeoff.x() < 4.1 && std::abs(takeoff.y()) < 1.85;
  EXPECT_FALSE(takeoff_inside);
  const double to_wall_x = std::max({0.4 - takeoff.x(), takeoff.x() - 4.1, 0.0});
  const double to_wall_y = std::max(std::abs(takeoff.y()) - 1.85, 0.0);
  EXPECT_LT(std::hypot(to_wall_x, to_wall_y), 1.5) << takeoff.transpose();
  EXPECT_LT((landing - q.goal).norm(), 0.05);
  // Not a flight all the way: the drive covers a good part of the distance.
  EXPECT_GT(plan.segments[0].length_m, 2.0);
  double max_z = 0.0;
  for (const auto& p : flight.waypoints)
    max_z = std::max(max_z, p.z());
  EXPECT_GT(max_z, 1.0 + w->air->radius());  // over the 1 m wall with the UAS sphere
}

TEST(MmPrmBehaviour, PlatformGoalIsReachedByLandingOnTop) {
  const auto w = testutil::MmPrmWorld::builtin("platform");
  const auto roadmap = planning::buildMmPrm(w->ctx, {});
  MultiModalQuery q;
  q.start = w->sc.goals[0].position;
  q.goal = w->sc.goals[1].position;
  ASSERT_NEAR(q.goal.z(), 1.2, 0.06);
  const auto plan = planning::planMultiModal(roadmap, w->ctx, q);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  const auto& last_air = [&]() -> const planning::PlanSegment& {
    for (auto it = plan.segments.rbegin(); it != plan.segments.rend(); ++it) {
      if (it->mode == SegmentMode::kAir) return *it;
    }
    throw std::runtime_error("no flight");
  }();
  EXPECT_NEAR(last_air.waypoints.back().z(), 1.2, 0.06);
  // From the top, the third goal is reachable by driving on the platform.
  MultiModalQuery q2;
  q2.start = q.goal;
  q2.goal = w->sc.goals[2].position;
  const auto plan2 = planning::planMultiModal(roadmap, w->ctx, q2);
  ASSERT_TRUE(plan2.feasible) << plan2.reason;
  EXPECT_EQ(plan2.energy_air_j, 0.0);
}

TEST(MmPrmBehaviour, GapDetourFlipsWithHoverPower) {
  auto flies = [](double hover_power_w) {
    auto sc = world::loadBuiltinScenario("gap_detour");
    sc.robot.power.hover_power_w = hover_power_w;
    testutil::MmPrmWorld w(std::move(sc));
    const auto roadmap = planning::buildMmPrm(w.ctx, {});
    MultiModalQuery q;
    q.start = w.sc.start.position;
    q.goal = w.sc.goals.front().position;
    const auto plan = planning::planMultiModal(roadmap, w.ctx, q);
    EXPECT_TRUE(plan.feasible) << plan.reason;
    return plan.energy_air_j > 0.0;
  };
  EXPECT_FALSE(flies(1139.3));  // the derived M4 hover power: the long detour is cheaper
  EXPECT_TRUE(flies(120.0));    // a (hypothetical) efficient flyer hops the wall
}

TEST(Roadmap, SaveLoadRoundTripAndCorruptFiles) {
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  planning::MmPrmParams p;
  p.ground_nodes = 300;
  p.air_nodes = 300;
  const auto r = planning::buildMmPrm(w->ctx, p);
  const auto dir = std::filesystem::temp_directory_path() / "morphnav_roadmap_test";
  std::filesystem::create_directories(dir);
  r.save(dir / "r.bin");
  const auto l = planning::Roadmap::load(dir / "r.bin");
  ASSERT_EQ(l.nodes.size(), r.nodes.size());
  expectSameGraph(l, r);
  // Truncated, foreign and corrupted files are rejected with a reason.
  std::filesystem::resize_file(dir / "r.bin", std::filesystem::file_size(dir / "r.bin") / 2);
  EXPECT_THROW(planning::Roadmap::load(dir / "r.bin"), planning::RoadmapFileError);
  std::ofstream(dir / "foreign.bin") << "not a roadmap at all";
  EXPECT_THROW(planning::Roadmap::load(dir / "foreign.bin"), planning::RoadmapFileError);
  EXPECT_THROW(planning::Roadmap::load(dir / "missing.bin"), planning::RoadmapFileError);
}

// A roadmap file written by hand (tests/data/roadmaps/three_nodes.mnrm, the version-1 layout of
// roadmap.hpp packed with Python's struct module; tests/planning/roadmap_files.py reproduces
// it), not by our writer: the reader's golden test.
TEST(Roadmap, ReadsAHandWrittenVersion1File) {
  const auto r = planning::Roadmap::load(std::filesystem::path(MORPHNAV_SOURCE_DIR) /
                                         "tests/data/roadmaps/three_nodes.mnrm");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r.radius, 1.2);
  EXPECT_EQ(r.countNodes(planning::NodeKind::kGround), 2u);
  EXPECT_TRUE(r.nodes[0].landing);
  EXPECT_EQ(r.nodes[2].position, core::Vec3(0.5, 0.0, 1.0));
  EXPECT_EQ(r.countEdges(true), 1u);   // 0 <-> 1 drives
  EXPECT_EQ(r.countEdges(false), 3u);  // every pair flies
  const auto& air = r.adjacency(true);
  ASSERT_EQ(air.offsets.back(), 6u);
  EXPECT_EQ(air.edges[air.offsets[1]].to, 0u);
  EXPECT_FLOAT_EQ(air.edges[air.offsets[1]].cost, 880.0f);  // 1 -> 0 costs less than 0 -> 1
  EXPECT_FLOAT_EQ(air.edges[air.offsets[0]].cost, 900.0f);
}

namespace {

// The hand-made files of tests/data/roadmaps/ (written by tests/planning/roadmap_files.py with
// Python's struct module, not by our writer; both hold the same three-node graph).
std::filesystem::path roadmapData(const std::string& name) {
  return std::filesystem::path(MORPHNAV_SOURCE_DIR) / "tests/data/roadmaps" / name;
}

std::string fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Overwrites sizeof(T) bytes at `at` (little-endian, as the file).
template <typename T>
void patch(std::string& bytes, std::size_t at, T v) {
  ASSERT_LE(at + sizeof(T), bytes.size());
  std::memcpy(bytes.data() + at, &v, sizeof(T));
}

planning::Roadmap readBytes(const std::string& bytes) {
  std::istringstream in(bytes);
  return planning::Roadmap::read(in, bytes.size(), "bytes.mnrm");
}

// The message of the RoadmapFileError that reading `bytes` throws ("" when they are accepted;
// any other exception escapes and fails the test).
std::string rejection(const std::string& bytes) {
  try {
    readBytes(bytes);
  } catch (const planning::RoadmapFileError& e) {
    return e.what();
  }
  return "";
}

// Byte offsets of the version-2 three-node file: 40-byte header (magic, u32 version, f64
// radius, u64 nodes, u64 ground edges, u64 air edges), 3 node records of 30 bytes, then ground
// offsets (4 x u32), ground edges (2 x 8), air offsets (4 x u32), air edges (6 x 8).
constexpr std::size_t kV2Version = 4, kV2Radius = 8, kV2GroundCount = 24, kV2Nodes = 40,
                      kV2GroundOffsets = kV2Nodes + 3 * 30, kV2GroundEdges = kV2GroundOffsets + 16,
                      kV2AirOffsets = kV2GroundEdges + 2 * 8, kV2AirEdges = kV2AirOffsets + 16,
                      kV2Size = kV2AirEdges + 6 * 8;

std::vector<std::pair<std::uint32_t, float>> modeEdges(const planning::Roadmap::ModeAdjacency& m) {
  std::vector<std::pair<std::uint32_t, float>> out;
  for (const auto& e : m.edges)
    out.emplace_back(e.to, e.cost);
  return out;
}

}  // namespace

TEST(Roadmap, ReadsAHandWrittenVersion2File) {
  ASSERT_EQ(fileBytes(roadmapData("three_nodes_v2.mnrm")).size(), kV2Size);
  const auto r = planning::Roadmap::load(roadmapData("three_nodes_v2.mnrm"));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r.radius, 1.2);
  const core::Vec3 positions[3] = {{0, 0, 0}, {1, 0, 0}, {0.5, 0, 1}};
  const planning::NodeKind kinds[3] = {planning::NodeKind::kGround, planning::NodeKind::kGround,
                                       planning::NodeKind::kAir};
  const int surfaces[3] = {0, 0, -1};
  const bool landings[3] = {true, true, false};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.nodes[i].position, positions[i]) << i;
    EXPECT_EQ(r.nodes[i].kind, kinds[i]) << i;
    EXPECT_EQ(r.nodes[i].surface, surfaces[i]) << i;
    EXPECT_EQ(r.nodes[i].landing, landings[i]) << i;
  }
  EXPECT_EQ(r.countEdges(true), 1u);   // 0 <-> 1 drives
  EXPECT_EQ(r.countEdges(false), 3u);  // every pair flies
  const auto &ground = r.adjacency(false), &air = r.adjacency(true);
  EXPECT_EQ(ground.offsets, (std::vector<std::uint32_t>{0, 1, 2, 2}));
  using Edges = std::vector<std::pair<std::uint32_t, float>>;
  EXPECT_EQ(modeEdges(ground), (Edges{{1, 20.0f}, {0, 20.0f}}));
  EXPECT_EQ(air.offsets, (std::vector<std::uint32_t>{0, 2, 4, 6}));
  EXPECT_EQ(
      modeEdges(air),
      (Edges{{1, 900.0f}, {2, 1300.0f}, {0, 880.0f}, {2, 1250.0f}, {0, 1100.0f}, {1, 1120.0f}}));
  EXPECT_EQ(ground.degree(2), 0u);  // the air node drives nowhere
  EXPECT_EQ(air.degree(1), 2u);
  EXPECT_EQ(air.begin(1)->to, 0u);
  EXPECT_FLOAT_EQ(air.begin(1)->cost, 880.0f);  // 1 -> 0 costs less than 0 -> 1
  // Both modes merged by target.
  const auto e0 = r.edgesOf(0), e2 = r.edgesOf(2);
  ASSERT_EQ(e0.size(), 2u);
  EXPECT_EQ(e0[0].to, 1u);
  EXPECT_EQ(e0[0].ground_cost, 20.0f);
  EXPECT_EQ(e0[0].air_cost, 900.0f);
  EXPECT_EQ(e0[1].to, 2u);
  EXPECT_EQ(e0[1].ground_cost, planning::kNoEdge);
  EXPECT_EQ(e0[1].air_cost, 1300.0f);
  ASSERT_EQ(e2.size(), 2u);
  EXPECT_EQ(e2[0].to, 0u);
  EXPECT_EQ(e2[0].ground_cost, planning::kNoEdge);
  EXPECT_EQ(e2[0].air_cost, 1100.0f);
  EXPECT_EQ(e2[1].to, 1u);
  EXPECT_EQ(e2[1].air_cost, 1120.0f);
}

// The version-1 file (one combined edge list) and the version-2 file (one CSR per mode) of the
// same graph load to the same roadmap.
TEST(Roadmap, Version1And2FilesOfOneGraphLoadAlike) {
  const auto v1 = planning::Roadmap::load(roadmapData("three_nodes.mnrm"));
  const auto v2 = planning::Roadmap::load(roadmapData("three_nodes_v2.mnrm"));
  EXPECT_EQ(v1.radius, v2.radius);
  ASSERT_EQ(v1.size(), v2.size());
  for (std::size_t i = 0; i < v1.size(); ++i) {
    EXPECT_EQ(v1.nodes[i].position, v2.nodes[i].position) << i;
    EXPECT_EQ(v1.nodes[i].kind, v2.nodes[i].kind) << i;
    EXPECT_EQ(v1.nodes[i].surface, v2.nodes[i].surface) << i;
    EXPECT_EQ(v1.nodes[i].landing, v2.nodes[i].landing) << i;
  }
  for (bool air : {false, true}) {
    EXPECT_EQ(v1.adjacency(air).offsets, v2.adjacency(air).offsets) << air;
    EXPECT_EQ(modeEdges(v1.adjacency(air)), modeEdges(v2.adjacency(air))) << air;
    EXPECT_EQ(v1.countEdges(!air), v2.countEdges(!air));
  }
}

// Our writer produces exactly the hand-made bytes, from either file's roadmap: version 3 is
// version 2 with the version field 3 and the four 64-bit fingerprint words (0: unknown, as
// these files carry none) after it.
TEST(Roadmap, WriterReproducesTheHandWrittenVersion2FileAsVersion3) {
  const std::string v2 = fileBytes(roadmapData("three_nodes_v2.mnrm"));
  ASSERT_EQ(v2.substr(4, 4), std::string("\x02\0\0\0", 4));
  const std::string expected =
      v2.substr(0, 4) + std::string("\x03\0\0\0", 4) + std::string(32, '\0') + v2.substr(8);
  const auto dir = std::filesystem::temp_directory_path() / "morphnav_roadmap_v2_test";
  std::filesystem::create_directories(dir);
  for (const char* name : {"three_nodes_v2.mnrm", "three_nodes.mnrm"}) {
    planning::Roadmap::load(roadmapData(name)).save(dir / "out.mnrm");
    EXPECT_EQ(fileBytes(dir / "out.mnrm"), expected) << "saved from " << name;
  }
  std::filesystem::remove_all(dir);
}

// Every corruption of the version-2 file is refused with a RoadmapFileError that names the
// source and the reason.
TEST(Roadmap, RejectsCorruptVersion2Files) {
  const std::string good = fileBytes(roadmapData("three_nodes_v2.mnrm"));
  ASSERT_EQ(rejection(good), "");
  struct Case {
    const char* what;
    std::string bytes;
    const char* reason;
  };
  std::vector<Case> cases;
  auto mutated = [&](const char* what, const char* reason, auto change) {
    std::string b = good;
    change(b);
    cases.push_back({what, std::move(b), reason});
  };
  const char* kSize = "counts do not match the file size";
  const char* kOffsets = "corrupt adjacency offsets";
  mutated("one byte short", kSize, [](std::string& b) { b.pop_back(); });
  mutated("one byte more", kSize, [](std::string& b) { b.push_back('\0'); });
  mutated("one air edge short", kSize, [](std::string& b) { b.resize(b.size() - 8); });
  mutated("ground edge count + 1", kSize,
          [](std::string& b) { patch<std::uint64_t>(b, kV2GroundCount, 3); });
  mutated("cut in the header", "truncated file", [](std::string& b) { b.resize(30); });
  mutated("NaN radius", "corrupt header",
          [](std::string& b) { patch(b, kV2Radius, std::numeric_limits<double>::quiet_NaN()); });
  mutated("version 4", "unsupported roadmap version 4",
          [](std::string& b) { patch<std::uint32_t>(b, kV2Version, 4); });
  // Version 3 adds 32 fingerprint bytes: a version-2 body labelled 3 is 32 bytes short.
  mutated("version 3 without its fingerprint", "corrupt header",
          [](std::string& b) { patch<std::uint32_t>(b, kV2Version, 3); });
  mutated("version 0", "unsupported roadmap version 0",
          [](std::string& b) { patch<std::uint32_t>(b, kV2Version, 0); });
  mutated("node kind 2", "corrupt node record",
          [](std::string& b) { patch<std::uint8_t>(b, kV2Nodes + 30 + 24, 2); });
  // Ground offsets 0 1 2 2 -> 0 2 1 2 (the last one still matches the edge count).
  mutated("ground offsets not monotone", kOffsets, [](std::string& b) {
    patch<std::uint32_t>(b, kV2GroundOffsets + 4, 2);
    patch<std::uint32_t>(b, kV2GroundOffsets + 8, 1);
  });
  mutated("ground offsets not starting at 0", kOffsets,
          [](std::string& b) { patch<std::uint32_t>(b, kV2GroundOffsets, 1); });
  // Air offsets 0 2 4 6 with 6 edges -> last 5, or 7.
  mutated("air offsets end before the edges", kOffsets,
          [](std::string& b) { patch<std::uint32_t>(b, kV2AirOffsets + 12, 5); });
  mutated("air offsets end past the edges", kOffsets,
          [](std::string& b) { patch<std::uint32_t>(b, kV2AirOffsets + 12, 7); });
  mutated("air offsets not monotone", kOffsets,
          [](std::string& b) { patch<std::uint32_t>(b, kV2AirOffsets + 4, 5); });
  mutated("air edge to node 3 of 3", "corrupt air edge record",
          [](std::string& b) { patch<std::uint32_t>(b, kV2AirEdges + 8 * 5, 3); });
  mutated("ground edge to node 2^32 - 1", "corrupt ground edge record",
          [](std::string& b) { patch<std::uint32_t>(b, kV2GroundEdges + 8, 0xffffffffu); });
  const std::pair<const char*, float> bad_costs[] = {
      {"NaN", std::numeric_limits<float>::quiet_NaN()},
      {"+inf", std::numeric_limits<float>::infinity()},
      {"-inf", -std::numeric_limits<float>::infinity()},
      {"negative", -1.0f}};
  for (const auto& [label, cost] : bad_costs) {
    const float c = cost;
    mutated(label, "corrupt air edge record",
            [c](std::string& b) { patch(b, kV2AirEdges + 8 * 2 + 4, c); });
    mutated(label, "corrupt ground edge record",
            [c](std::string& b) { patch(b, kV2GroundEdges + 4, c); });
  }
  for (const Case& c : cases) {
    const std::string message = rejection(c.bytes);
    EXPECT_NE(message.find(c.reason), std::string::npos)
        << c.what << ": \"" << message << "\", expected \"" << c.reason << "\"";
    EXPECT_EQ(message.rfind("bytes.mnrm: ", 0), 0u) << c.what << ": " << message;
  }
  // The same through load(), which names the file.
  const auto dir = std::filesystem::temp_directory_path() / "morphnav_roadmap_v2_corrupt";
  std::filesystem::create_directories(dir);
  std::string v4 = good;
  patch<std::uint32_t>(v4, kV2Version, 4);
  std::ofstream(dir / "v4.mnrm", std::ios::binary) << v4;
  try {
    planning::Roadmap::load(dir / "v4.mnrm");
    ADD_FAILURE() << "version 4 accepted";
  } catch (const planning::RoadmapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("v4.mnrm: unsupported roadmap version 4"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// edgesOf() against an independent merge of the two modes' CSR rows: one entry per target,
// sorted by target, kNoEdge for the mode a pair is invalid in.
TEST(Roadmap, EdgesOfMergesBothModes) {
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  planning::MmPrmParams p;
  p.ground_nodes = 150;
  p.air_nodes = 150;
  const auto r = planning::buildMmPrm(w->ctx, p);
  std::size_t both = 0, ground_only = 0, air_only = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    std::map<std::uint32_t, std::pair<float, float>> merged;
    for (bool air : {false, true}) {
      const auto& m = r.adjacency(air);
      for (const auto* e = m.begin(i); e != m.end(i); ++e) {
        auto [it, fresh] = merged.try_emplace(e->to, planning::kNoEdge, planning::kNoEdge);
        float& slot = air ? it->second.second : it->second.first;
        ASSERT_EQ(slot, planning::kNoEdge)
            << "node " << i << ": target " << e->to << " twice in one mode";
        slot = e->cost;
        (void)fresh;
      }
    }
    const auto got = r.edgesOf(i);
    ASSERT_EQ(got.size(), merged.size()) << "node " << i;
    std::size_t k = 0;
    for (const auto& [to, costs] : merged) {
      EXPECT_EQ(got[k].to, to) << "node " << i << " entry " << k;
      EXPECT_EQ(got[k].ground_cost, costs.first) << "node " << i << " -> " << to;
      EXPECT_EQ(got[k].air_cost, costs.second) << "node " << i << " -> " << to;
      const bool g = std::isfinite(costs.first), a = std::isfinite(costs.second);
      both += g && a;
      ground_only += g && !a;
      air_only += a && !g;
      ++k;
    }
  }
  // The sample has pairs of all three kinds.
  EXPECT_GT(both, 50u);
  EXPECT_GT(ground_only, 50u);
  EXPECT_GT(air_only, 50u);
}

TEST(Roadmap, DeterministicForASeed) {
  const auto w = testutil::MmPrmWorld::builtin("platform");
  planning::MmPrmParams p;
  p.ground_nodes = 200;
  p.air_nodes = 200;
  const auto a = planning::buildMmPrm(w->ctx, p);
  p.threads = 1;
  const auto b = planning::buildMmPrm(w->ctx, p);
  for (std::size_t i = 0; i < a.nodes.size(); ++i)
    EXPECT_EQ(a.nodes[i].position, b.nodes[i].position);
  expectSameGraph(a, b);
}

// Eager, and lazy: a lazy roadmap's edges are validated on the new maps before the repair,
// and its new nodes are connected lazily.
TEST(Roadmap, RepairAfterAMapChangeLeavesNoStaleEdges) {
  for (const bool lazy : {false, true}) {
    SCOPED_TRACE(lazy ? "lazy" : "eager");
    const auto before = testutil::MmPrmWorld::builtin("cast_arena");
    planning::MmPrmParams p;
    p.ground_nodes = 800;
    p.air_nodes = 800;
    p.lazy_edges = lazy;
    auto roadmap = planning::buildMmPrm(before->ctx, p);
    // A new 2 m tall box appears outside the enclosure.
    auto sc = world::loadBuiltinScenario("cast_arena");
    const core::Aabb box{core::Vec3(-3.0, -0.5, 0.0), core::Vec3(-2.0, 0.5, 2.0)};
    auto solids = sc.world.solids();
    solids.push_back(world::Solid::box(box.center(), box.size()));
    sc.world = world::World(sc.world.bounds(), sc.world.groundHeight(), solids);
    testutil::MmPrmWorld after(std::move(sc));
    core::Aabb region = box;
    region.min -= core::Vec3::Constant(0.6);
    region.max += core::Vec3::Constant(0.6);
    const std::size_t resampled = planning::repairRoadmap(after.ctx, roadmap, region, p);
    EXPECT_GT(resampled, 0u);
    const std::size_t unchecked = roadmap.countUnchecked(true) + roadmap.countUnchecked(false);
    if (lazy) {
      // Exactly the new nodes' pairs: the old edges were validated on the new maps.
      const std::size_t first_new = roadmap.size() - resampled;
      std::size_t new_pairs = 0;
      for (const bool air : {false, true}) {
        const auto& m = roadmap.adjacency(air);
        for (std::size_t i = 0; i < roadmap.size(); ++i) {
          for (const auto* e = m.begin(i); e != m.end(i); ++e)
            new_pairs += e->to > i && std::max<std::size_t>(e->to, i) >= first_new ? 1u : 0u;
        }
      }
      EXPECT_GT(unchecked, 0u);
      EXPECT_EQ(unchecked, new_pairs);
      EXPECT_GT(planning::validateAllEdges(after.ctx, roadmap), 0u);
    } else {
      EXPECT_EQ(unchecked, 0u);
    }
    // Every stored edge agrees with a fresh validation on the new maps.
    std::size_t checked = 0;
    for (std::size_t i = 0; i < roadmap.size(); ++i) {
      const auto& a = roadmap.nodes[i];
      for (const auto& edge : roadmap.edgesOf(i)) {
        const auto* e = &edge;
        const auto& b = roadmap.nodes[e->to];
        EXPECT_EQ(std::isfinite(e->air_cost), std::isfinite(planning::flightCost(after.ctx, a, b)))
            << a.position.transpose() << " (" << int(a.kind) << a.landing << ") -> "
            << b.position.transpose() << " (" << int(b.kind) << b.landing << ")";
        EXPECT_EQ(std::isfinite(e->ground_cost),
                  std::isfinite(planning::driveCost(after.ctx, a, b)));
        ++checked;
      }
      if (a.kind == planning::NodeKind::kAir) {
        EXPECT_TRUE(after.air->stateValid(a.position));
      }
    }
    EXPECT_GT(checked, 10000u);
  }
}
TEST(MmPrm, ASeedGivesTheseNodesOnEveryToolchain) {
  // Sampling draws from core/portable_random.hpp on std::mt19937_64 (both fixed bit for bit),
  // so these coordinates are the same under any standard library; a change of them is a change
  // of every roadmap and plan, and must be deliberate.
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  planning::MmPrmParams p;
  p.ground_nodes = 6;
  p.air_nodes = 6;
  p.seed = 7;
  p.landmarks = 0;
  const planning::Roadmap rm = planning::buildMmPrm(w->ctx, p);
  std::vector<core::Vec3> ground, air;
  for (const auto& n : rm.nodes)
    (n.kind == planning::NodeKind::kGround ? ground : air).push_back(n.position);
  ASSERT_GE(ground.size(), 3u);
  ASSERT_GE(air.size(), 3u);
  // Printed with %.17g (exact round trip) on the toolchain of the change (GCC 12, libstdc++).
  const core::Vec3 expect_ground[3] = {{-3.4345544170402889, -0.55842479821845004, 0},
                                       {-0.9002864348437436, -2.0503667288621821, 0},
                                       {2.6570994510038695, -1.247200851390653, 0}};
  // (Air nodes changed deliberately with the air clearance margin: a larger sphere, a higher
  // lowest air node.)
  const core::Vec3 expect_air[3] = {{-1.1781802268890464, -2.9369571535880352, 0.97027543566160224},
                                    {-4.1362570372266418, -4.0496142307394996, 1.3608750456445255},
                                    {-3.0032665592906396, -1.9532526929715663, 2.2341862413997391}};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(ground[i][k], expect_ground[i][k]) << "ground node " << i << " axis " << k;
      EXPECT_EQ(air[i][k], expect_air[i][k]) << "air node " << i << " axis " << k;
    }
  }
}

TEST(MmPrm, TheEdgeMemoryBoundCoversARealRoadmap) {
  // The budget check's estimate is an upper bound: on cast_arena's default roadmap it is above
  // 64 bytes per neighbour pair actually stored.
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  planning::MmPrmParams p;
  p.landmarks = 0;
  const planning::Roadmap rm = planning::buildMmPrm(w->ctx, p);
  const double pairs = 0.5 * static_cast<double>(rm.countEdges(true) + rm.countEdges(false));
  const double bound = planning::roadmapEdgeBytesBound(
      static_cast<std::size_t>(p.ground_nodes + p.air_nodes), p.radius, w->ctx.bounds);
  EXPECT_GT(bound, 64.0 * pairs);
  // ... and refuses what does not fit, before building.
  p.memory_budget_bytes = static_cast<std::size_t>(bound / 2);
  EXPECT_THROW(planning::buildMmPrm(w->ctx, p), planning::RoadmapBudgetError);
}

TEST(Roadmap, AFileRemembersTheWorldItWasBuiltFor) {
  // A roadmap loaded for another world planned through its walls; now the fingerprint says
  // which part differs, and a file without one is validated again on the maps it is used on.
  const auto sc = world::loadBuiltinScenario("cast_arena");
  const auto maps = mapping::buildScenarioMaps(sc);
  planning::MmPrmParams p;
  p.ground_nodes = 300;
  p.air_nodes = 300;
  p.landmarks = 0;
  planning::MultiModalPlanner mm(sc, maps, p);
  mm.build();
  const auto dir = std::filesystem::temp_directory_path() / "morphnav_fingerprint_test";
  std::filesystem::create_directories(dir);
  mm.save(dir / "r.mnrm");
  planning::MultiModalPlanner same(sc, maps, p);
  same.load(dir / "r.mnrm");
  EXPECT_EQ(same.roadmap().countEdges(true), mm.roadmap().countEdges(true));
  EXPECT_EQ(same.roadmap().fingerprint.world, mm.fingerprint().world);

  const auto other_sc = world::loadBuiltinScenario("warehouse");
  const auto other_maps = mapping::buildScenarioMaps(other_sc);
  planning::MultiModalPlanner other(other_sc, other_maps, p);
  try {
    other.load(dir / "r.mnrm");
    FAIL() << "another world's roadmap was accepted";
  } catch (const planning::RoadmapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("different world"), std::string::npos) << e.what();
  }
  planning::MmPrmParams q = p;
  q.air_nodes = 301;
  planning::MultiModalPlanner reparam(sc, maps, q);
  try {
    reparam.load(dir / "r.mnrm");
    FAIL() << "a roadmap of other parameters was accepted";
  } catch (const planning::RoadmapFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("roadmap parameters"), std::string::npos) << what;
    EXPECT_EQ(what.find("world"), std::string::npos) << what;  // only what differs is named
  }
  std::filesystem::remove_all(dir);
}

TEST(Roadmap, AFileWithoutFingerprintIsValidatedOnTheMapsItIsUsedOn) {
  // The hand-made three-node graph (drive 0-1, flights to an air node above x = 0.5) loaded in
  // a world with a wall across x = 0.5: no edge through the wall survives.
  const auto w = testutil::MmPrmWorld::fromYaml(R"(
scenario: {name: wall}
world:
  bounds_m: {min: [-2, -2, 0], max: [3, 2, 3]}
  obstacles:
    - {center_m: [0.5, 0], size_m: [0.1, 3.9, 2.9]}
start: {position_m: [-1, 0]}
goals:
  - {position_m: [2, 0]}
)");
  planning::MultiModalPlanner mm(w->sc, w->maps, {});
  mm.load(roadmapData("three_nodes_v2.mnrm"));
  EXPECT_EQ(mm.roadmap().countEdges(true), 0u) << "ground edges through the wall";
  EXPECT_EQ(mm.roadmap().countEdges(false), 0u) << "air edges through the wall";
  EXPECT_FALSE(mm.roadmap().hasLazyFlags());
}
