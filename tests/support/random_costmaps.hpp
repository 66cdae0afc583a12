#pragma once
// Seeded random costmaps for planner tests and benchmarks: cluttered rectangles and mazes,
// inflated with costmap_2d-style costs (254 obstacle, 253 inscribed, exponential decay).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "mapping/costmap_2d.hpp"

namespace morphnav::testutil {

/// Brute-force inflation (reference semantics, O(cells * window)): fine for tests.
inline void inflateBruteForce(mapping::Costmap2D& map, double inscribed_m, double inflation_m,
                              double decay) {
  const int n = static_cast<int>(std::ceil(inflation_m / map.resolution()));
  std::vector<std::uint8_t> out(map.data(), map.data() + map.cellCount());
  for (int y = 0; y < map.sizeY(); ++y) {
    for (int x = 0; x < map.sizeX(); ++x) {
      if (map.cost(x, y) != mapping::kLethalObstacle) continue;
      for (int dy = -n; dy <= n; ++dy) {
        for (int dx = -n; dx <= n; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (!map.inBounds(qx, qy)) continue;
          const double d = std::hypot(dx, dy) * map.resolution();
          if (d > inflation_m) continue;
          std::uint8_t c = 0;
          if (d == 0.0) {
            c = mapping::kLethalObstacle;
          } else if (d <= inscribed_m) {
            c = mapping::kInscribedInflatedObstacle;
          } else {
            c = static_cast<std::uint8_t>(252.0 * std::exp(-decay * (d - inscribed_m)));
          }
          std::uint8_t& o = out[map.index(qx, qy)];
          o = std::max(o, c);
        }
      }
    }
  }
  std::copy(out.begin(), out.end(), map.data());
}

/// Random axis-aligned rectangles covering about `fill` of the map.
inline mapping::Costmap2D clutterCostmap(int nx, int ny, double fill, std::uint32_t seed,
                                         double resolution = 0.05) {
  mapping::Costmap2D map(nx, ny, resolution, {0.0, 0.0});
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(0, nx - 1), uy(0, ny - 1), us(1, std::max(2, nx / 12));
  const long target = static_cast<long>(fill * nx * ny);
  long filled = 0;
  while (filled < target) {
    const int x0 = ux(rng), y0 = uy(rng), w = us(rng), h = us(rng);
    for (int y = y0; y < std::min(ny, y0 + h); ++y) {
      for (int x = x0; x < std::min(nx, x0 + w); ++x) {
        if (map.cost(x, y) != mapping::kLethalObstacle) ++filled;
        map.setCost(x, y, mapping::kLethalObstacle);
      }
    }
  }
  inflateBruteForce(map, 2.0 * resolution, 8.0 * resolution, 3.0 / (8.0 * resolution));
  return map;
}

/// A perfect maze (recursive backtracker) with corridors `corridor` cells wide and 1-cell walls.
inline mapping::Costmap2D mazeCostmap(int cells_x, int cells_y, int corridor, std::uint32_t seed,
                                      double resolution = 0.05) {
  const int pitch = corridor + 1;
  const int nx = cells_x * pitch + 1, ny = cells_y * pitch + 1;
  mapping::Costmap2D map(nx, ny, resolution, {0.0, 0.0}, mapping::kLethalObstacle);
  std::mt19937 rng(seed);
  std::vector<char> seen(static_cast<std::size_t>(cells_x * cells_y), 0);
  auto carve = [&](int cx, int cy) {
    for (int y = 0; y < corridor; ++y)
      for (int x = 0; x < corridor; ++x)
        map.setCost(cx * pitch + 1 + x, cy * pitch + 1 + y, 0);
  };
  std::vector<std::pair<int, int>> stack{{0, 0}};
  seen[0] = 1;
  carve(0, 0);
  while (!stack.empty()) {
    auto [cx, cy] = stack.back();
    int dirs[4] = {0, 1, 2, 3};
    std::shuffle(dirs, dirs + 4, rng);
    bool moved = false;
    for (int d : dirs) {
      const int nx2 = cx + (d == 0) - (d == 1), ny2 = cy + (d == 2) - (d == 3);
      if (nx2 < 0 || ny2 < 0 || nx2 >= cells_x || ny2 >= cells_y) continue;
      if (seen[static_cast<std::size_t>(ny2 * cells_x + nx2)]) continue;
      seen[static_cast<std::size_t>(ny2 * cells_x + nx2)] = 1;
      carve(nx2, ny2);
      // Knock down the wall between the two cells.
      for (int k = 0; k < corridor; ++k) {
        if (nx2 != cx) {
          map.setCost(std::max(cx, nx2) * pitch, cy * pitch + 1 + k, 0);
        } else {
          map.setCost(cx * pitch + 1 + k, std::max(cy, ny2) * pitch, 0);
        }
      }
      stack.emplace_back(nx2, ny2);
      moved = true;
      break;
    }
    if (!moved) stack.pop_back();
  }
  // Light inflation so costs vary along corridors without closing them.
  inflateBruteForce(map, 0.0, 2.0 * resolution, 1.0 / resolution);
  return map;
}

}  // namespace morphnav::testutil
