// test_point_location.cpp: classify() reads blocked / free off the mesh's
// triangle when the free space has one; it must agree with ray-crossing
// parity everywhere (lattice points, points on triangle edges, random points,
// grid maps and polygon scenes, bounded and not), and the triangle it names
// (PointContext::mesh_triangle, where a join's point location starts) holds
// the point.
#include <gtest/gtest.h>

#include <random>

#include "expansion.h"
#include "free_space.h"
#include "navcore/navcore.h"
#include "random_grid.h"
#include "roadmap_impl.h"

namespace navcore {
namespace {

void expect_mesh_agrees_with_parity(const detail::FreeSpace& fs, std::mt19937& rng, double extent,
                                    const std::string& where) {
  ASSERT_NE(fs.mesh(), nullptr) << where;
  std::uniform_real_distribution<double> any(-1.0, extent + 1.0);
  std::uniform_int_distribution<int> lattice(-1, static_cast<int>(extent) + 1);
  int inside = 0, located = 0;
  for (int i = 0; i < 3000; ++i) {
    Vec2 p;
    switch (i % 3) {
      case 0:
        p = {any(rng), any(rng)};
        break;
      case 1:
        p = {static_cast<double>(lattice(rng)), static_cast<double>(lattice(rng))};
        break;
      default:  // halves: on the lattice's cell edges and diagonals of unit cells
        p = {0.5 * lattice(rng) + 0.5 * lattice(rng), static_cast<double>(lattice(rng)) * 0.5};
    }
    const detail::IPoint q = detail::to_fixed(p);
    const detail::PointContext c = fs.classify(q);
    if (c.kind != detail::PointContext::Kind::free && c.kind != detail::PointContext::Kind::blocked) continue;
    ++inside;
    const bool blocked = fs.point_blocked_by_parity(q);
    EXPECT_EQ(c.kind == detail::PointContext::Kind::blocked, blocked)
        << where << " at (" << p.x << ", " << p.y << ")";
    // The triangle classify names (where a later point location starts,
    // the query joins') holds the point.
    if (c.mesh_triangle != kNoIndex) {
      ++located;
      EXPECT_TRUE(fs.mesh()->triangle_holds(fs, c.mesh_triangle, q))
          << where << ": triangle " << c.mesh_triangle << " at (" << p.x << ", " << p.y << ")";
    }
  }
  EXPECT_GT(inside, 1000) << where;
  // (Points outside the mesh's hull, in scenes without an outer boundary,
  // get no triangle; the others must have been checked above.)
  EXPECT_GT(located, 200) << where;
}

TEST(PointLocation, MeshAnswerEqualsParityOnGrids) {
  std::mt19937 rng(3);
  for (std::uint32_t seed = 1; seed <= 15; ++seed) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(seed, 20, 20 + 3 * seed)));
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm));
    expect_mesh_agrees_with_parity(*rm->impl().space, rng, 20.0, "grid seed " + std::to_string(seed));
  }
}

TEST(PointLocation, MeshAnswerEqualsParityOnPolygonScenes) {
  std::mt19937 rng(4);
  for (int scene = 0; scene < 12; ++scene) {
    NavWorld world;
    const bool bounded = scene % 2 == 0;
    if (bounded) world.set_boundary({{0, 0}, {30, 0}, {30, 30}, {0, 30}});
    for (int i = 0; i < 12; ++i) {
      const double x = static_cast<double>(rng() % 26), y = static_cast<double>(rng() % 26);
      const double w = 1.0 + static_cast<double>(rng() % 5), h = 0.5 + static_cast<double>(rng() % 5);
      if (rng() % 3 == 0) {
        world.add_obstacle(ObstacleDef::make_polygon("tri", {{x, y}, {x + w, y + 0.5}, {x + 0.3, y + h}}));
      } else {
        world.add_obstacle(
            ObstacleDef::make_polygon("box", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}));
      }
    }
    for (double radius : {0.0, 0.3}) {
      RoadmapOptions options;
      options.radius = radius;
      std::shared_ptr<const Roadmap> rm;
      ASSERT_TRUE(world.roadmap(options, &rm));
      expect_mesh_agrees_with_parity(*rm->impl().space, rng, 30.0,
                                     "scene " + std::to_string(scene) + " radius " + std::to_string(radius));
    }
  }
}

}  // namespace
}  // namespace navcore
