// Constrained Θ / Yao roadmaps: the best-first expansion builder, the
// sweep-based one and the brute-force one choose the same node in every cone
// of every node, on thousands of random scenes; on bare point sets the cone
// choice is the textbook Θ- / Yao-graph's (cone_neighbors, held equal to
// CGAL's); and every spanner path is valid and within the stretch bound of
// the exact shortest path, smoothed or not.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cone_roadmap.h"
#include "navcore/cone_spanner.h"
#include "navcore/world.h"
#include "random_scenes.h"
#include "roadmap_impl.h"

namespace {

using namespace navcore;

std::shared_ptr<const Roadmap> roadmap_of(NavWorld& world, GraphSpec graph, BuildMethod method,
                                          double radius = 0.0) {
  RoadmapOptions o;
  o.graph = graph;
  o.method = method;
  o.radius = radius;
  std::shared_ptr<const Roadmap> rm;
  const Status st = world.roadmap(o, &rm);
  EXPECT_TRUE(st.is_ok()) << st.message;
  return rm;
}

void expect_builders_agree(NavWorld& world, GraphSpec graph, const std::string& what, double radius = 0.0) {
  const auto naive = roadmap_of(world, graph, BuildMethod::naive, radius);
  const auto sweep = roadmap_of(world, graph, BuildMethod::sweep, radius);
  const auto expansion = roadmap_of(world, graph, BuildMethod::expansion, radius);
  ASSERT_TRUE(naive && sweep && expansion) << what;
  const auto& want = naive->impl().cone_choice;
  ASSERT_EQ(want.size(), naive->node_count() * static_cast<std::size_t>(graph.cones)) << what;
  ASSERT_EQ(sweep->impl().cone_choice, want) << what << " (" << to_string(graph) << "): sweep";
  ASSERT_EQ(expansion->impl().cone_choice, want) << what << " (" << to_string(graph) << "): expansion";
  ASSERT_EQ(expansion->edge_list(), naive->edge_list()) << what;
}

GraphSpec random_spec(std::mt19937& rng) {
  static constexpr int kCones[] = {3, 4, 5, 6, 7, 8, 9, 12, 13, 16, 24};
  const int m = kCones[rng() % std::size(kCones)];
  return {rng() % 2 ? GraphKind::theta : GraphKind::yao, m};
}

// Grids: collinear corners everywhere, diagonal pinches, many exact ties on
// 45° cone boundaries (M = 4, 8, 16, 24).
TEST(ConeRoadmapProperty, GridScenesBuildersAgree) {
  std::mt19937 rng(2024);
  for (int iter = 0; iter < 500; ++iter) {
    const int w = 3 + static_cast<int>(rng() % 10), h = 3 + static_cast<int>(rng() % 10);
    NavWorld world;
    ASSERT_TRUE(
        world.set_grid(test::random_grid(rng, w, h, 0.15 + 0.4 * static_cast<double>(rng() % 100) / 100.0))
            .is_ok());
    expect_builders_agree(world, random_spec(rng), "grid scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(ConeRoadmapProperty, RectangleScenesBuildersAgree) {
  std::mt19937 rng(31337);
  for (int iter = 0; iter < 500; ++iter) {
    NavWorld world;
    ASSERT_TRUE(test::add_random_rectangles(rng, world, iter % 2 == 0));
    expect_builders_agree(world, random_spec(rng), "rectangle scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(ConeRoadmapProperty, PolygonAndCircleScenesBuildersAgree) {
  std::mt19937 rng(8080);
  for (int iter = 0; iter < 250; ++iter) {
    NavWorld world;
    ASSERT_TRUE(test::add_random_polygons(rng, world, 9, iter % 3 == 0, iter % 2 == 1));
    expect_builders_agree(world, random_spec(rng), "polygon scene " + std::to_string(iter));
    if (HasFatalFailure()) return;
  }
}

TEST(ConeRoadmapProperty, InflatedScenesBuildersAgree) {
  std::mt19937 rng(515);
  for (int iter = 0; iter < 60; ++iter) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(rng, 8, 8, 0.3)).is_ok());
    expect_builders_agree(world, random_spec(rng), "inflated grid scene " + std::to_string(iter), 0.25);
    if (HasFatalFailure()) return;
  }
}

// Without obstacles every point sees every other, and the constrained choice
// rule is the textbook one: choosing per cone among all other points with
// cone_prefers gives exactly cone_neighbors (itself held equal to CGAL).
TEST(ConeRoadmapProperty, ObstacleFreePointSetsGiveTheTextbookGraph) {
  std::mt19937 rng(99);
  for (int iter = 0; iter < 120; ++iter) {
    const GraphSpec spec = random_spec(rng);
    const int n = 2 + static_cast<int>(rng() % 60);
    std::vector<Vec2> pts;
    const bool lattice = iter % 2 == 0;  // lattices: collinear and cocircular ties
    std::uniform_real_distribution<double> coord(-50.0, 50.0);
    while (static_cast<int>(pts.size()) < n) {
      const Vec2 p = lattice ? Vec2{static_cast<double>(rng() % 9), static_cast<double>(rng() % 9)}
                             : Vec2{coord(rng), coord(rng)};
      if (std::find_if(pts.begin(), pts.end(), [&](Vec2 q) { return q.x == p.x && q.y == p.y; }) == pts.end())
        pts.push_back(p);
    }
    std::vector<std::uint32_t> textbook;
    ASSERT_TRUE(cone_neighbors(pts, spec.cones, spec.kind, &textbook).is_ok());
    const detail::ConeFrame frame(spec.cones);
    for (std::size_t p = 0; p < pts.size(); ++p) {
      const detail::IPoint apex = detail::to_fixed(pts[p]);
      std::vector<std::uint32_t> best(static_cast<std::size_t>(spec.cones), kNoConeNeighbor);
      for (std::size_t q = 0; q < pts.size(); ++q) {
        if (q == p) continue;
        const detail::IPoint c = detail::to_fixed(pts[q]);
        const int i = frame.cone_of(c.x - apex.x, c.y - apex.y);
        auto& slot = best[static_cast<std::size_t>(i)];
        if (slot == kNoConeNeighbor ||
            detail::cone_prefers(frame, spec.kind, i, apex, c, detail::to_fixed(pts[slot])))
          slot = static_cast<std::uint32_t>(q);
      }
      for (int i = 0; i < spec.cones; ++i) {
        ASSERT_EQ(best[static_cast<std::size_t>(i)],
                  textbook[p * static_cast<std::size_t>(spec.cones) + static_cast<std::size_t>(i)])
            << to_string(spec) << " point " << p << " cone " << i << " (iteration " << iter << ")";
      }
    }
  }
}

// Every spanner path: valid, at least the shortest, within the bound for
// M >= 7; smoothing keeps it valid and never makes it longer.
TEST(ConeRoadmapStretch, RandomScenesAndQueriesStayWithinTheBound) {
  std::mt19937 rng(4711);
  std::uniform_real_distribution<double> coord(0.0, 20.0);
  int checked = 0;
  for (int iter = 0; iter < 80; ++iter) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(rng, 20, 20, 0.3)).is_ok());
    const auto exact = roadmap_of(world, {}, BuildMethod::expansion);
    for (int m : {7, 8, 12, 16}) {
      for (GraphKind kind : {GraphKind::theta, GraphKind::yao}) {
        const auto spanner = roadmap_of(world, {kind, m}, BuildMethod::expansion);
        const double bound = spanner_stretch_bound(m);
        SearchWorkspace ws;
        for (int k = 0; k < 6; ++k) {
          PathQuery q{{coord(rng), coord(rng)}, {coord(rng), coord(rng)}};
          const PathResult best = find_path(*exact, ws, q);
          const PathResult raw = find_path(*spanner, ws, q);
          q.smooth = true;
          const PathResult smooth = find_path(*spanner, ws, q);
          ASSERT_EQ(raw.status, best.status) << to_string(GraphSpec{kind, m}) << " scene " << iter;
          ASSERT_EQ(smooth.status, best.status);
          if (best.status != StatusCode::ok) continue;
          ++checked;
          EXPECT_TRUE(spanner->path_valid(raw.path)) << "scene " << iter;
          EXPECT_TRUE(spanner->path_valid(smooth.path)) << "scene " << iter;
          EXPECT_GE(raw.length, best.length - 1e-9);
          EXPECT_LE(raw.length, bound * best.length + 1e-9)
              << to_string(GraphSpec{kind, m}) << " scene " << iter << " query " << k;
          EXPECT_LE(smooth.length, raw.length + 1e-9);
          EXPECT_GE(smooth.length, best.length - 1e-9);
          EXPECT_DOUBLE_EQ(smooth.unsmoothed_length, raw.length);
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(ConeRoadmap, ErrorsNameTheGraph) {
  NavWorld world;
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("box", {{0, 0}, {1, 0}, {1, 1}, {0, 1}})).is_ok());
  RoadmapOptions o;
  o.graph = {GraphKind::theta, 1};
  std::shared_ptr<const Roadmap> rm;
  const Status st = world.roadmap(o, &rm);
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message.find("theta:1"), std::string::npos) << st.message;
}

// The chooser's cone of a direction (a pseudo-angle guess, confirmed
// exactly only near a boundary) is the frame's exact cone: on random
// directions of every size and on directions a unit or so off each
// boundary ray, for cone counts with and without exact boundaries.
TEST(ConeChooser, ConeIndexIsTheExactCone) {
  std::mt19937_64 rng(12);
  const detail::FreeSpace empty;
  for (int m : {4, 6, 7, 8, 12, 16, 30}) {
    const detail::ConeFrame frame(m);
    const detail::ConeChooser chooser(empty, {}, frame, GraphKind::theta);
    auto check = [&](detail::i64 x, detail::i64 y) {
      if (x == 0 && y == 0) return;
      ASSERT_EQ(chooser.cone_index({x, y}), frame.cone_of(x, y)) << "m " << m << " d " << x << " " << y;
    };
    for (int k = 0; k < 20000; ++k) {
      const int bits = 1 + static_cast<int>(rng() % 40);
      const auto range = detail::i64{1} << bits;
      check(static_cast<detail::i64>(rng() % (2 * range)) - range,
            static_cast<detail::i64>(rng() % (2 * range)) - range);
    }
    for (int i = 0; i < m; ++i) {
      const double a = 2.0 * 3.141592653589793 * i / m;
      for (double r : {1e3, 1e6, 1e9, 1e12}) {
        const auto x = static_cast<detail::i64>(std::llround(r * std::cos(a)));
        const auto y = static_cast<detail::i64>(std::llround(r * std::sin(a)));
        for (detail::i64 dx = -2; dx <= 2; ++dx) {
          for (detail::i64 dy = -2; dy <= 2; ++dy) check(x + dx, y + dy);
        }
      }
    }
  }
}

}  // namespace
