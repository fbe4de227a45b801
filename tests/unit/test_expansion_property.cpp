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

// mark_locations_seeing_box marks a superset of the locations seen from the
// box: for sample points of random boxes (corners, points on its sides,
// lattice and random points inside), every location with a sight line to a
// free sample point (leaving it in a free direction, its open segment
// clear) is marked. It must also leave locations
// out (else the incremental update gains nothing).
void check_box_sight(NavWorld& world, std::mt19937& rng, double lo, double hi, const std::string& what,
                     int* told, int* selective) {
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  const FreeSpace& fs = *rm->impl().space;
  ASSERT_NE(fs.mesh(), nullptr) << what;
  const auto locs = fs.locations();
  std::uniform_real_distribution<double> coord(lo, hi), extent(0.0, 3.0);
  for (int k = 0; k < 6; ++k) {
    // Lattice-aligned boxes (through corners and along walls), degenerate
    // ones (a segment, a point) and random ones.
    Vec2 a{coord(rng), coord(rng)};
    Vec2 b{a.x + extent(rng), a.y + extent(rng)};
    if (k % 3 == 0) a = {std::floor(a.x), std::floor(a.y)}, b = {std::floor(b.x), std::floor(b.y)};
    if (k % 3 == 1) b.x = a.x;
    const IPoint box_lo = to_fixed(a), box_hi = to_fixed(b);
    std::vector<std::uint8_t> marked(locs.size(), 0);
    if (!fs.mesh()->mark_locations_seeing_box(fs, box_lo, box_hi, marked)) continue;
    ++*told;
    // Cut short, the search marks nothing (or finished within the steps).
    std::vector<std::uint8_t> short_marked(locs.size(), 0);
    if (fs.mesh()->mark_locations_seeing_box(fs, box_lo, box_hi, short_marked, 3)) {
      EXPECT_EQ(short_marked, marked) << what;
    } else {
      EXPECT_EQ(std::count(short_marked.begin(), short_marked.end(), 1), 0) << what;
    }
    if (std::count(marked.begin(), marked.end(), 1) < static_cast<std::ptrdiff_t>(locs.size())) ++*selective;
    std::vector<IPoint> samples = {box_lo, box_hi, {box_lo.x, box_hi.y}, {box_hi.x, box_lo.y}};
    std::uniform_real_distribution<double> tx(a.x, b.x), ty(a.y, b.y);
    for (int i = 0; i < 6; ++i) {
      samples.push_back(to_fixed(Vec2{tx(rng), a.y}));
      samples.push_back(to_fixed(Vec2{b.x, ty(rng)}));
      samples.push_back(to_fixed(Vec2{tx(rng), ty(rng)}));
    }
    for (double x = std::ceil(a.x); x <= b.x; x += 1.0) {
      for (double y = std::ceil(a.y); y <= b.y; y += 1.0) samples.push_back(to_fixed(Vec2{x, y}));
    }
    for (const IPoint& q : samples) {
      const PointContext at = fs.classify(q);
      if (at.kind == PointContext::Kind::blocked) continue;
      for (std::uint32_t v = 0; v < locs.size(); ++v) {
        // A sight line: leaving q into free space, crossing no boundary edge.
        if (marked[v] || locs[v].p == q || !fs.direction_free(at, sub(locs[v].p, q)) ||
            !fs.segment_interior_clear(q, locs[v].p))
          continue;
        ADD_FAILURE() << what << ": location " << v << " at (" << to_world(locs[v].p).x << ", "
                      << to_world(locs[v].p).y << ") sees (" << to_world(q).x << ", " << to_world(q).y
                      << ") in the box but is not marked";
        return;
      }
    }
  }
}

TEST(ExpansionProperty, BoxSightMarksEveryLocationSeeingTheBox) {
  std::mt19937 rng(4711);
  int told = 0, selective = 0;
  for (int iter = 0; iter < 150; ++iter) {
    NavWorld world;
    if (iter % 2 == 0) {
      GridMap g;
      g.width = 6 + static_cast<int>(rng() % 12);
      g.height = 6 + static_cast<int>(rng() % 12);
      g.blocked.resize(static_cast<std::size_t>(g.width * g.height));
      const auto density = 10 + rng() % 40;
      for (auto& c : g.blocked) c = (rng() % 100) < density ? 1 : 0;
      ASSERT_TRUE(world.set_grid(g).is_ok());
      check_box_sight(world, rng, 0, std::max(g.width, g.height), "grid scene " + std::to_string(iter), &told,
                      &selective);
    } else {
      std::uniform_real_distribution<double> coord(0.0, 40.0), size(0.5, 5.0);
      for (int k = 0; k < 12; ++k) {
        const double x = std::floor(coord(rng)), y = std::floor(coord(rng));
        const double w = std::floor(size(rng)) + 0.5, h = std::floor(size(rng)) + 0.5;
        ASSERT_TRUE(world
                        .add_obstacle(
                            ObstacleDef::make_polygon("r", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}))
                        .is_ok());
      }
      ASSERT_TRUE(world.set_boundary({{-2, -2}, {46, -2}, {46, 46}, {-2, 46}}).is_ok());
      check_box_sight(world, rng, -1.0, 43.0, "polygon scene " + std::to_string(iter), &told, &selective);
    }
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(told, 500);            // the mesh could tell for most boxes
  EXPECT_GT(selective, told / 8);  // and often left locations out
}

}  // namespace
