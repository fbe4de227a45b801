// Triangular-expansion visibility (expansion.h) against the rotational sweep:
// for random query points (lattice points, cell centres, points on edges and
// corners, points outside the hull) the sets of nodes each method sees from
// them, leaving in a free direction, are equal.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "expansion.h"
#include "navcore/world.h"
#include "roadmap_impl.h"
#include "visibility.h"

namespace {

using namespace navcore;
using namespace navcore::detail;

std::vector<std::uint32_t> filtered(const FreeSpace& fs, IPoint q, std::vector<std::uint32_t> v) {
  const PointContext ctx = fs.classify(q);
  std::vector<std::uint32_t> out;
  for (std::uint32_t w : v) {
    if (fs.direction_free(ctx, sub(fs.locations()[w].p, q))) out.push_back(w);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void compare_at(const FreeSpace& fs, IPoint q, const std::string& what) {
  if (fs.classify(q).kind == PointContext::Kind::blocked) return;
  ASSERT_NE(fs.mesh(), nullptr) << what;
  SweepScratch sweep;
  VisibilityMesh::Scratch scratch;
  std::vector<std::uint32_t> a, b;
  sweep_visible_nodes(fs, q, sweep, a);
  fs.mesh()->visible_nodes(fs, q, scratch, b);
  ASSERT_EQ(filtered(fs, q, a), filtered(fs, q, b))
      << what << " at (" << to_world(q).x << ", " << to_world(q).y << ")";
}

void check_world(NavWorld& world, std::mt19937& rng, double lo, double hi, bool lattice,
                 const std::string& what) {
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  const FreeSpace& fs = *rm->impl().space;
  std::uniform_real_distribution<double> coord(lo, hi);
  std::uniform_int_distribution<int> cell(static_cast<int>(lo), static_cast<int>(hi));
  for (int k = 0; k < 12; ++k) {
    const Vec2 p = lattice ? Vec2{static_cast<double>(cell(rng)), static_cast<double>(cell(rng))}
                           : Vec2{coord(rng), coord(rng)};
    compare_at(fs, to_fixed(p), what);
    if (::testing::Test::HasFatalFailure()) return;
  }
  // Every location itself (corners, pinches, reflex corners).
  for (const auto& l : fs.locations()) {
    compare_at(fs, l.p, what + " (location)");
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(ExpansionProperty, GridScenesMatchTheSweep) {
  std::mt19937 rng(555);
  for (int iter = 0; iter < 600; ++iter) {
    GridMap g;
    g.width = 4 + static_cast<int>(rng() % 9);
    g.height = 4 + static_cast<int>(rng() % 9);
    g.blocked.resize(static_cast<std::size_t>(g.width * g.height));
    const auto density = 10 + rng() % 50;
    for (auto& c : g.blocked) c = (rng() % 100) < density ? 1 : 0;
    NavWorld world;
    ASSERT_TRUE(world.set_grid(g).is_ok());
    check_world(world, rng, 0, std::max(g.width, g.height), iter % 2 == 0,
                "grid scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(ExpansionProperty, PolygonScenesMatchTheSweep) {
  std::mt19937 rng(8080);
  std::uniform_real_distribution<double> coord(0.0, 60.0), size(1.0, 9.0);
  for (int iter = 0; iter < 600; ++iter) {
    NavWorld world;
    const int count = 1 + static_cast<int>(rng() % 7);
    for (int k = 0; k < count; ++k) {
      const double x = std::floor(coord(rng)), y = std::floor(coord(rng));
      if (k % 2 == 0) {
        const double w = std::floor(size(rng)), h = std::floor(size(rng));
        ASSERT_TRUE(world
                        .add_obstacle(
                            ObstacleDef::make_polygon("r", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}))
                        .is_ok());
      } else {
        ASSERT_TRUE(world
                        .add_obstacle(ObstacleDef::make_polygon(
                            "t", {{x, y}, {x + size(rng), y + 1.5}, {x + 2, y + size(rng)}}))
                        .is_ok());
      }
    }
    if (iter % 2 == 0) {
      ASSERT_TRUE(world.set_boundary({{-5, -5}, {75, -5}, {75, 75}, {-5, 75}}).is_ok());
    }
    // Unbounded scenes also get query points outside every obstacle's hull.
    check_world(world, rng, -20.0, 80.0, iter % 3 == 0, "polygon scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

}  // namespace
