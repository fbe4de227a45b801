// Randomized property tests: the rotational-sweep visibility graph equals the
// O(n^3) brute-force one, edge for edge, on thousands of scenes: integer grids
// full of collinear corners and diagonal pinches, overlapping and touching
// rectangles, random convex polygons with arbitrary doubles, circles, with
// and without an outer boundary, and with agent radii.
#include <gtest/gtest.h>

#include <random>

#include "navcore/world.h"

namespace {

using namespace navcore;
using Edges = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

Edges edges_of(NavWorld& world, BuildMethod method, double radius = 0.0) {
  RoadmapOptions o;
  o.method = method;
  o.radius = radius;
  std::shared_ptr<const Roadmap> rm;
  EXPECT_TRUE(world.roadmap(o, &rm).is_ok());
  return rm->edge_list();
}

void expect_sweep_equals_naive(NavWorld& world, const std::string& what, double radius = 0.0) {
  const Edges sweep = edges_of(world, BuildMethod::sweep, radius);
  const Edges naive = edges_of(world, BuildMethod::naive, radius);
  ASSERT_EQ(sweep, naive) << what << ": sweep " << sweep.size() << " edges, naive " << naive.size();
  const Edges expansion = edges_of(world, BuildMethod::expansion, radius);
  ASSERT_EQ(expansion, naive) << what << ": expansion " << expansion.size() << " edges, naive "
                              << naive.size();
}

GridMap random_grid(std::mt19937& rng, int w, int h, double density) {
  GridMap g;
  g.width = w;
  g.height = h;
  g.blocked.resize(static_cast<std::size_t>(w * h));
  std::bernoulli_distribution blocked(density);
  for (auto& c : g.blocked) c = blocked(rng) ? 1 : 0;
  return g;
}

TEST(VisibilityProperty, GridScenesSweepEqualsNaive) {
  std::mt19937 rng(12345);
  for (int iter = 0; iter < 1500; ++iter) {
    const int w = 3 + static_cast<int>(rng() % 10), h = 3 + static_cast<int>(rng() % 10);
    const double density = 0.1 + 0.5 * static_cast<double>(rng() % 100) / 100.0;
    NavWorld world;
    ASSERT_TRUE(world.set_grid(random_grid(rng, w, h, density)).is_ok());
    expect_sweep_equals_naive(world, "grid scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(VisibilityProperty, RectangleScenesSweepEqualsNaive) {
  // Integer rectangles that overlap, touch along edges and at corners, nest.
  std::mt19937 rng(777);
  for (int iter = 0; iter < 1500; ++iter) {
    NavWorld world;
    const int count = 1 + static_cast<int>(rng() % 7);
    for (int k = 0; k < count; ++k) {
      const double x = static_cast<double>(rng() % 12), y = static_cast<double>(rng() % 12);
      const double w = 1 + static_cast<double>(rng() % 5), h = 1 + static_cast<double>(rng() % 5);
      ASSERT_TRUE(
          world.add_obstacle(ObstacleDef::make_polygon("r", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}))
              .is_ok());
    }
    if (iter % 2 == 0) {
      ASSERT_TRUE(world.set_boundary({{-1, -1}, {18, -1}, {18, 18}, {-1, 18}}).is_ok());
    }
    expect_sweep_equals_naive(world, "rectangle scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(VisibilityProperty, ConvexPolygonScenesSweepEqualsNaive) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> coord(0.0, 100.0), radius(2.0, 15.0), angle(0.0, 6.283185307179586);
  for (int iter = 0; iter < 600; ++iter) {
    NavWorld world;
    const int count = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k < count; ++k) {
      const double cx = coord(rng), cy = coord(rng), r = radius(rng);
      const int n = 3 + static_cast<int>(rng() % 6);
      std::vector<double> angles(static_cast<std::size_t>(n));
      for (auto& a : angles) a = angle(rng);
      std::sort(angles.begin(), angles.end());
      Ring ring;
      for (double a : angles) ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
      if (validate_ring(ring, "p").is_ok()) {
        ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("p", ring)).is_ok());
      }
    }
    if (iter % 3 == 0) {
      ASSERT_TRUE(
          world.add_obstacle(ObstacleDef::make_circle("c", {coord(rng), coord(rng)}, radius(rng))).is_ok());
    }
    if (iter % 2 == 1) {
      ASSERT_TRUE(world.set_boundary({{-10, -10}, {110, -10}, {110, 110}, {-10, 110}}).is_ok());
    }
    expect_sweep_equals_naive(world, "polygon scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(VisibilityProperty, InflatedScenesSweepEqualsNaive) {
  std::mt19937 rng(99);
  for (int iter = 0; iter < 150; ++iter) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(random_grid(rng, 8, 8, 0.3)).is_ok());
    expect_sweep_equals_naive(world, "inflated grid scene " + std::to_string(iter), 0.25);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
