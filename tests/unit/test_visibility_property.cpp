// Randomized property tests: the rotational-sweep visibility graph equals the
// O(n^3) brute-force one, edge for edge, on thousands of scenes: integer grids
// full of collinear corners and diagonal pinches, overlapping and touching
// rectangles, random convex polygons with arbitrary doubles, circles, with
// and without an outer boundary, and with agent radii.
#include <gtest/gtest.h>

#include <random>

#include "navcore/world.h"
#include "random_scenes.h"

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

TEST(VisibilityProperty, GridScenesSweepEqualsNaive) {
  std::mt19937 rng(12345);
  for (int iter = 0; iter < 1500; ++iter) {
    const int w = 3 + static_cast<int>(rng() % 10), h = 3 + static_cast<int>(rng() % 10);
    const double density = 0.1 + 0.5 * static_cast<double>(rng() % 100) / 100.0;
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(rng, w, h, density)).is_ok());
    expect_sweep_equals_naive(world, "grid scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(VisibilityProperty, RectangleScenesSweepEqualsNaive) {
  // Integer rectangles that overlap, touch along edges and at corners, nest.
  std::mt19937 rng(777);
  for (int iter = 0; iter < 1500; ++iter) {
    NavWorld world;
    ASSERT_TRUE(test::add_random_rectangles(rng, world, iter % 2 == 0));
    expect_sweep_equals_naive(world, "rectangle scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(VisibilityProperty, ConvexPolygonScenesSweepEqualsNaive) {
  std::mt19937 rng(4242);
  for (int iter = 0; iter < 600; ++iter) {
    NavWorld world;
    ASSERT_TRUE(test::add_random_polygons(rng, world, 8, iter % 3 == 0, iter % 2 == 1));
    expect_sweep_equals_naive(world, "polygon scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(VisibilityProperty, InflatedScenesSweepEqualsNaive) {
  std::mt19937 rng(99);
  for (int iter = 0; iter < 150; ++iter) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(rng, 8, 8, 0.3)).is_ok());
    expect_sweep_equals_naive(world, "inflated grid scene " + std::to_string(iter), 0.25);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
