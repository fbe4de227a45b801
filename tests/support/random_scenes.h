// random_scenes.h: the random scenes the builder-equality property tests
// share: integer grids (collinear corners, diagonal pinches), overlapping and
// touching integer rectangles, random convex polygons and circles.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include "navcore/world.h"

namespace navcore::test {

inline GridMap random_grid(std::mt19937& rng, int w, int h, double density) {
  GridMap g;
  g.width = w;
  g.height = h;
  g.blocked.resize(static_cast<std::size_t>(w * h));
  std::bernoulli_distribution blocked(density);
  for (auto& c : g.blocked) c = blocked(rng) ? 1 : 0;
  return g;
}

/// 1 to 7 integer rectangles in [0, 17]^2 that overlap, touch along edges and
/// at corners, nest; with an outer boundary when `bounded`.
/// False when the world refused a shape (a test failure).
inline bool add_random_rectangles(std::mt19937& rng, NavWorld& world, bool bounded) {
  bool ok = true;
  const int count = 1 + static_cast<int>(rng() % 7);
  for (int k = 0; k < count; ++k) {
    const double x = static_cast<double>(rng() % 12), y = static_cast<double>(rng() % 12);
    const double w = 1 + static_cast<double>(rng() % 5), h = 1 + static_cast<double>(rng() % 5);
    ok = world.add_obstacle(ObstacleDef::make_polygon("r", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}))
             .is_ok() &&
         ok;
  }
  if (bounded) ok = world.set_boundary({{-1, -1}, {18, -1}, {18, 18}, {-1, 18}}).is_ok() && ok;
  return ok;
}

/// Up to `max_polygons` random convex polygons (arbitrary doubles) in
/// [0, 100]^2, a circle when `circle`, an outer boundary when `bounded`.
/// False when the world refused a shape (a test failure).
inline bool add_random_polygons(std::mt19937& rng, NavWorld& world, int max_polygons, bool circle,
                                bool bounded) {
  bool ok = true;
  std::uniform_real_distribution<double> coord(0.0, 100.0), radius(2.0, 15.0), angle(0.0, 6.283185307179586);
  const int count = 1 + static_cast<int>(rng() % static_cast<unsigned>(max_polygons));
  for (int k = 0; k < count; ++k) {
    const double cx = coord(rng), cy = coord(rng), r = radius(rng);
    const int n = 3 + static_cast<int>(rng() % 6);
    std::vector<double> angles(static_cast<std::size_t>(n));
    for (auto& a : angles) a = angle(rng);
    std::sort(angles.begin(), angles.end());
    Ring ring;
    for (double a : angles) ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
    if (validate_ring(ring, "p").is_ok())
      ok = world.add_obstacle(ObstacleDef::make_polygon("p", ring)).is_ok() && ok;
  }
  if (circle)
    ok = world.add_obstacle(ObstacleDef::make_circle("c", {coord(rng), coord(rng)}, radius(rng))).is_ok() &&
         ok;
  if (bounded) ok = world.set_boundary({{-10, -10}, {110, -10}, {110, 110}, {-10, 110}}).is_ok() && ok;
  return ok;
}

}  // namespace navcore::test
