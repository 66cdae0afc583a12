// Lazy MM-PRM (MmPrmParams::lazy_edges): the lazy build holds every eager edge at the same
// cost, validating all of it gives the eager roadmap array for array, and lazy queries find
// the eager optimum while validating only a small part of the roadmap.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

#include "mmprm_fixture.hpp"
#include "planning/multimodal_planner.hpp"

using namespace morphnav;

namespace {

planning::MmPrmParams smallParams(bool lazy) {
  planning::MmPrmParams p;
  p.ground_nodes = 700;
  p.air_nodes = 900;
  p.lazy_edges = lazy;
  return p;
}

// Row by row: every edge of `eager` is in `lazy` at the same cost (bit for bit).
void expectEagerEdgesInLazy(const planning::Roadmap& eager, const planning::Roadmap& lazy) {
  for (bool air : {false, true}) {
    const auto &me = eager.adjacency(air), &ml = lazy.adjacency(air);
    for (std::uint32_t u = 0; u < eager.size(); ++u) {
      std::map<std::uint32_t, float> row;
      for (const auto* e = ml.begin(u); e != ml.end(u); ++e)
        row[e->to] = e->cost;
      for (const auto* e = me.begin(u); e != me.end(u); ++e) {
        const auto it = row.find(e->to);
        ASSERT_NE(it, row.end()) << (air ? "air " : "ground ") << u << " -> " << e->to;
        EXPECT_EQ(it->second, e->cost);
      }
    }
  }
}

void expectSameArrays(const planning::Roadmap& a, const planning::Roadmap& b) {
  for (bool air : {false, true}) {
    const auto &ma = a.adjacency(air), &mb = b.adjacency(air);
    ASSERT_EQ(ma.offsets, mb.offsets) << (air ? "air" : "ground");
    ASSERT_EQ(ma.edges.size(), mb.edges.size());
    for (std::size_t i = 0; i < ma.edges.size(); ++i) {
      ASSERT_EQ(ma.edges[i].to, mb.edges[i].to) << i;
      ASSERT_EQ(ma.edges[i].cost, mb.edges[i].cost) << i;
    }
  }
}

}  // namespace

TEST(LazyRoadmap, HoldsTheEagerEdgesAndValidatesToTheEagerRoadmap) {
  for (const char* name : {"cast_arena", "gap_detour"}) {
    SCOPED_TRACE(name);
    const auto w = testutil::MmPrmWorld::builtin(name);
    const planning::Roadmap eager = planning::buildMmPrm(w->ctx, smallParams(false));
    planning::Roadmap lazy = planning::buildMmPrm(w->ctx, smallParams(true));
    ASSERT_EQ(lazy.size(), eager.size());
    EXPECT_FALSE(eager.hasLazyFlags());
    ASSERT_TRUE(lazy.hasLazyFlags());
    expectEagerEdgesInLazy(eager, lazy);
    for (bool ground : {true, false}) {
      // Every lazy edge starts unchecked, and the walls make some of them invalid.
      EXPECT_EQ(lazy.countUnchecked(ground), lazy.countEdges(ground));
      EXPECT_GT(lazy.countEdges(ground), eager.countEdges(ground)) << ground;
    }
    const std::size_t pairs = lazy.countEdges(true) + lazy.countEdges(false);
    EXPECT_EQ(planning::validateAllEdges(w->ctx, lazy), pairs);
    EXPECT_FALSE(lazy.hasLazyFlags());
    expectSameArrays(lazy, eager);
  }
}

// Every query between the scenario's points (start and goals, both ways): the same energy as
// on the eager roadmap, with landmarks built on the lazy graph, while most of the lazy
// roadmap stays unchecked. The searches meet invalid edges on the way (and go around them).
TEST(LazyRoadmap, QueriesFindTheEagerOptimum) {
  std::size_t invalid = 0;
  for (const char* name : {"cast_arena", "platform", "gap_detour"}) {
    SCOPED_TRACE(name);
    const auto w = testutil::MmPrmWorld::builtin(name);
    const planning::Roadmap eager = planning::buildMmPrm(w->ctx, smallParams(false));
    planning::Roadmap lazy = planning::buildMmPrm(w->ctx, smallParams(true));
    const auto eager_lm = planning::RoadmapLandmarks::build(eager, w->ctx, 8);
    const auto lazy_lm = planning::RoadmapLandmarks::build(lazy, w->ctx, 8);
    std::vector<core::Vec3> points{w->sc.start.position};
    for (const auto& g : w->sc.goals)
      points.push_back(g.position);
    int queries = 0;
    for (std::size_t a = 0; a < points.size(); ++a) {
      for (std::size_t b = 0; b < points.size(); ++b) {
        if (a == b) continue;
        planning::MultiModalQuery q;
        q.start = points[a];
        q.goal = points[b];
        const auto want = planning::planMultiModal(eager, w->ctx, q, false, &eager_lm);
        planning::MultiModalSearch search;
        const auto got = planning::planMultiModalLazy(lazy, w->ctx, q, false, &lazy_lm, &search);
        ASSERT_EQ(got.feasible, want.feasible) << a << " -> " << b << ": " << got.reason;
        if (!want.feasible) continue;
        ++queries;
        invalid += search.edges_invalid;
        EXPECT_NEAR(got.energyTotal(), want.energyTotal(), 1e-9 * want.energyTotal())
            << a << " -> " << b;
        EXPECT_EQ(got.transitions, want.transitions);
      }
    }
    EXPECT_GE(queries, 2);
    // The queries validated a small part of the roadmap (12 % in the small gap_detour world).
    const std::size_t unchecked = lazy.countUnchecked(true) + lazy.countUnchecked(false);
    const std::size_t stored = lazy.countEdges(true) + lazy.countEdges(false);
    EXPECT_GT(unchecked, stored * 3 / 4);
  }
  EXPECT_GT(invalid, 0u);
}

TEST(LazyRoadmap, IsSavedOnlyValidated) {
  const auto w = testutil::MmPrmWorld::builtin("cast_arena");
  planning::Roadmap lazy = planning::buildMmPrm(w->ctx, smallParams(true));
  const auto dir = std::filesystem::temp_directory_path() / "morphnav_lazy_roadmap";
  std::filesystem::create_directories(dir);
  EXPECT_THROW(lazy.save(dir / "lazy.mnrm"), std::logic_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "lazy.mnrm"));

  // The planner validates what is left before writing: the file holds the eager roadmap.
  planning::MmPrmParams p = smallParams(true);
  p.landmarks = 0;
  planning::MultiModalPlanner mm(w->sc, w->maps, p);
  mm.build();
  planning::MultiModalQuery q;
  q.start = w->sc.goals[0].position;
  q.goal = w->sc.goals[1].position;
  ASSERT_TRUE(mm.plan(q).feasible);
  mm.save(dir / "planner.mnrm");
  const planning::Roadmap eager = planning::buildMmPrm(w->ctx, smallParams(false));
  expectSameArrays(planning::Roadmap::load(dir / "planner.mnrm"), eager);
  std::filesystem::remove_all(dir);
}
