// test_funnel.cpp: the funnel (VisibilityMesh::taut_path, funnel.cpp) against
// exact answers. A shortest path is taut, so pulling it changes nothing; a
// spanner path pulled taut is valid, no longer than it was and no shorter
// than the optimum; and on lattice maps it pulls every path.
#include <gtest/gtest.h>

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
      PathQuery query;
      query.start = {static_cast<double>(rng() % 25), static_cast<double>(rng() % 25)};
      query.goal = {static_cast<double>(rng() % 25), static_cast<double>(rng() % 25)};
      const PathResult best = world.find_path(query, exact);
      if (best.status != StatusCode::ok || best.path.size() < 3) continue;
      ++bent;
      const std::string where = "seed " + std::to_string(seed) + " query " + std::to_string(q);
      const auto shortest = fixed_points(best.path);
      if (fs.mesh()->taut_path(fs, shortest, scratch, taut)) {
        ++pulled_shortest;
        EXPECT_NEAR(length_of(taut), best.length, 1e-9 * (1 + best.length)) << where;
      }
      const PathResult raw = world.find_path(query, theta);
      ASSERT_EQ(raw.status, StatusCode::ok) << where;
      const auto spanner = fixed_points(raw.path);
      if (spanner.size() >= 3 && fs.mesh()->taut_path(fs, spanner, scratch, taut)) {
        bool valid = true;
        for (std::size_t k = 0; valid && k + 1 < taut.size(); ++k) {
          valid = fs.segment_valid(taut[k], taut[k + 1]) &&
                  (k == 0 || detail::bend_valid(fs, taut[k - 1], taut[k], taut[k + 1]));
        }
        if (!valid) continue;  // the search then falls back to shortcutting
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

}  // namespace
}  // namespace navcore
