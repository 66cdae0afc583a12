#include "planning/mm_prm.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <random>
#include <thread>

#include "core/portable_random.hpp"

namespace morphnav::planning {
namespace {

constexpr double kSurfaceSnap = 0.15;  // m: a point this close above a surface is on it

// nanoflann adaptor over a compact copy of the node positions (the tree reads them in random
// order; 24-byte records instead of whole nodes keep more of them in cache).
struct NodeCloud {
  std::vector<std::array<double, 3>> pts;
  explicit NodeCloud(const std::vector<RoadmapNode>& nodes) : pts(nodes.size()) {
    for (std::size_t i = 0; i < nodes.size(); ++i)
      pts[i] = {nodes[i].position.x(), nodes[i].position.y(), nodes[i].position.z()};
  }
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][dim]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, NodeCloud>,
                                                   NodeCloud, 3, std::uint32_t>;

// A group query's candidates, collected by nanoflann straight into structure-of-arrays form.
// The group's own members are put in first (in index order) and skipped here, as are the
// earlier new nodes, which own their pairs with this group.
struct GroupCandidates {
  std::vector<double> x, y, z;
  std::vector<std::uint32_t> id;
  void clear() {
    x.clear();
    y.clear();
    z.clear();
    id.clear();
  }
  void push(const std::array<double, 3>& p, std::uint32_t j) {
    x.push_back(p[0]);
    y.push_back(p[1]);
    z.push_back(p[2]);
    id.push_back(j);
  }
};

// nanoflann's result-set interface (as its RadiusResultSet) over GroupCandidates.
struct CandidateCollector {
  double radius;  // squared, as nanoflann's L2_Simple distances
  const NodeCloud* cloud;
  std::uint32_t first_new, group_end;
  GroupCandidates* out;
  double worstDist() const { return radius; }
  bool full() const { return true; }
  bool addPoint(double dist, std::uint32_t j) {
    if (dist < radius && (j < first_new || j >= group_end)) out->push(cloud->pts[j], j);
    return true;
  }
};

core::Vec3 airPoint(const MmPrmContext& ctx, const RoadmapNode& n) {
  if (n.kind == NodeKind::kAir) return n.position;
  return n.position + core::Vec3(0, 0, takeoffHeight(ctx));
}

bool isLandingSpot(const MmPrmContext& ctx, const core::Vec3& ground_point) {
  return ctx.ground->obstacleDistance(ground_point) >= ctx.air->radius() &&
         ctx.air->stateValid(ground_point + core::Vec3(0, 0, takeoffHeight(ctx)));
}

RoadmapNode groundNode(const MmPrmContext& ctx, const core::Vec3& p, int surface) {
  RoadmapNode n;
  n.kind = NodeKind::kGround;
  n.surface = surface;
  n.position = {p.x(), p.y(), ctx.ground->surfaces().surfaces()[surface].height};
  n.landing = isLandingSpot(ctx, n.position);
  return n;
}

// C_f of a flight a -> b through the take-off points pa / pb (the vertical legs included).
float flightEnergy(const MmPrmContext& ctx, const RoadmapNode& a, const core::Vec3& pa,
                   const RoadmapNode& b, const core::Vec3& pb) {
  const auto& e = *ctx.energy;
  return static_cast<float>(e.flyingEdgeCost(a.position, pa) + e.flyingEdgeCost(pa, pb) +
                            e.flyingEdgeCost(pb, b.position));
}

// The costs of one neighbour pair (i, j), both directions; j is the neighbour of the owner i.
struct PairCosts {
  std::uint32_t j = 0;
  float ground_ij = kNoEdge, ground_ji = kNoEdge, air_ij = kNoEdge, air_ji = kNoEdge;
};

// What every pair of a node needs about its flight end, computed once per node.
struct FlightEnd {
  core::Vec3 point;         // airPoint(): the node, or the take-off point above it
  double ball = -1;         // DistanceField::clearBall(point, UAS radius), less 1 µm (rounding)
  bool in_bounds = false;   // `point` inside the distance field's bounds
  double up = 0, down = 0;  // C_f of the vertical leg node -> point and point -> node
};

FlightEnd flightEnd(const MmPrmContext& ctx, const RoadmapNode& n) {
  FlightEnd f;
  f.point = airPoint(ctx, n);
  f.ball = ctx.air->field().clearBall(f.point, ctx.air->radius()) - 1e-6;
  f.in_bounds = ctx.air->field().bounds().contains(f.point);
  // An air node is its own flight end: no vertical legs (flyingEdgeCost(p, p) is 0 exactly).
  if (n.kind != NodeKind::kAir) {
    f.up = ctx.energy->flyingEdgeCost(n.position, f.point);
    f.down = ctx.energy->flyingEdgeCost(f.point, n.position);
  }
  return f;
}

// SphereClearance::box(flight end, R) of the nodes, computed when a pair first needs one (a
// node in open space never does). One cache per thread: no sharing, no locks.
class BoxCache {
 public:
  BoxCache(const MmPrmContext& ctx, const std::vector<FlightEnd>& ends, double reach)
      : clearance_(&ctx.air->clearance()),
        ends_(&ends),
        reach_(reach),
        box_(ends.size()),
        known_(ends.size(), 0) {}
  const core::Aabb& operator()(std::uint32_t i) {
    if (!known_[i]) {
      box_[i] = clearance_->box((*ends_)[i].point, reach_);
      known_[i] = 1;
    }
    return box_[i];
  }

 private:
  const mapping::SphereClearance* clearance_;
  const std::vector<FlightEnd>* ends_;
  double reach_;
  std::vector<core::Aabb> box_;
  std::vector<std::uint8_t> known_;
};

// The parameter s in [0, 1] up to which the segment from + s (to - from) stays inside `box`
// (0 unless `from` is in it); `step` holds 1 / (to - from) per axis, 0 where they are equal
// (one set of divisions per pair serves both ends' boxes, with step negated for the other end).
double insideUpTo(const core::Aabb& box, const core::Vec3& from, const core::Vec3& step) {
  if (!box.contains(from)) return 0.0;
  double s = 1.0;
  for (int d = 0; d < 3; ++d) {
    if (step[d] > 0.0) s = std::min(s, (box.max[d] - from[d]) * step[d]);
    if (step[d] < 0.0) s = std::min(s, (box.min[d] - from[d]) * step[d]);
  }
  return s;
}

// AirMotionValidator::motionValid(ea.point, eb.point) (symmetric), answered without tracing
// when certificates at the two ends cover the whole segment: each end's clear ball
// (DistanceField::clearBall; the segment between two points of the bounds stays inside them)
// and each end's SphereClearance box (distance >= radius everywhere inside it). Each certifies an
// interval of the segment from its end; when the intervals from the two ends meet, every point
// segmentClear could sample passes. Same answers as the trace (the OMPL benchmark checks the
// edge sets are identical); in open space the balls decide, along walls the boxes.
bool flightClear(const MmPrmContext& ctx, BoxCache& boxes, std::uint32_t i, std::uint32_t j,
                 const FlightEnd& ea, const FlightEnd& eb, double len) {
  if (ea.in_bounds && eb.in_bounds && len > 0.0) {
    // Metres certified from each end by its clear ball.
    double from_a = std::max(0.0, ea.ball), from_b = std::max(0.0, eb.ball);
    if (from_a + from_b >= len) return true;
    // The box of the end nearer an obstacle first: its ball certifies less, and along a wall
    // its box stretches farther (measured in warehouse: builds 2-5 % faster than a's first).
    core::Vec3 step;
    for (int d = 0; d < 3; ++d) {
      const double delta = eb.point[d] - ea.point[d];
      step[d] = delta != 0.0 ? 1.0 / delta : 0.0;
    }
    auto boxA = [&] { from_a = std::max(from_a, len * insideUpTo(boxes(i), ea.point, step)); };
    auto boxB = [&] { from_b = std::max(from_b, len * insideUpTo(boxes(j), eb.point, -step)); };
    const bool a_first = ea.ball <= eb.ball;
    a_first ? boxA() : boxB();
    if (from_a + from_b < len) a_first ? boxB() : boxA();
    if (from_a + from_b >= len) return true;
    // The voxels of the part neither end certifies (overlapping both parts by 1 µm): a voxel
    // that blocks there blocks the whole segment's trace too.
    const double s0 = std::clamp((from_a - 1e-6) / len, 0.0, 1.0);
    const double s1 = std::clamp(1.0 - (from_b - 1e-6) / len, 0.0, 1.0);
    const core::Vec3 d = eb.point - ea.point;
    using Verdict = mapping::SphereClearance::Verdict;
    const Verdict v = ctx.air->clearance().voxelsVerdict(ea.point + s0 * d, ea.point + s1 * d);
    if (v != Verdict::kUnknown) return v == Verdict::kClear;
  }
  // The boxes hold the field's clear blocks along the segment (its block test would fail),
  // and the voxels were just tested.
  return ctx.air->motionValidTraced(ea.point, eb.point);
}

// Both directions' costs of the pair; false when neither mode is valid. The flight costs are
// flightEnergy()'s sums in the same order, so they equal flightCost() bit for bit.
bool pairCosts(const MmPrmContext& ctx, BoxCache& boxes, const Roadmap& r,
               const std::vector<FlightEnd>& ends, std::uint32_t i, std::uint32_t j, PairCosts& out,
               bool lazy) {
  const RoadmapNode& a = r.nodes[i];
  const RoadmapNode& b = r.nodes[j];
  out.j = j;
  if (lazy) {
    // The costs driveCost() and flightCost() give a valid motion, bit for bit.
    const bool can_drive =
        a.kind == NodeKind::kGround && b.kind == NodeKind::kGround && a.surface == b.surface;
    out.ground_ij = can_drive
                        ? static_cast<float>(ctx.energy->groundEdgeCost(a.position, b.position))
                        : kNoEdge;
    out.ground_ji = can_drive
                        ? static_cast<float>(ctx.energy->groundEdgeCost(b.position, a.position))
                        : kNoEdge;
    out.air_ij = out.air_ji = kNoEdge;
    if ((a.kind == NodeKind::kAir || a.landing) && (b.kind == NodeKind::kAir || b.landing)) {
      const FlightEnd &ea = ends[i], &eb = ends[j];
      const double len = (eb.point - ea.point).norm();
      const auto [ab, ba] = ctx.energy->flyingEdgeCostsBothWays(ea.point, eb.point, len);
      out.air_ij = static_cast<float>(ea.up + ab + eb.down);
      out.air_ji = static_cast<float>(eb.up + ba + ea.down);
    }
    return can_drive || std::isfinite(out.air_ij);
  }
  out.ground_ij = driveCost(ctx, a, b);
  // GroundMotionValidator::motionValid is symmetric: the way back needs its cost, not a check.
  out.ground_ji = std::isfinite(out.ground_ij)
                      ? static_cast<float>(ctx.energy->groundEdgeCost(b.position, a.position))
                      : kNoEdge;
  // As flightCost() both ways, validating the (symmetric) motion once.
  out.air_ij = out.air_ji = kNoEdge;
  const bool can_fly =
      (a.kind == NodeKind::kAir || a.landing) && (b.kind == NodeKind::kAir || b.landing);
  if (can_fly) {
    const FlightEnd &ea = ends[i], &eb = ends[j];
    const double len = (eb.point - ea.point).norm();
    if (flightClear(ctx, boxes, i, j, ea, eb, len)) {
      const auto [ab, ba] = ctx.energy->flyingEdgeCostsBothWays(ea.point, eb.point, len);
      out.air_ij = static_cast<float>(ea.up + ab + eb.down);
      out.air_ji = static_cast<float>(eb.up + ba + ea.down);
    }
  }
  return std::isfinite(out.ground_ij) || std::isfinite(out.air_ij);
}

// Neighbours per node within R if the nodes filled their bounding box evenly: what the
// builder's work sizes (candidate scans, box reach) are tuned by. Every node counts (a
// repair's new nodes are scanned against the old ones too).
double expectedNeighbours(const Roadmap& r) {
  core::Aabb all{r.nodes.front().position, r.nodes.front().position};
  for (const RoadmapNode& node : r.nodes) {
    all.min = all.min.cwiseMin(node.position);
    all.max = all.max.cwiseMax(node.position);
  }
  const core::Vec3 extent = all.size().cwiseMax(core::Vec3::Constant(r.radius));
  const double ball = 4.0 / 3.0 * M_PI * r.radius * r.radius * r.radius;
  return std::max(1.0, static_cast<double>(r.nodes.size()) * ball / extent.prod());
}

}  // namespace

double takeoffHeight(const MmPrmContext& ctx) {
  // The distance field under-reports by up to sqrt(3) voxels: clear the surface by that too.
  return ctx.air->radius() + std::sqrt(3.0) * ctx.air->field().resolution() + 0.03;
}

float flightCost(const MmPrmContext& ctx, const RoadmapNode& a, const RoadmapNode& b) {
  if ((a.kind == NodeKind::kGround && !a.landing) || (b.kind == NodeKind::kGround && !b.landing)) {
    return kNoEdge;
  }
  const core::Vec3 pa = airPoint(ctx, a), pb = airPoint(ctx, b);
  if (!ctx.air->motionValid(pa, pb)) return kNoEdge;
  return flightEnergy(ctx, a, pa, b, pb);
}

float driveCost(const MmPrmContext& ctx, const RoadmapNode& a, const RoadmapNode& b) {
  if (a.kind != NodeKind::kGround || b.kind != NodeKind::kGround || a.surface != b.surface) {
    return kNoEdge;
  }
  if (!ctx.ground->motionValid(a.position, b.position)) return kNoEdge;
  return static_cast<float>(ctx.energy->groundEdgeCost(a.position, b.position));
}

RoadmapNode classifyPoint(const MmPrmContext& ctx, const core::Vec3& p) {
  const int s = ctx.ground->surfaceOf(p);
  if (s >= 0 && std::abs(p.z() - ctx.ground->surfaces().surfaces()[s].height) <= kSurfaceSnap) {
    return groundNode(ctx, p, s);
  }
  RoadmapNode n;
  n.kind = NodeKind::kAir;
  n.position = p;
  return n;
}

void connectNodes(const MmPrmContext& ctx, Roadmap& roadmap, std::size_t first_new, int threads,
                  bool lazy) {
  const std::size_t n = roadmap.nodes.size();
  if (first_new >= n) return;
  const NodeCloud cloud(roadmap.nodes);
  // Leaves of 64: the group queries below are wide, so fewer, fuller leaves (measured). The
  // constructor builds the index (a second buildIndex() would build it again).
  const KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(64));
  const double r2 = roadmap.radius * roadmap.radius;
  std::vector<FlightEnd> ends(n);
  for (std::size_t i = 0; i < n; ++i)
    ends[i] = flightEnd(ctx, roadmap.nodes[i]);
  // 1. Every new pair once, owned by its new node i: with an old node, or with a later new node.
  //    The pairs of node i are contiguous in its thread's list: [span[i].first, span[i].second).
  threads = std::max(1, threads);
  std::vector<core::LargeVector<PairCosts>> pairs(static_cast<std::size_t>(threads));
  // Each thread's count of the new edges per node and mode (ground, air), for the CSR below.
  std::vector<std::vector<std::array<std::uint32_t, 2>>> degree(static_cast<std::size_t>(threads));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> span(n, {0, 0});
  // Neighbours come group by group: up to kGroup consecutive new nodes (spatially compact
  // after the Z-order sort) share one k-d query of radius R + their spread around the
  // centroid, and each member then filters the shared candidates by its own distance. One
  // tree descent per group instead of per node; the pair set is the same as per-node queries:
  // |q - c| <= |q - p| + |p - c| < R + spread. A group closes before its bounding box grows
  // past `across` (the Z-order curve jumps now and then), so that no member scans a candidate
  // ball much wider than its own. The best width shrinks as the roadmap gets denser (wider
  // groups save queries, but every member scans every candidate): measured on cast_arena and
  // warehouse at 1k and 5k nodes (about 11 to 200 neighbours per node), 11 / cbrt(expected
  // neighbours) R, kept within [2, 8] R, and 48 members were as fast as any setting tried.
  constexpr std::size_t kGroup = 48;
  const double neighbours = expectedNeighbours(roadmap);
  const double across = std::clamp(11.0 / std::cbrt(neighbours), 2.0, 8.0) * roadmap.radius;
  std::vector<std::uint32_t> group_start;  // first node of each group, then n
  for (std::size_t i = first_new; i < n;) {
    group_start.push_back(static_cast<std::uint32_t>(i));
    core::Aabb box{roadmap.nodes[i].position, roadmap.nodes[i].position};
    std::size_t e = i + 1;
    for (; e < n && e - i < kGroup; ++e) {
      const core::Vec3& q = roadmap.nodes[e].position;
      const core::Aabb grown{box.min.cwiseMin(q), box.max.cwiseMax(q)};
      if (grown.size().norm() > across) break;
      box = grown;
    }
    i = e;
  }
  const std::size_t groups = group_start.size();
  group_start.push_back(static_cast<std::uint32_t>(n));
  std::vector<std::uint32_t> owner(n, 0);  // thread that holds node i's pairs
  for (std::size_t g = 0; g < groups; ++g) {
    for (std::size_t i = group_start[g]; i < group_start[g + 1]; ++i)
      owner[i] = static_cast<std::uint32_t>(g % static_cast<std::size_t>(threads));
  }
  // Boxes reach R where a node has many neighbours to share its box with, R / 2 where it has
  // few (half the growth steps; measured best at about 11 and 55 neighbours per node).
  const double box_reach = std::clamp(neighbours / 40.0, 0.5, 1.0) * roadmap.radius;
  auto work = [&](int t) {
    GroupCandidates cand;
    std::vector<double> d2;  // one member's squared distances to the candidates
    std::vector<std::uint32_t> pick;
    BoxCache boxes(ctx, ends, box_reach);
    auto& out = pairs[static_cast<std::size_t>(t)];
    auto& deg = degree[static_cast<std::size_t>(t)];
    deg.assign(n, {0, 0});
    std::size_t owned = 0;  // nodes whose pairs are in `out`
    for (std::size_t g = static_cast<std::size_t>(t); g < groups;
         g += static_cast<std::size_t>(threads)) {
      const std::size_t lo = group_start[g], hi = group_start[g + 1];
      core::Vec3 centre = core::Vec3::Zero();
      for (std::size_t i = lo; i < hi; ++i)
        centre += roadmap.nodes[i].position;
      centre /= static_cast<double>(hi - lo);
      double spread = 0.0;
      for (std::size_t i = lo; i < hi; ++i)
        spread = std::max(spread, (roadmap.nodes[i].position - centre).norm());
      const double reach = roadmap.radius + spread + 1e-9;
      // The members first, in index order: member t pairs with the members after it.
      cand.clear();
      for (std::size_t i = lo; i < hi; ++i)
        cand.push(cloud.pts[i], static_cast<std::uint32_t>(i));
      CandidateCollector collect{reach * reach, &cloud, static_cast<std::uint32_t>(first_new),
                                 static_cast<std::uint32_t>(hi), &cand};
      tree.findNeighbors(collect, centre.data(), nanoflann::SearchParams());
      const std::size_t m = cand.id.size();
      d2.resize(m);
      pick.resize(m);
      for (std::size_t i = lo; i < hi; ++i) {
        const auto& p = cloud.pts[i];
        const std::size_t c0 = i - lo + 1;
        // nanoflann's L2_Simple metric and test, term by term; the distances without branches
        // (the compiler vectorises this loop), then the selection (one in six to one in twelve
        // candidates pass, unpredictably) without branches either.
        for (std::size_t c = c0; c < m; ++c) {
          const double dx = p[0] - cand.x[c], dy = p[1] - cand.y[c], dz = p[2] - cand.z[c];
          d2[c] = dx * dx + dy * dy + dz * dz;
        }
        std::size_t k = 0;
        for (std::size_t c = c0; c < m; ++c) {
          pick[k] = static_cast<std::uint32_t>(c);
          k += d2[c] < r2 ? 1u : 0u;
        }
        span[i].first = static_cast<std::uint32_t>(out.size());
        // Room for this thread's remaining nodes at the density seen so far (growth is rare:
        // each one copies the whole list).
        if (out.capacity() - out.size() < k) {
          const std::size_t left = (n - i) / static_cast<std::size_t>(threads) + kGroup;
          const std::size_t per_node = owned > 0 ? out.size() / owned + 1 : k;
          out.reserve(out.size() + k + per_node * left * 5 / 4);
        }
        ++owned;
        PairCosts c;
        for (std::size_t s = 0; s < k; ++s) {
          if (pairCosts(ctx, boxes, roadmap, ends, static_cast<std::uint32_t>(i), cand.id[pick[s]],
                        c, lazy)) {
            out.push_back(c);
            const std::uint32_t ground = std::isfinite(c.ground_ij), air = std::isfinite(c.air_ij);
            deg[i][0] += ground;
            deg[c.j][0] += ground;
            deg[i][1] += air;
            deg[c.j][1] += air;
          }
        }
        span[i].second = static_cast<std::uint32_t>(out.size());
      }
    }
  };
  // A worker's exception (bad_alloc) is carried to the caller, not std::terminate.
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(threads));
  const auto guarded = [&](int t) {
    try {
      work(t);
    } catch (...) {
      failed[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(guarded, t);
  guarded(0);
  for (auto& th : pool)
    th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);

  // 2. Each mode's CSR straight from the pair lists (no sort): old edges first, then the new
  //    pairs in owner order, so the adjacency does not depend on the thread count. A pair's
  //    two directions are valid together (both motions are symmetric), so one test per mode.
  auto pairsOf = [&](std::size_t i) {
    const auto& v = pairs[owner[i]];
    return std::pair{v.data() + span[i].first, v.data() + span[i].second};
  };
  Roadmap::ModeAdjacency modes[2];
  for (int m = 0; m < 2; ++m) {
    const Roadmap::ModeAdjacency& old = roadmap.adjacency(m == 1);
    auto& offsets = modes[m].offsets;
    offsets.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
      offsets[i + 1] = static_cast<std::uint32_t>(old.degree(i));
    for (const auto& deg : degree) {
      for (std::size_t i = 0; i < n; ++i)
        offsets[i + 1] += deg[i][static_cast<std::size_t>(m)];
    }
  }
  std::vector<std::uint32_t> cursor[2];
  for (int m = 0; m < 2; ++m) {
    auto& offsets = modes[m].offsets;
    for (std::size_t i = 0; i < n; ++i)
      offsets[i + 1] += offsets[i];
    modes[m].edges.resize(offsets[n]);
    cursor[m].resize(n);
    const Roadmap::ModeAdjacency& old = roadmap.adjacency(m == 1);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t d = old.degree(i);
      if (d > 0) std::copy(old.begin(i), old.begin(i) + d, modes[m].edges.data() + offsets[i]);
      cursor[m][i] = offsets[i] + static_cast<std::uint32_t>(d);
    }
    // Lazy flags: the old edges keep theirs (checked when they have none), the new ones are
    // unchecked in a lazy build.
    if (lazy || !old.unchecked.empty()) {
      auto& flags = modes[m].unchecked;
      flags.assign(modes[m].edges.size(), 0);
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t d = old.degree(i);
        if (!old.unchecked.empty())
          std::copy_n(old.unchecked.begin() + old.offsets[i], d, flags.begin() + offsets[i]);
        std::fill(flags.begin() + offsets[i] + d, flags.begin() + offsets[i + 1], lazy ? 1 : 0);
      }
    }
  }
  Roadmap::ModeEdge* ground = modes[0].edges.data();
  Roadmap::ModeEdge* air = modes[1].edges.data();
  for (std::size_t i = first_new; i < n; ++i) {
    const auto [b, e] = pairsOf(i);
    const auto from = static_cast<std::uint32_t>(i);
    for (const PairCosts* p = b; p != e; ++p) {
      if (std::isfinite(p->ground_ij)) {
        ground[cursor[0][i]++] = {p->j, p->ground_ij};
        ground[cursor[0][p->j]++] = {from, p->ground_ji};
      }
      if (std::isfinite(p->air_ij)) {
        air[cursor[1][i]++] = {p->j, p->air_ij};
        air[cursor[1][p->j]++] = {from, p->air_ji};
      }
    }
  }
  roadmap.setAdjacency(std::move(modes[0]), std::move(modes[1]));
}

std::size_t validateAllEdges(const MmPrmContext& ctx, Roadmap& roadmap) {
  std::size_t validated = 0;
  for (const bool air : {false, true}) {
    for (std::uint32_t u = 0; u < roadmap.size(); ++u) {
      const Roadmap::ModeAdjacency& m = roadmap.adjacency(air);
      for (std::size_t e = m.offsets[u]; e < m.offsets[u] + m.degree(u); ++e) {
        const std::uint32_t v = m.edges[e].to;
        if (v < u || !m.isUnchecked(e)) continue;  // each pair once, from its lower node
        const RoadmapNode &a = roadmap.nodes[u], &b = roadmap.nodes[v];
        roadmap.setChecked(air, u, v,
                           std::isfinite(air ? flightCost(ctx, a, b) : driveCost(ctx, a, b)));
        ++validated;
      }
    }
  }
  roadmap.dropInvalidEdges();
  return validated;
}

namespace {

// Samples up to `count` air nodes uniformly in `box` (clipped to the flyable volume).
void sampleAir(const MmPrmContext& ctx, const MmPrmParams& params, core::Aabb box, int count,
               std::mt19937_64& rng, std::vector<RoadmapNode>& out) {
  const double r = ctx.air->radius();
  const double z_lo = ctx.ground_height + std::max(params.min_air_height, takeoffHeight(ctx));
  const double z_hi = std::min({ctx.bounds.max.z() - r, ctx.ground_height + params.max_air_height,
                                ctx.ground_height + ctx.energy->profile().air.max_altitude});
  box.min = box.min.cwiseMax(core::Vec3(ctx.bounds.min.x() + r, ctx.bounds.min.y() + r, z_lo));
  box.max = box.max.cwiseMin(core::Vec3(ctx.bounds.max.x() - r, ctx.bounds.max.y() - r, z_hi));
  if ((box.max.array() <= box.min.array()).any()) return;
  const long max_attempts = 50L * std::max(count, 1);
  int made = 0;
  for (long k = 0; k < max_attempts && made < count; ++k) {
    // z, y, x: the order in which GCC evaluated the three draws when they were constructor
    // arguments (unspecified in C++), kept so that this toolchain's roadmaps did not change;
    // written as statements, it is now the same for every compiler.
    const double z = core::uniformReal(rng, box.min.z(), box.max.z());
    const double y = core::uniformReal(rng, box.min.y(), box.max.y());
    const double x = core::uniformReal(rng, box.min.x(), box.max.x());
    const core::Vec3 p(x, y, z);
    if (!ctx.air->stateValid(p)) continue;
    RoadmapNode n;
    n.kind = NodeKind::kAir;
    n.position = p;
    out.push_back(n);
    ++made;
  }
}

// Samples up to `count` ground nodes on the surfaces, inside `box` (x-y only).
void sampleGround(const MmPrmContext& ctx, const core::Aabb& box, int count, std::mt19937_64& rng,
                  std::vector<RoadmapNode>& out) {
  const auto& surfaces = ctx.ground->surfaces();
  if (surfaces.surfaces().empty()) return;
  const long max_attempts = 200L * std::max(count, 1);
  int made = 0;
  for (long k = 0; k < max_attempts && made < count; ++k) {
    int id = -1;
    const core::Vec3 p = surfaces.sampleAny(rng, &id);
    if (id < 0 || p.x() < box.min.x() || p.y() < box.min.y() || p.x() > box.max.x() ||
        p.y() > box.max.y()) {
      continue;
    }
    if (ctx.ground->surfaceOf(p) != id) continue;
    out.push_back(groundNode(ctx, p, id));
    ++made;
  }
}

}  // namespace

namespace {

// Spreads the low 10 bits of v to every third bit (Morton interleave).
std::uint32_t spreadBits(std::uint32_t v) {
  v &= 0x3FF;
  v = (v | (v << 16)) & 0x030000FF;
  v = (v | (v << 8)) & 0x0300F00F;
  v = (v | (v << 4)) & 0x030C30C3;
  v = (v | (v << 2)) & 0x09249249;
  return v;
}

// Orders the nodes along a Z-order curve over the bounds: neighbours within R then have nearby
// indices, so the CSR fill, the k-d tree and the distance-field reads stay in cache (at 20k
// nodes the unordered fill was dominated by cache misses). Deterministic: ties keep the
// sampling order.
void sortSpatially(const core::Aabb& bounds, std::vector<RoadmapNode>& nodes) {
  const core::Vec3 size = bounds.size().cwiseMax(core::Vec3::Constant(1e-9));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keys(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const core::Vec3 u = ((nodes[i].position - bounds.min).cwiseQuotient(size) * 1023.0)
                             .cwiseMax(core::Vec3::Zero())
                             .cwiseMin(core::Vec3::Constant(1023.0));
    const std::uint32_t code = spreadBits(static_cast<std::uint32_t>(u.x())) |
                               (spreadBits(static_cast<std::uint32_t>(u.y())) << 1) |
                               (spreadBits(static_cast<std::uint32_t>(u.z())) << 2);
    keys[i] = {code, static_cast<std::uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<RoadmapNode> sorted;
  sorted.reserve(nodes.size());
  for (const auto& [code, i] : keys)
    sorted.push_back(nodes[i]);
  nodes = std::move(sorted);
}

}  // namespace

double roadmapEdgeBytesBound(std::size_t nodes, double radius, const core::Aabb& bounds) {
  const double area = std::max(bounds.size().x(), radius) * std::max(bounds.size().y(), radius);
  const double n = static_cast<double>(nodes);
  const double neighbours = std::min(n, n * M_PI * radius * radius / area);
  return 0.5 * n * neighbours * 64.0;
}

Roadmap buildMmPrm(const MmPrmContext& ctx, const MmPrmParams& params) {
  // Before any allocation: the node counts and radius the caller asked for must fit.
  const std::size_t asked = static_cast<std::size_t>(std::max(0, params.ground_nodes)) +
                            static_cast<std::size_t>(std::max(0, params.air_nodes));
  const double need = roadmapEdgeBytesBound(asked, params.radius, ctx.bounds);
  if (need > static_cast<double>(params.memory_budget_bytes)) {
    char why[320];
    std::snprintf(
        why, sizeof why,
        "a roadmap of %zu nodes with radius %.2f m over %.0f x %.0f m needs up to %.1f GB "
        "for its edges, over the budget of %.1f GB: lower the node counts "
        "(--ground-nodes / --air-nodes) or the radius (--radius)",
        asked, params.radius, ctx.bounds.size().x(), ctx.bounds.size().y(), need / 1e9,
        static_cast<double>(params.memory_budget_bytes) / 1e9);
    throw RoadmapBudgetError(why);
  }
  Roadmap r;
  r.radius = params.radius;
  std::mt19937_64 rng(params.seed);
  sampleGround(ctx, ctx.bounds, params.ground_nodes, rng, r.nodes);
  sampleAir(ctx, params, ctx.bounds, params.air_nodes, rng, r.nodes);
  sortSpatially(ctx.bounds, r.nodes);
  connectNodes(ctx, r, 0, params.threads, params.lazy_edges);
  return r;
}

std::size_t repairRoadmap(const MmPrmContext& ctx, Roadmap& roadmap, const core::Aabb& changed,
                          const MmPrmParams& params) {
  // The edge lists below carry no lazy flags: an unchecked edge would come out as validated.
  validateAllEdges(ctx, roadmap);
  const std::size_t n = roadmap.nodes.size();
  // 1. Nodes inside the region: still valid?
  std::vector<std::int64_t> new_index(n, -1);
  std::vector<RoadmapNode> kept;
  for (std::size_t i = 0; i < n; ++i) {
    RoadmapNode node = roadmap.nodes[i];
    if (changed.contains(node.position)) {
      if (node.kind == NodeKind::kGround) {
        if (ctx.ground->surfaceOf(node.position) != node.surface) continue;
        node.landing = isLandingSpot(ctx, node.position);
      } else if (!ctx.air->stateValid(node.position)) {
        continue;
      }
    }
    new_index[i] = static_cast<std::int64_t>(kept.size());
    kept.push_back(node);
  }
  // 2. Edges: drop those of removed nodes, re-validate those whose segment meets the region.
  core::Aabb grown = changed;
  const double pad = ctx.air->radius() + takeoffHeight(ctx);
  grown.min -= core::Vec3::Constant(pad);
  grown.max += core::Vec3::Constant(pad);
  Roadmap out;
  out.radius = roadmap.radius;
  out.nodes = kept;
  std::vector<std::pair<std::uint32_t, RoadmapEdge>> directed;
  for (std::size_t i = 0; i < n; ++i) {
    if (new_index[i] < 0) continue;
    for (RoadmapEdge edge : roadmap.edgesOf(i)) {
      if (new_index[edge.to] < 0) continue;
      edge.to = static_cast<std::uint32_t>(new_index[edge.to]);
      const auto& a = kept[static_cast<std::size_t>(new_index[i])];
      const auto& b = kept[edge.to];
      const core::Vec3 lo = a.position.cwiseMin(b.position), hi = a.position.cwiseMax(b.position);
      const bool touches =
          (lo.array() <= grown.max.array()).all() && (hi.array() >= grown.min.array()).all();
      if (touches) {
        edge.ground_cost = driveCost(ctx, a, b);
        edge.air_cost = flightCost(ctx, a, b);
        if (!std::isfinite(edge.ground_cost) && !std::isfinite(edge.air_cost)) continue;
      }
      directed.emplace_back(static_cast<std::uint32_t>(new_index[i]), edge);
    }
  }
  out.setEdges(std::move(directed));
  // 3. Resample the region in proportion to its share of the world and connect.
  const core::Vec3 world = ctx.bounds.size();
  const core::Vec3 clip_lo = changed.min.cwiseMax(ctx.bounds.min);
  const core::Vec3 clip_hi = changed.max.cwiseMin(ctx.bounds.max);
  const core::Vec3 ext = (clip_hi - clip_lo).cwiseMax(core::Vec3::Zero());
  const double area_share = ext.x() * ext.y() / (world.x() * world.y());
  const double volume_share = area_share * ext.z() / world.z();
  std::mt19937_64 rng(params.seed ^
                      static_cast<std::uint64_t>(out.nodes.size()) * 0x9E3779B97F4A7C15ull);
  const std::size_t first_new = out.nodes.size();
  sampleGround(ctx, changed, static_cast<int>(std::lround(params.ground_nodes * area_share)), rng,
               out.nodes);
  sampleAir(ctx, params, changed, static_cast<int>(std::lround(params.air_nodes * volume_share)),
            rng, out.nodes);
  connectNodes(ctx, out, first_new, params.threads, params.lazy_edges);
  roadmap = std::move(out);
  return roadmap.nodes.size() - first_new;
}

}  // namespace morphnav::planning
