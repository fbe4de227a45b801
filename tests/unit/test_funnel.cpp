// test_funnel.cpp: the funnel (VisibilityMesh::taut_path, funnel.cpp) against
// exact answers. A shortest path is taut, so pulling it changes nothing; a
// spanner path pulled taut is valid, no longer than it was and no shorter
// than the optimum; and it pulls every path of these lattice maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

#include "expansion.h"
#include "free_space.h"
#include "navcore/navcore.h"
#include "random_grid.h"
#include "roadmap_impl.h"
#include "search.h"

namespace navcore {
namespace {

std::vector<detail::IPoint> fixed_points(const std::vector<Vec2>& path) {
  std::vector<detail::IPoint> out;
  for (const Vec2& p : path) out.push_back(detail::to_fixed(p));
  return out;
}

double length_of(const std::vector<detail::IPoint>& p) {
  double length = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) length += detail::world_distance(p[k - 1], p[k]);
  return length;
}

RoadmapOptions theta_options(int cones) {
  RoadmapOptions options;
  options.graph.kind = GraphKind::theta;
  options.graph.cones = cones;
  return options;
}

// Start and goal on grid points of [0, span)^2 (the lattice convention).
PathQuery lattice_query(std::mt19937& rng, unsigned span) {
  PathQuery query;
  query.start = {static_cast<double>(rng() % span), static_cast<double>(rng() % span)};
  query.goal = {static_cast<double>(rng() % span), static_cast<double>(rng() % span)};
  return query;
}

TEST(Funnel, ShortestPathsStayAndSpannerPathsTighten) {
  std::mt19937 rng(17);
  int pulled_shortest = 0, pulled_spanner = 0, bent = 0;
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    NavWorld world(WorldDef{.landmarks = 0});
    ASSERT_TRUE(world.set_grid(test::random_grid(seed, 24, 30)));
    RoadmapOptions exact, theta;
    theta.graph.kind = GraphKind::theta;
    theta.graph.cones = 8;
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(exact, &rm));
    const detail::FreeSpace& fs = *rm->impl().space;
    ASSERT_NE(fs.mesh(), nullptr);
    detail::VisibilityMesh::FunnelScratch scratch;
    std::vector<detail::IPoint> taut;
    for (int q = 0; q < 30; ++q) {
      PathQuery query = lattice_query(rng, 25);
      const PathResult best = world.find_path(query, exact);
      if (best.status != StatusCode::ok || best.path.size() < 3) continue;
      ++bent;
      const std::string where = "seed " + std::to_string(seed) + " query " + std::to_string(q);
      const auto shortest = fixed_points(best.path);
      if (fs.mesh()->taut_path(fs, shortest, scratch, taut)) {
        ++pulled_shortest;
        EXPECT_NEAR(length_of(taut), best.length, 1e-9 * (1 + best.length)) << where;
      } else {
        ADD_FAILURE() << "the funnel refused the shortest path, " << where;
      }
      const PathResult raw = world.find_path(query, theta);
      ASSERT_EQ(raw.status, StatusCode::ok) << where;
      const auto spanner = fixed_points(raw.path);
      const bool spanner_pulled = spanner.size() >= 3 && fs.mesh()->taut_path(fs, spanner, scratch, taut);
      if (spanner.size() >= 3 && !spanner_pulled)
        ADD_FAILURE() << "the funnel refused the spanner path, " << where;
      if (spanner_pulled) {
        bool valid = true;
        for (std::size_t k = 0; valid && k + 1 < taut.size(); ++k) {
          valid = fs.segment_valid(taut[k], taut[k + 1]) &&
                  (k == 0 || detail::bend_valid(fs, taut[k - 1], taut[k], taut[k + 1]));
        }
        EXPECT_TRUE(valid) << "the funnel's path is not valid, " << where;
        if (!valid) continue;  // (the search would fall back to shortcutting)
        ++pulled_spanner;
        EXPECT_EQ(taut.front(), spanner.front()) << where;
        EXPECT_EQ(taut.back(), spanner.back()) << where;
        EXPECT_LE(length_of(taut), raw.length * (1 + 1e-12)) << where;
        EXPECT_GE(length_of(taut), best.length * (1 - 1e-12)) << where;
      }
      // What a query returns when smoothing: valid, between the optimum and the raw path.
      query.smooth = true;
      const PathResult smooth = world.find_path(query, theta);
      ASSERT_EQ(smooth.status, StatusCode::ok) << where;
      EXPECT_LE(smooth.length, raw.length * (1 + 1e-12)) << where;
      EXPECT_GE(smooth.length, best.length * (1 - 1e-12)) << where;
    }
  }
  // Every path is pulled: lattice ends often lie on a triangle edge, with the
  // first piece along that edge or the goal inside the last edge walked
  // (a fifth of these paths until the funnel handled both).
  EXPECT_GT(bent, 300);
  EXPECT_EQ(pulled_shortest, bent);
  EXPECT_EQ(pulled_spanner, bent);
}

// After the funnel, smoothing's shortcuts pass islands: on grids of
// scattered blocked cells a coarse spanner's path pulled taut sometimes goes
// round a small obstacle on the side a straight shortcut avoids. Smoothed
// paths then end shorter than the funnel's (22 of 692 here; the island test
// of smooth_path must let those shortcuts through).
TEST(Funnel, ShortcutsPassIslands) {
  std::mt19937 rng(5);
  int compared = 0, past_islands = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    NavWorld world(WorldDef{.landmarks = 0});
    ASSERT_TRUE(world.set_grid(test::random_grid(seed, 40, 12)));
    const RoadmapOptions theta = theta_options(4);
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(theta, &rm));
    const detail::FreeSpace& fs = *rm->impl().space;
    detail::VisibilityMesh::FunnelScratch scratch;
    std::vector<detail::IPoint> taut;
    for (int q = 0; q < 40; ++q) {
      PathQuery query = lattice_query(rng, 41);
      const PathResult raw = world.find_path(query, theta);
      if (raw.status != StatusCode::ok || raw.path.size() < 3) continue;
      if (!fs.mesh()->taut_path(fs, fixed_points(raw.path), scratch, taut)) continue;
      query.smooth = true;
      const PathResult smooth = world.find_path(query, theta);
      ASSERT_EQ(smooth.status, StatusCode::ok);
      ++compared;
      if (smooth.length < length_of(taut) * (1 - 1e-9)) ++past_islands;
    }
  }
  EXPECT_GT(compared, 400);
  EXPECT_GT(past_islands, 10);
}

// A spanner's path can go round an island on the side that is shorter in
// the graph but longer once pulled taut; no pull or shortcut crosses to the
// other side. Smoothing's other-side step walks such an island's other side
// and pulls that taut. On these maps (many one-cell islands, corners where
// cells touch diagonally, which the step leaves alone) with Θ_8, 236 of 795
// smoothed paths stay longer than the optimum without it and 166 with it.
// Every smoothed path stays valid and no shorter than the optimum.
TEST(Funnel, SmoothingFindsTheOtherSideOfAnIsland) {
  std::mt19937 rng(9);
  int compared = 0, longer = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    NavWorld world(WorldDef{.landmarks = 0});
    ASSERT_TRUE(world.set_grid(test::random_grid(seed, 40, 12)));
    const RoadmapOptions theta = theta_options(8);
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(theta, &rm));
    for (int q = 0; q < 40; ++q) {
      PathQuery query = lattice_query(rng, 41);
      const PathResult exact = world.find_path(query, RoadmapOptions{});
      query.smooth = true;
      const PathResult smooth = world.find_path(query, theta);
      ASSERT_EQ(smooth.status, exact.status) << "seed " << seed << " query " << q;
      if (exact.status != StatusCode::ok) continue;
      ++compared;
      ASSERT_TRUE(rm->path_valid(smooth.path)) << "seed " << seed << " query " << q;
      ASSERT_GE(smooth.length, exact.length * (1 - 1e-9)) << "seed " << seed << " query " << q;
      if (smooth.length > exact.length * (1 + 1e-9)) ++longer;
    }
  }
  EXPECT_GT(compared, 700);
  EXPECT_LE(longer, 190);
}

// The other-side step's bound wraps hull(ring + A + B) (append_convex_hull).
// Held to what defines the strictly convex hull, on small lattice sets full of
// repeats and collinear points: every hull point is an input point, every
// turn is strictly left (counter-clockwise, none in line), and every input
// point is inside or on it.
TEST(Funnel, ConvexHullIsTheStrictlyConvexHull) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<detail::IPoint> points;
    const int n = 1 + static_cast<int>(rng() % 12);
    const int span = 1 + static_cast<int>(rng() % 5);
    for (int k = 0; k < n; ++k)
      points.push_back({static_cast<detail::i64>(rng() % span), static_cast<detail::i64>(rng() % span)});
    const std::vector<detail::IPoint> input = points;
    std::vector<detail::IPoint> hull{{99, 99}};  // appended after what is there
    detail::append_convex_hull(points, hull);
    ASSERT_EQ(hull.front(), (detail::IPoint{99, 99}));
    hull.erase(hull.begin());
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_FALSE(hull.empty()) << what;
    for (const auto& p : hull) ASSERT_NE(std::find(input.begin(), input.end(), p), input.end()) << what;
    std::vector<detail::IPoint> distinct = input;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    bool in_line = true;
    for (const auto& p : distinct)
      in_line = in_line && detail::orient(distinct.front(), distinct.back(), p) == 0;
    if (in_line) {  // one point, or the two ends of the line
      ASSERT_EQ(hull.size(), std::min<std::size_t>(distinct.size(), 2)) << what;
      if (hull.size() == 2) {
        ASSERT_EQ(hull[0], distinct.front()) << what;
        ASSERT_EQ(hull[1], distinct.back()) << what;
      }
      continue;
    }
    const std::size_t h = hull.size();
    ASSERT_GE(h, 3u) << what;
    for (std::size_t i = 0; i < h; ++i) {
      ASSERT_GT(detail::orient(hull[i], hull[(i + 1) % h], hull[(i + 2) % h]), 0) << what;
      for (const auto& p : input) ASSERT_GE(detail::orient(hull[i], hull[(i + 1) % h], p), 0) << what;
    }
  }
}

// The other-side bound (chain_round_hull, linear, inserting the two points
// into the ring's hull) against its brute-force twin: the chain of
// append_convex_hull(hull + a + b). Wherever the twin finds both points on
// that hull, the fast one does too, with the same length either way round.
TEST(Funnel, ChainRoundHullEqualsTheHullOfAll) {
  std::mt19937 rng(11);
  int compared = 0;
  std::vector<detail::IPoint> poly, scratch;
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<detail::IPoint> points;
    const int n = 3 + static_cast<int>(rng() % 10);
    const auto coordinate = [&] { return static_cast<detail::i64>(rng() % 9) - 4; };
    for (int k = 0; k < n; ++k) points.push_back({coordinate(), coordinate()});
    std::vector<detail::IPoint> hull;
    detail::append_convex_hull(points, hull);
    if (hull.size() < 3) continue;
    const detail::IPoint a{coordinate() * 2, coordinate() * 2}, b{coordinate() * 2, coordinate() * 2};
    if (a == b) continue;
    std::vector<detail::IPoint> all = hull, twin;
    all.push_back(a);
    all.push_back(b);
    detail::append_convex_hull(all, twin);
    const auto ia = std::find(twin.begin(), twin.end(), a), ib = std::find(twin.begin(), twin.end(), b);
    for (bool clockwise : {false, true}) {
      double fast = 0.0;
      const bool found = detail::chain_round_hull(hull, a, b, clockwise, &fast, poly, scratch);
      if (ia == twin.end() || ib == twin.end()) continue;  // (the fast one may still go on where in line)
      const std::string what = "trial " + std::to_string(trial) + (clockwise ? " clockwise" : "");
      ASSERT_TRUE(found) << what;
      const std::size_t h = twin.size();
      double slow = 0.0;
      for (std::size_t i = static_cast<std::size_t>(ia - twin.begin()); twin[i] != b;) {
        const std::size_t next = clockwise ? (i + h - 1) % h : (i + 1) % h;
        slow += detail::world_distance(twin[i], twin[next]);
        i = next;
      }
      EXPECT_NEAR(fast, slow, 1e-12 * (1 + slow)) << what;
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
}

// Smoothing's island test reads the boxes of the rings through a path
// corner: each must be the bounding box of a ring through that corner.
TEST(Funnel, RingBoxesAtALocationAreItsRings) {
  std::size_t checked = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    NavWorld world(WorldDef{.landmarks = 0});
    ASSERT_TRUE(world.set_grid(test::random_grid(seed, 24, 30)));
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(RoadmapOptions{}, &rm));
    const detail::FreeSpace& fs = *rm->impl().space;
    std::vector<detail::PointBox> ring_box;
    const auto rings = fs.rings();
    for (const auto& ring : rings) {
      detail::PointBox b{ring.front(), ring.front()};
      for (const auto& p : ring) {
        b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y)};
        b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y)};
      }
      ring_box.push_back(b);
    }
    const auto locs = fs.locations();
    for (std::uint32_t loc = 0; loc < locs.size(); ++loc) {
      std::array<detail::PointBox, 2> out{};
      const std::size_t n = fs.ring_boxes_at(loc, out);
      ASSERT_EQ(n, fs.incident_edges(loc).size()) << "seed " << seed << " location " << loc;
      for (std::size_t k = 0; k < std::min<std::size_t>(n, 2); ++k) {
        bool found = false;
        for (std::size_t r = 0; r < rings.size() && !found; ++r) {
          const detail::PointBox& b = ring_box[r];
          found = b.lo == out[k].lo && b.hi == out[k].hi &&
                  std::find(rings[r].begin(), rings[r].end(), locs[loc].p) != rings[r].end();
        }
        EXPECT_TRUE(found) << "seed " << seed << " location " << loc << " edge " << k;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000u);
}

}  // namespace
}  // namespace navcore
