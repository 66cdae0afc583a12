#include "planning/lattice_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>

namespace morphnav::planning {
namespace {

using robot::LocomotionMode;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct Column {
  core::Vec3 ground = core::Vec3::Zero();  // point on the surface
  core::Vec3 takeoff = core::Vec3::Zero();
  double takeoff_clearance = 0.0;  // DistanceField::distance at the take-off point
  int surface = -1;
  int anchor = -1;  // air level nearest the take-off point; -1: no take-off or landing here
  bool landing = false;
};

// The lattice, its states and the search. States: air points [0, n_air), columns in ground
// mode [n_air, n_air + n_col), columns in air mode (landed UAS) [n_air + n_col, n_air + 2 n_col),
// then the off-lattice start and goal.
class Oracle {
 public:
  Oracle(const MmPrmContext& ctx, const MmPrmParams& mm, const LatticeOracleParams& p)
      : ctx_(ctx), e_(*ctx.energy), p_(p), h_(p.spacing) {
    air_moves_ = latticeStencil(p.air_reach, 3);
    ground_moves_ = latticeStencil(p.ground_reach, 2);
    // The landing / take-off stencil also contains the anchor itself.
    lift_moves_ = air_moves_;
    lift_moves_.push_back({0, 0, 0});
    const core::Aabb& b = ctx.bounds;
    const double r = ctx.air->radius();
    ix0_ = static_cast<int>(std::ceil(b.min.x() / h_ - 1e-9));
    iy0_ = static_cast<int>(std::ceil(b.min.y() / h_ - 1e-9));
    nx_ = static_cast<int>(std::floor(b.max.x() / h_ + 1e-9)) - ix0_ + 1;
    ny_ = static_cast<int>(std::floor(b.max.y() / h_ + 1e-9)) - iy0_ + 1;
    // The flyable box of the MM-PRM's air sampler (sampleAir in mm_prm.cpp).
    z0_ = ctx.ground_height + std::max(mm.min_air_height, takeoffHeight(ctx));
    const double z_hi = std::min({b.max.z() - r, ctx.ground_height + mm.max_air_height,
                                  ctx.ground_height + e_.profile().air.max_altitude});
    nz_ = z_hi < z0_ ? 0 : static_cast<int>(std::floor((z_hi - z0_) / h_ + 1e-9)) + 1;
    n_col_ = static_cast<std::size_t>(nx_) * ny_;
    n_air_ = n_col_ * nz_;
    air_ok_.assign(n_air_, 0);
    clearance_.assign(n_air_, 0.0f);
    for (int k = 0; k < nz_; ++k) {
      for (int j = 0; j < ny_; ++j) {
        for (int i = 0; i < nx_; ++i) {
          const core::Vec3 q = airPoint(i, j, k);
          const std::size_t s = airIndex(i, j, k);
          const bool in_box = q.x() >= b.min.x() + r && q.x() <= b.max.x() - r &&
                              q.y() >= b.min.y() + r && q.y() <= b.max.y() - r;
          air_ok_[s] = in_box && ctx.air->stateValid(q);
          clearance_[s] = static_cast<float>(ctx.air->field().distance(q));
        }
      }
    }
    cols_.resize(n_col_);
    const double up = takeoffHeight(ctx);
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        Column& c = cols_[static_cast<std::size_t>(j) * nx_ + i];
        const core::Vec3 xy(x(i), y(j), ctx.ground_height);
        c.surface = ctx.ground->surfaceOf(xy);
        if (c.surface < 0) continue;
        c.ground = {xy.x(), xy.y(), ctx.ground->surfaces().surfaces()[c.surface].height};
        c.landing = classifyPoint(ctx, c.ground).landing;
        c.takeoff = c.ground + core::Vec3(0, 0, up);
        c.takeoff_clearance = ctx.air->field().distance(c.takeoff);
        const long k = std::lround((c.takeoff.z() - z0_) / h_);
        const long kc = std::clamp<long>(k, 0, nz_ - 1);
        if (c.landing && nz_ > 0 && std::abs(z0_ + kc * h_ - c.takeoff.z()) <= p.air_reach * h_) {
          c.anchor = static_cast<int>(kc);
        }
      }
    }
  }

  LatticeOracleResult solve(const core::Vec3& start, const core::Vec3& goal) {
    start_col_ = columnOf(start, "start");
    goal_col_ = columnOf(goal, "goal");
    start_pt_ = start;
    goal_pt_ = goal;
    const std::size_t n = n_air_ + 2 * n_col_ + 2;
    start_state_ = start_col_ >= 0 ? n_air_ + start_col_ : n - 2;
    goal_ground_ = goal_col_ >= 0 ? n_air_ + goal_col_ : n - 1;
    goal_air_ = goal_col_ >= 0 ? n_air_ + n_col_ + goal_col_ : n - 1;
    g_.assign(n, kInf);
    parent_.assign(n, kNone);
    closed_.assign(n, 0);
    LatticeOracleResult out;
    out.states = n - 2;
    g_[start_state_] = 0.0;
    open_.push({heuristic(start_state_), static_cast<std::uint32_t>(start_state_)});
    std::size_t reached = kNone;
    while (!open_.empty()) {
      const auto [f, s] = open_.top();
      open_.pop();
      if (closed_[s]) continue;
      closed_[s] = 1;
      ++out.expansions;
      if (s == goal_ground_ || s == goal_air_) {
        reached = s;
        break;
      }
      expand(s);
    }
    if (reached == kNone) return out;
    out.found = true;
    out.energy_j = g_[reached];
    std::vector<std::size_t> chain;
    for (std::size_t s = reached; s != kNone; s = parent_[s])
      chain.push_back(s);
    std::reverse(chain.begin(), chain.end());
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const std::size_t s = chain[k];
      out.path.push_back({position(s), isAirMode(s)});
      if (k == 0) continue;
      const std::size_t prev = chain[k - 1];
      const double c = g_[s] - g_[prev];
      if (prev >= n_air_ && s >= n_air_ && samePlace(prev, s)) {
        out.transition_j += c;
        ++out.transitions;
      } else if (isAirMode(prev) || s < n_air_) {
        out.air_j += c;
      } else {
        out.ground_j += c;
      }
    }
    return out;
  }

 private:
  double x(int i) const { return (ix0_ + i) * h_; }
  double y(int j) const { return (iy0_ + j) * h_; }
  core::Vec3 airPoint(int i, int j, int k) const { return {x(i), y(j), z0_ + k * h_}; }
  std::size_t airIndex(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
  }
  bool inXY(int i, int j) const { return i >= 0 && j >= 0 && i < nx_ && j < ny_; }

  // Column index of a lattice-exact surface point, -1 when off the lattice; throws when the
  // point is on no drivable surface.
  long columnOf(const core::Vec3& p, const char* what) const {
    if (ctx_.ground->surfaceOf(p) < 0) {
      throw std::invalid_argument(std::string("lattice oracle: ") + what +
                                  " is not on a drivable surface");
    }
    const double fi = p.x() / h_ - ix0_, fj = p.y() / h_ - iy0_;
    const long i = std::lround(fi), j = std::lround(fj);
    if (std::abs(fi - i) > 1e-6 || std::abs(fj - j) > 1e-6 || !inXY(int(i), int(j))) return -1;
    return j * nx_ + i;
  }

  bool isAirMode(std::size_t s) const {
    return s < n_air_ || (s >= n_air_ + n_col_ && s < n_air_ + 2 * n_col_);
  }
  bool samePlace(std::size_t a, std::size_t b) const {
    return a < n_air_ + 2 * n_col_ && b < n_air_ + 2 * n_col_ &&
           (a - n_air_) % n_col_ == (b - n_air_) % n_col_;
  }
  core::Vec3 position(std::size_t s) const {
    if (s < n_air_) {
      const std::size_t i = s % nx_, j = (s / nx_) % ny_, k = s / n_col_;
      return airPoint(int(i), int(j), int(k));
    }
    if (s < n_air_ + 2 * n_col_) return cols_[(s - n_air_) % n_col_].ground;
    return s == n_air_ + 2 * n_col_ ? start_pt_ : goal_pt_;
  }
  double heuristic(std::size_t s) const {
    return p_.use_heuristic ? e_.heuristic(position(s), goal_pt_) : 0.0;
  }

  void relax(std::size_t from, std::size_t to, double cost) {
    if (closed_[to]) return;
    const double ng = g_[from] + cost;
    if (ng < g_[to]) {
      g_[to] = ng;
      parent_[to] = static_cast<std::uint32_t>(from);
      open_.push({ng + heuristic(to), static_cast<std::uint32_t>(to)});
    }
  }

  // AirMotionValidator::motionValid(a, b), answered without tracing when the clearance at a
  // already covers the whole sweep: DistanceField::distance drops by at most |ab| + sqrt(3) res
  // between two points (voxel-centre EDT), so every point segmentClear samples then passes.
  bool airClear(const core::Vec3& a, double clearance_a, const core::Vec3& b) const {
    const double slack = std::sqrt(3.0) * ctx_.air->field().resolution() + 1e-4;
    if (clearance_a >= ctx_.air->radius() + (b - a).norm() + slack) return true;
    return ctx_.air->motionValid(a, b);
  }

  void expandAir(std::size_t s) {
    const int i = int(s % nx_), j = int((s / nx_) % ny_), k = int(s / n_col_);
    const core::Vec3 p = airPoint(i, j, k);
    for (const auto& m : air_moves_) {
      const int a = i + m[0], b = j + m[1], c = k + m[2];
      if (!inXY(a, b) || c < 0 || c >= nz_) continue;
      const std::size_t t = airIndex(a, b, c);
      if (!air_ok_[t] || closed_[t]) continue;
      const core::Vec3 q = airPoint(a, b, c);
      if (airClear(p, clearance_[s], q)) relax(s, t, e_.flyingEdgeCost(p, q));
    }
    // Landing at columns whose take-off anchor is one move away (as flightCost: air point ->
    // take-off point -> vertically down).
    for (const auto& m : lift_moves_) {
      const int a = i - m[0], b = j - m[1];
      if (!inXY(a, b)) continue;
      const std::size_t col = static_cast<std::size_t>(b) * nx_ + a;
      const Column& c = cols_[col];
      if (c.anchor != k - m[2]) continue;
      const std::size_t t = n_air_ + n_col_ + col;
      if (closed_[t] || !airClear(p, clearance_[s], c.takeoff)) continue;
      relax(s, t, e_.flyingEdgeCost(p, c.takeoff) + e_.flyingEdgeCost(c.takeoff, c.ground));
    }
  }

  void expandGround(std::size_t s) {
    const std::size_t col = s - n_air_;
    const Column& c = cols_[col];
    const int i = int(col % nx_), j = int(col / nx_);
    for (const auto& m : ground_moves_) {
      const int a = i + m[0], b = j + m[1];
      if (!inXY(a, b)) continue;
      const std::size_t tc = static_cast<std::size_t>(b) * nx_ + a;
      if (cols_[tc].surface != c.surface || closed_[n_air_ + tc]) continue;
      if (ctx_.ground->motionValid(c.ground, cols_[tc].ground)) {
        relax(s, n_air_ + tc, e_.groundEdgeCost(c.ground, cols_[tc].ground));
      }
    }
    if (c.landing) {
      relax(s, n_air_ + n_col_ + col,
            e_.transitionCost(LocomotionMode::kGround, LocomotionMode::kAir));
    }
    // Into an off-lattice goal by driving.
    if (goal_col_ < 0 && ctx_.ground->motionValid(c.ground, goal_pt_)) {
      const double d = std::hypot(goal_pt_.x() - c.ground.x(), goal_pt_.y() - c.ground.y());
      if (d <= p_.ground_reach * h_ * std::sqrt(2.0)) {
        relax(s, goal_ground_, e_.groundEdgeCost(c.ground, goal_pt_));
      }
    }
  }

  void expandLanded(std::size_t s) {
    const std::size_t col = s - n_air_ - n_col_;
    const Column& c = cols_[col];
    relax(s, n_air_ + col, e_.transitionCost(LocomotionMode::kAir, LocomotionMode::kGround));
    if (c.anchor < 0) return;
    const int i = int(col % nx_), j = int(col / nx_);
    const double climb = e_.flyingEdgeCost(c.ground, c.takeoff);
    for (const auto& m : lift_moves_) {
      const int a = i + m[0], b = j + m[1], k = c.anchor + m[2];
      if (!inXY(a, b) || k < 0 || k >= nz_) continue;
      const std::size_t t = airIndex(a, b, k);
      if (!air_ok_[t] || closed_[t]) continue;
      const core::Vec3 q = airPoint(a, b, k);
      if (airClear(c.takeoff, c.takeoff_clearance, q)) {
        relax(s, t, climb + e_.flyingEdgeCost(c.takeoff, q));
      }
    }
  }

  // Off-lattice start: drive to the columns of the ground stencil around it.
  void expandStart(std::size_t s) {
    const long i0 = std::lround(start_pt_.x() / h_) - ix0_;
    const long j0 = std::lround(start_pt_.y() / h_) - iy0_;
    const int reach = p_.ground_reach;
    for (long b = j0 - reach; b <= j0 + reach; ++b) {
      for (long a = i0 - reach; a <= i0 + reach; ++a) {
        if (!inXY(int(a), int(b))) continue;
        const std::size_t tc = static_cast<std::size_t>(b) * nx_ + a;
        if (cols_[tc].surface < 0 || !ctx_.ground->motionValid(start_pt_, cols_[tc].ground)) {
          continue;
        }
        relax(s, n_air_ + tc, e_.groundEdgeCost(start_pt_, cols_[tc].ground));
      }
    }
  }

  void expand(std::size_t s) {
    if (s < n_air_) {
      expandAir(s);
    } else if (s < n_air_ + n_col_) {
      expandGround(s);
    } else if (s < n_air_ + 2 * n_col_) {
      expandLanded(s);
    } else if (s == start_state_) {
      expandStart(s);
    }
  }

  const MmPrmContext& ctx_;
  const robot::EnergyModel& e_;
  LatticeOracleParams p_;
  double h_;
  std::vector<std::array<int, 3>> air_moves_, ground_moves_, lift_moves_;
  int ix0_ = 0, iy0_ = 0, nx_ = 0, ny_ = 0, nz_ = 0;
  double z0_ = 0.0;
  std::size_t n_col_ = 0, n_air_ = 0;
  std::vector<char> air_ok_;
  std::vector<float> clearance_;
  std::vector<Column> cols_;
  long start_col_ = -1, goal_col_ = -1;
  core::Vec3 start_pt_ = core::Vec3::Zero(), goal_pt_ = core::Vec3::Zero();
  std::size_t start_state_ = 0, goal_ground_ = 0, goal_air_ = 0;
  std::vector<double> g_;
  std::vector<std::uint32_t> parent_;
  std::vector<char> closed_;
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open_;
};

}  // namespace

std::vector<std::array<int, 3>> latticeStencil(int reach, int dims) {
  std::vector<std::array<int, 3>> out;
  const int rz = dims == 3 ? reach : 0;
  for (int dz = -rz; dz <= rz; ++dz) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        if (std::gcd(std::gcd(std::abs(dx), std::abs(dy)), std::abs(dz)) != 1) continue;
        out.push_back({dx, dy, dz});
      }
    }
  }
  return out;
}

LatticeOracleResult solveLatticeOracle(const MmPrmContext& ctx, const MmPrmParams& mm,
                                       const core::Vec3& start, const core::Vec3& goal,
                                       const LatticeOracleParams& params) {
  if (!(params.spacing > 0.0) || params.air_reach < 1 || params.ground_reach < 1) {
    throw std::invalid_argument("lattice oracle: spacing must be > 0 and reaches >= 1");
  }
  Oracle oracle(ctx, mm, params);
  return oracle.solve(start, goal);
}

}  // namespace morphnav::planning
