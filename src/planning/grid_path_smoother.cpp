#include "planning/grid_path_smoother.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace morphnav::planning {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

double segmentCost(const GridAStar& planner, const mapping::Costmap2D& map, const core::Vec2& a,
                   const core::Vec2& b) {
  const double res = map.resolution();
  // Work in cell units.
  const double ax = (a.x() - map.origin().x()) / res, ay = (a.y() - map.origin().y()) / res;
  const double bx = (b.x() - map.origin().x()) / res, by = (b.y() - map.origin().y()) / res;
  int cx = static_cast<int>(std::floor(ax)), cy = static_cast<int>(std::floor(ay));
  const int ex = static_cast<int>(std::floor(bx)), ey = static_cast<int>(std::floor(by));
  const double dx = bx - ax, dy = by - ay;
  const double len_m = std::hypot(dx, dy) * res;
  const int step_x = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  const int step_y = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  const double t_dx = step_x ? std::abs(1.0 / dx) : kInf;
  const double t_dy = step_y ? std::abs(1.0 / dy) : kInf;
  double t_max_x = step_x > 0 ? (cx + 1 - ax) * t_dx : (step_x < 0 ? (ax - cx) * t_dx : kInf);
  double t_max_y = step_y > 0 ? (cy + 1 - ay) * t_dy : (step_y < 0 ? (ay - cy) * t_dy : kInf);

  auto cellMultiplier = [&](int x, int y) -> double {
    if (!map.inBounds(x, y)) return kInf;
    const double c = planner.edgeCost(map.cost(x, y), false, 1.0);  // = multiplier
    return c;
  };
  double total = 0.0;
  double t = 0.0;
  const int max_steps = std::abs(ex - cx) + std::abs(ey - cy) + 2;
  for (int i = 0; i <= max_steps; ++i) {
    const double m = cellMultiplier(cx, cy);
    if (!std::isfinite(m)) return kInf;
    const double t_next = std::min({t_max_x, t_max_y, 1.0});
    total += (t_next - t) * len_m * m;
    t = t_next;
    if (t >= 1.0) break;
    if (std::abs(t_max_x - t_max_y) < 1e-12) {
      // The segment passes exactly through a cell corner: both side cells must be free too.
      if (!std::isfinite(cellMultiplier(cx + step_x, cy)) ||
          !std::isfinite(cellMultiplier(cx, cy + step_y))) {
        return kInf;
      }
      cx += step_x;
      cy += step_y;
      t_max_x += t_dx;
      t_max_y += t_dy;
    } else if (t_max_x < t_max_y) {
      cx += step_x;
      t_max_x += t_dx;
    } else {
      cy += step_y;
      t_max_y += t_dy;
    }
  }
  return total;
}

std::vector<core::Vec2> smoothGridPath(const GridAStar& planner, const mapping::Costmap2D& map,
                                       const GridPlanResult& path, const SmoothingParams& params) {
  const auto& pts = path.points;
  if (pts.size() <= 2) return pts;
  // Prefix sums of the grid path's edge costs, so sub-path costs are O(1).
  std::vector<double> prefix(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const bool diag =
        path.cells[i].x != path.cells[i - 1].x && path.cells[i].y != path.cells[i - 1].y;
    prefix[i] = prefix[i - 1] + planner.edgeCost(map.cost(path.cells[i].x, path.cells[i].y), diag,
                                                 map.resolution());
  }
  std::vector<core::Vec2> out{pts.front()};
  std::size_t i = 0;
  while (i + 1 < pts.size()) {
    std::size_t best = i + 1;
    for (std::size_t j = i + 2; j < pts.size(); ++j) {
      if ((pts[j] - pts[i]).norm() > params.max_shortcut_m) break;
      const double c = segmentCost(planner, map, pts[i], pts[j]);
      if (!std::isfinite(c)) continue;
      if (params.cost_aware && c > prefix[j] - prefix[i] + 1e-9) continue;
      best = j;
    }
    out.push_back(pts[best]);
    i = best;
  }
  if (params.output_spacing_m <= 0.0) return out;
  std::vector<core::Vec2> dense{out.front()};
  for (std::size_t k = 1; k < out.size(); ++k) {
    const core::Vec2 d = out[k] - out[k - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / params.output_spacing_m)));
    for (int s = 1; s <= n; ++s)
      dense.push_back(out[k - 1] + d * (static_cast<double>(s) / n));
  }
  return dense;
}

}  // namespace morphnav::planning
