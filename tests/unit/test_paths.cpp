// Path queries: exact optimality against a brute-force shortest path over all
// pairwise-visible points, validity of every returned path, statuses, and the
// contract's boundary cases (pinches, points on the boundary, start == goal,
// outside the boundary, snapping).
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "navcore/world.h"

namespace {

using namespace navcore;

// Brute force: Dijkstra over {start, goal, every roadmap node} where two
// points are joined when the straight segment is a valid path piece (the
// public, independent Roadmap::segment_valid), bends unchecked: an upper
// bound on nothing, a lower bound on the true optimum that equals it since
// shortest paths bend only at convex corners.
double brute_force_length(const Roadmap& rm, Vec2 s, Vec2 g) {
  std::vector<Vec2> pts{s, g};
  for (std::uint32_t i = 0; i < rm.node_count(); ++i) pts.push_back(rm.node_position(i));
  const std::size_t n = pts.size();
  std::vector<double> dist(n, INFINITY);
  std::vector<char> done(n, 0);
  dist[0] = 0;
  for (std::size_t it = 0; it < n; ++it) {
    std::size_t u = n;
    for (std::size_t k = 0; k < n; ++k) {
      if (!done[k] && dist[k] < INFINITY && (u == n || dist[k] < dist[u])) u = k;
    }
    if (u == n) break;
    done[u] = 1;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v] || v == u) continue;
      const double d = distance(pts[u], pts[v]);
      if (dist[u] + d < dist[v] && rm.segment_valid(pts[u], pts[v])) dist[v] = dist[u] + d;
    }
  }
  return dist[1];
}

TEST(Paths, RandomGridQueriesAreOptimalAndValid) {
  std::mt19937 rng(2024);
  for (int iter = 0; iter < 120; ++iter) {
    GridMap g;
    g.width = 10;
    g.height = 10;
    g.blocked.resize(100);
    for (auto& c : g.blocked) c = (rng() % 100) < 30 ? 1 : 0;
    NavWorld world;
    ASSERT_TRUE(world.set_grid(g).is_ok());
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
    SearchWorkspace ws;
    for (int q = 0; q < 8; ++q) {
      PathQuery query;
      // Lattice points and cell centres alike.
      const bool lattice = q % 2 == 0;
      const double off = lattice ? 0.0 : 0.5;
      query.start = {static_cast<double>(rng() % 10) + off, static_cast<double>(rng() % 10) + off};
      query.goal = {static_cast<double>(rng() % 10) + off, static_cast<double>(rng() % 10) + off};
      const PathResult r = find_path(*rm, ws, query);
      if (rm->is_blocked(query.start)) {
        EXPECT_EQ(r.status, StatusCode::start_blocked);
        continue;
      }
      if (rm->is_blocked(query.goal)) {
        EXPECT_EQ(r.status, StatusCode::goal_blocked);
        continue;
      }
      const double expected = brute_force_length(*rm, query.start, query.goal);
      if (std::isinf(expected)) {
        EXPECT_EQ(r.status, StatusCode::unreachable) << "scene " << iter << " query " << q;
        continue;
      }
      ASSERT_EQ(r.status, StatusCode::ok) << "scene " << iter << " query " << q;
      EXPECT_NEAR(r.length, expected, 1e-9) << "scene " << iter << " query " << q;
      EXPECT_TRUE(rm->path_valid(r.path)) << "scene " << iter << " query " << q;
      // Dijkstra agrees with A*.
      query.algorithm = SearchAlgorithm::dijkstra;
      const PathResult d = find_path(*rm, ws, query);
      EXPECT_NEAR(d.length, r.length, 1e-9);
      EXPECT_GE(d.expanded, r.expanded);
    }
  }
}

TEST(Paths, RandomPolygonQueriesAreOptimalAndValid) {
  std::mt19937 rng(31337);
  std::uniform_real_distribution<double> coord(0.0, 50.0);
  for (int iter = 0; iter < 60; ++iter) {
    NavWorld world;
    for (int k = 0; k < 6; ++k) {
      const double x = coord(rng), y = coord(rng);
      ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("t", {{x, y}, {x + 8, y + 1}, {x + 3, y + 7}}))
                      .is_ok());
    }
    ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_circle("c", {coord(rng), coord(rng)}, 3.0)).is_ok());
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
    SearchWorkspace ws;
    for (int q = 0; q < 6; ++q) {
      PathQuery query{{coord(rng), coord(rng)}, {coord(rng), coord(rng)}};
      const PathResult r = find_path(*rm, ws, query);
      if (r.status != StatusCode::ok) {
        EXPECT_TRUE(rm->is_blocked(query.start) || rm->is_blocked(query.goal));
        continue;
      }
      EXPECT_NEAR(r.length, brute_force_length(*rm, query.start, query.goal), 1e-9);
      EXPECT_TRUE(rm->path_valid(r.path));
    }
  }
}

// Sight lines along walls and through lined-up corners: a query point joins
// the nodes it sees only along a line that grazes a node through that node
// (visible_nodes_to_join), and the nodes past a flat outline vertex (a
// collinear vertex the union keeps, no node) along the wall itself.
TEST(Paths, SightLinesAlongWallsAndLinedUpCornersAreOptimal) {
  NavWorld world;
  // Rectangles with collinear vertices in their sides, on a lattice, so that
  // corners line up along walls and across gaps.
  const std::vector<Ring> rings{
      {{0, 0}, {2, 0}, {4, 0}, {4, 2}, {2, 2}, {0, 2}},
      {{6, 0}, {8, 0}, {8, 1}, {8, 2}, {7, 2}, {6, 2}},
      {{0, 4}, {4, 4}, {4, 6}, {2, 6}, {0, 6}},
      {{6, 4}, {8, 4}, {10, 4}, {10, 6}, {6, 6}},
      {{-3, 2}, {-2, 2}, {-2, 3}, {-3, 3}},
      // Two triangles touching at (2,10) with their top sides in one line:
      // a flat location there (its wedges fill a half-plane), no node.
      {{0, 10}, {1, 9}, {2, 10}},
      {{2, 10}, {3, 9}, {4, 10}},
  };
  for (std::size_t k = 0; k < rings.size(); ++k)
    ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon(std::to_string(k), rings[k])).is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  // From a point on the top wall of the first box, looking along the wall
  // past its flat vertex (2,2) to the corner (4,2), and down to the goal.
  SearchWorkspace ws;
  const PathResult along = find_path(*rm, ws, PathQuery{{1, 2}, {5, -1}});
  ASSERT_EQ(along.status, StatusCode::ok);
  EXPECT_NEAR(along.length, 3.0 + distance({4, 2}, {5, -1}), 1e-12);
  // Along the triangles' top line, past the flat location to the corner (4,10).
  const PathResult past_flat = find_path(*rm, ws, PathQuery{{1, 10}, {5, 9}});
  ASSERT_EQ(past_flat.status, StatusCode::ok);
  EXPECT_NEAR(past_flat.length, 3.0 + distance({4, 10}, {5, 9}), 1e-12);
  // Every pair of half-lattice points, against the brute force.
  std::vector<Vec2> points;
  for (int x = -4; x <= 11; ++x)
    for (int y = -1; y <= 11; ++y) points.push_back({x * 1.0, y * 1.0});
  std::mt19937 rng(7);
  int checked = 0;
  for (int q = 0; q < 400; ++q) {
    const Vec2 s = points[rng() % points.size()], g = points[rng() % points.size()];
    if (rm->is_blocked(s) || rm->is_blocked(g)) continue;
    PathQuery query{s, g};
    const PathResult r = find_path(*rm, ws, query);
    ASSERT_EQ(r.status, StatusCode::ok) << s.x << "," << s.y << " -> " << g.x << "," << g.y;
    EXPECT_NEAR(r.length, brute_force_length(*rm, s, g), 1e-9)
        << s.x << "," << s.y << " -> " << g.x << "," << g.y;
    EXPECT_TRUE(rm->path_valid(r.path));
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

// A detour 45 times the straight distance: the open list's far keys
// wait in its last bucket (search.h), and the path is still the optimum.
TEST(Paths, LongDetoursAreOptimal) {
  NavWorld world;
  ASSERT_TRUE(
      world
          .add_obstacle(ObstacleDef::make_polygon("wall", {{-100, -0.5}, {90, -0.5}, {90, 0.5}, {-100, 0.5}}))
          .is_ok());
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("far", {{92, -0.5}, {200, -0.5}, {200, 0.5}, {92, 0.5}}))
          .is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  SearchWorkspace ws;
  for (const SearchAlgorithm algorithm : {SearchAlgorithm::astar, SearchAlgorithm::dijkstra}) {
    PathQuery query{{0, 2}, {0, -2}};
    query.algorithm = algorithm;
    const PathResult r = find_path(*rm, ws, query);
    ASSERT_EQ(r.status, StatusCode::ok);
    // Through the gap at x = 90..92: around (90, 0.5) and (90, -0.5).
    EXPECT_NEAR(r.length, 2 * distance({0, 2}, {90, 0.5}) + 1.0, 1e-9);
    EXPECT_NEAR(r.length, brute_force_length(*rm, query.start, query.goal), 1e-9);
  }
}

TEST(Paths, DiagonalPinchIsNotADoorway) {
  // Two cells touching at (1,1): north-west and south-east of it. The straight
  // line from (0,2) to (2,0) through the pinch is closed; the path goes round.
  NavWorld world;
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("a", {{0, 0}, {1, 0}, {1, 1}, {0, 1}})).is_ok());
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("b", {{1, 1}, {2, 1}, {2, 2}, {1, 2}})).is_ok());
  const PathResult r = world.find_path({{0.5, 1.5}, {1.5, 0.5}});
  ASSERT_EQ(r.status, StatusCode::ok);
  // Around either square: via (0,1)... no: via corner (1,2)/(2,1) or (0,1)/(1,0).
  EXPECT_GT(r.length, std::sqrt(2.0) + 0.1);
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  EXPECT_FALSE(rm->segment_valid({0.5, 1.5}, {1.5, 0.5}));
  EXPECT_FALSE(rm->segment_valid({0, 2}, {2, 0}));
  EXPECT_FALSE(rm->segment_valid({0, 0}, {2, 2}));  // through both squares' interiors
  // From the pinch point into a free quadrant, and along a square's side through it.
  EXPECT_TRUE(rm->segment_valid({1, 1}, {1.5, 0.5}));
  EXPECT_TRUE(rm->segment_valid({1, 0}, {1, 1}));
  // A path may start at the pinch point and leave into a free quadrant.
  const PathResult from_pinch = world.find_path({{1, 1}, {1.8, 0.2}});
  ASSERT_EQ(from_pinch.status, StatusCode::ok);
  // 1.8 and 0.2 are snapped to the 2^-31 grid: lengths agree to about 1e-9.
  EXPECT_NEAR(from_pinch.length, distance({1, 1}, {1.8, 0.2}), 1e-9);
}

TEST(Paths, StatusesAndBoundaryCases) {
  Scene scene;
  scene.boundary = Ring{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  scene.obstacles.push_back(ObstacleDef::make_polygon("wall", {{4, 0}, {6, 0}, {6, 10}, {4, 10}}));
  scene.obstacles.push_back(ObstacleDef::make_polygon("crate", {{1, 1}, {2, 1}, {2, 2}, {1, 2}}));
  NavWorld world;
  ASSERT_TRUE(world.load_scene(scene).is_ok());
  // The wall splits the room.
  EXPECT_EQ(world.find_path({{1, 5}, {8, 5}}).status, StatusCode::unreachable);
  EXPECT_EQ(world.find_path({{5, 5}, {8, 5}}).status, StatusCode::start_blocked);
  EXPECT_EQ(world.find_path({{1, 5}, {5, 5}}).status, StatusCode::goal_blocked);
  EXPECT_EQ(world.find_path({{-1, 5}, {1, 5}}).status, StatusCode::start_blocked);  // outside the boundary
  EXPECT_EQ(world.find_path({{1, 5}, {11, 5}}).status, StatusCode::goal_blocked);
  // start == goal
  const PathResult same = world.find_path({{3, 3}, {3, 3}});
  EXPECT_EQ(same.status, StatusCode::ok);
  EXPECT_EQ(same.path.size(), 1u);
  EXPECT_EQ(same.length, 0.0);
  // Points exactly on boundaries are free: on the crate's edge, on its corner,
  // on the outer boundary.
  const PathResult on_edge = world.find_path({{1.5, 2}, {3, 3}});
  ASSERT_EQ(on_edge.status, StatusCode::ok);
  EXPECT_NEAR(on_edge.length, distance({1.5, 2}, {3, 3}), 1e-12);
  const PathResult into_crate = world.find_path({{1.5, 2}, {1.5, 0.5}});
  ASSERT_EQ(into_crate.status, StatusCode::ok);  // must go around the crate, not through it
  EXPECT_GT(into_crate.length, 1.5 + 0.5);
  EXPECT_EQ(world.find_path({{0, 0}, {3, 9}}).status, StatusCode::ok);
  // Snapping a blocked start to the nearest free point.
  PathQuery snap{{5.2, 5}, {8, 5}};
  snap.snap_to_free = true;
  const PathResult snapped = world.find_path(snap);
  ASSERT_EQ(snapped.status, StatusCode::ok);
  EXPECT_NEAR(snapped.start_used.x, 6.0, 1e-9);
  EXPECT_NEAR(snapped.start_used.y, 5.0, 1e-9);
  // Bad coordinates.
  EXPECT_EQ(world.find_path({{NAN, 0}, {1, 1}}).status, StatusCode::invalid_input);
  EXPECT_EQ(world.find_path({{0, 0}, {2e9, 1}}).status, StatusCode::invalid_input);
}

TEST(Paths, StraightLineWhenVisibleAndAroundWhenNot) {
  NavWorld world;
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("box", {{10, 10}, {14, 10}, {14, 13}, {10, 13}})).is_ok());
  const PathResult direct = world.find_path({{0, 0}, {20, 0}});
  ASSERT_EQ(direct.status, StatusCode::ok);
  EXPECT_EQ(direct.path.size(), 2u);
  EXPECT_EQ(direct.expanded, 0u);
  // Around the box's corner (10,13)->(14,13) or (10,10)->(14,10): from (8,11.5) to (16,11.5).
  const PathResult around = world.find_path({{8, 11.5}, {16, 11.5}});
  ASSERT_EQ(around.status, StatusCode::ok);
  const double expected = distance({8, 11.5}, {10, 13}) + 4.0 + distance({14, 13}, {16, 11.5});
  EXPECT_NEAR(around.length, expected, 1e-12);
  ASSERT_EQ(around.path.size(), 4u);
}

TEST(Paths, AgentRadiusKeepsClearance) {
  NavWorld world;
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("box", {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})).is_ok());
  RoadmapOptions opt;
  opt.radius = 0.5;
  const PathResult r = world.find_path({{-3, 0}, {3, 0}}, opt);
  ASSERT_EQ(r.status, StatusCode::ok);
  // Every vertex keeps >= 0.5 from the box (distance from a point to the square).
  for (const Vec2& p : r.path) {
    const double dx = std::max(0.0, std::abs(p.x) - 1.0), dy = std::max(0.0, std::abs(p.y) - 1.0);
    EXPECT_GE(std::hypot(dx, dy), 0.5 - 1e-9);
  }
  // The exact shortest path around a disc-inflated square is 6 + ... at least
  // longer than the zero-radius one, and the inflation is conservative but close.
  const PathResult thin = world.find_path({{-3, 0}, {3, 0}});
  EXPECT_GT(r.length, thin.length);
  // A start inside the inflated zone is blocked for this radius.
  EXPECT_EQ(world.find_path({{-1.2, 0}, {3, 0}}, opt).status, StatusCode::start_blocked);
  // Several radii coexist in one world.
  RoadmapOptions big;
  big.radius = 2.0;
  std::shared_ptr<const Roadmap> a, b;
  ASSERT_TRUE(world.roadmap(opt, &a).is_ok());
  ASSERT_TRUE(world.roadmap(big, &b).is_ok());
  EXPECT_NE(a.get(), b.get());
  EXPECT_TRUE(b->is_blocked({-2.5, 0}));
  EXPECT_FALSE(a->is_blocked({-2.5, 0}));
}

TEST(Paths, HandlesAndVersions) {
  NavWorld world;
  ObstacleId id;
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("door", {{0, 0}, {1, 0}, {1, 1}}), &id).is_ok());
  EXPECT_TRUE(world.is_valid(id));
  EXPECT_EQ(world.find_obstacle("door"), id);
  const auto v = world.version();
  ASSERT_TRUE(world.remove_obstacle(id).is_ok());
  EXPECT_GT(world.version(), v);
  EXPECT_FALSE(world.is_valid(id));
  EXPECT_EQ(world.remove_obstacle(id).code, StatusCode::not_found);
  ObstacleId again;
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("x", {{0, 0}, {1, 0}, {1, 1}}), &again).is_ok());
  EXPECT_NE(again, id);  // the slot is reused with a new generation
  EXPECT_FALSE(world.is_valid(id));
  // Invalid obstacles are refused with a message naming them.
  const Status bad = world.add_obstacle(ObstacleDef::make_polygon("bow", {{0, 0}, {1, 1}, {1, 0}, {0, 1}}));
  EXPECT_EQ(bad.code, StatusCode::invalid_input);
  EXPECT_NE(bad.message.find("bow"), std::string::npos);
}

}  // namespace
