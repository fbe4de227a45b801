// test_funnel.cpp: the funnel (VisibilityMesh::taut_path, funnel.cpp) against
// exact answers. A shortest path is taut, so pulling it changes nothing; a
// spanner path pulled taut is valid, no longer than it was and no shorter
// than the optimum; and it pulls every path of these lattice maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

#include "expansion.h"
#include "navcore/navcore.h"
#include "random_grid.h"
#include "roadmap_impl.h"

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
    RoadmapOptions theta;
    theta.graph.kind = GraphKind::theta;
    theta.graph.cones = 4;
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
