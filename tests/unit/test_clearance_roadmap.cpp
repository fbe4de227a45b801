// The maximum-clearance roadmap (medial axis) and the Gabriel / RNG waypoint
// roadmaps: every edge a valid path piece with the clearance it claims
// (against brute-force distances), paths valid by the contract, reachability
// equal to the exact visibility roadmap's on lattice scenes, waypoint edges
// equal to the proximity graph filtered by validity, and the API's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "navcore/delaunay.h"
#include "navcore/world.h"
#include "point_roadmap.h"
#include "search.h"

namespace {

using namespace navcore;

// Brute-force distance from a segment to every edge of the rings.
double ring_distance(const std::vector<Ring>& rings, Vec2 a, Vec2 b) {
  double best = INFINITY;
  for (const Ring& r : rings) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      best = std::min(best, detail::segment_segment_distance(a, b, r[i], r[(i + 1) % r.size()]));
    }
  }
  return best;
}

double path_clearance(const std::vector<Ring>& rings, const std::vector<Vec2>& path, std::size_t first,
                      std::size_t last) {
  double best = INFINITY;
  for (std::size_t i = first; i + 1 <= last && i + 1 < path.size(); ++i) {
    best = std::min(best, ring_distance(rings, path[i], path[i + 1]));
  }
  return best;
}

// A bounded room of integer boxes (sides 1..5, gaps of at least one unit or
// none): narrow doors, pinches where boxes touch at a corner, overlaps.
Scene lattice_scene(std::mt19937& rng, int size, int boxes) {
  Scene scene;
  const double s = size;
  scene.boundary = Ring{{0, 0}, {s, 0}, {s, s}, {0, s}};
  for (int i = 0; i < boxes; ++i) {
    const double x = 1 + static_cast<double>(rng() % static_cast<unsigned>(size - 6));
    const double y = 1 + static_cast<double>(rng() % static_cast<unsigned>(size - 6));
    const double w = 1 + static_cast<double>(rng() % 5), h = 1 + static_cast<double>(rng() % 5);
    scene.obstacles.push_back(
        ObstacleDef::make_polygon("", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}));
  }
  return scene;
}

Vec2 random_point(std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> u(0.0, size);
  return {std::round(u(rng) * 4) / 4 + 0.125, std::round(u(rng) * 4) / 4 + 0.125};
}

RoadmapOptions kind_options(GraphKind kind, double radius = 0.0) {
  RoadmapOptions o;
  o.graph.kind = kind;
  o.radius = radius;
  return o;
}

TEST(SegmentDistance, MatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 50.0), d(-3.0, 3.0);
  std::vector<std::pair<Vec2, Vec2>> segs;
  for (int i = 0; i < 300; ++i) {
    const Vec2 a{u(rng), u(rng)};
    segs.emplace_back(a, a + Vec2{d(rng), d(rng)});
  }
  segs.emplace_back(Vec2{0, 25}, Vec2{50, 26});  // long ones cross many cells
  segs.emplace_back(Vec2{10, 0}, Vec2{11, 50});
  detail::SegmentDistance index;
  index.build(segs, 1.0);
  std::uniform_real_distribution<double> far(-30.0, 80.0);
  for (int q = 0; q < 400; ++q) {
    const Vec2 a{far(rng), far(rng)};
    const Vec2 b = q % 2 ? a : a + Vec2{d(rng) * 3, d(rng) * 3};
    double brute = INFINITY;
    for (const auto& [c, e] : segs) brute = std::min(brute, detail::segment_segment_distance(a, b, c, e));
    ASSERT_DOUBLE_EQ(index.segment_distance(a, b, INFINITY), brute) << q;
    // Below a bound the answer is exact; above, it is at least the bound.
    const double bounded = index.segment_distance(a, b, 1.0);
    if (brute < 1.0) {
      ASSERT_DOUBLE_EQ(bounded, brute);
    } else {
      ASSERT_GE(bounded, 1.0);
    }
  }
  EXPECT_TRUE(std::isinf(detail::SegmentDistance{}.point_distance({1, 2})));
}

TEST(SegmentDistance, SegmentPairs) {
  EXPECT_EQ(detail::segment_segment_distance({0, 0}, {2, 2}, {0, 2}, {2, 0}), 0.0);         // crossing
  EXPECT_DOUBLE_EQ(detail::segment_segment_distance({0, 0}, {4, 0}, {1, 3}, {3, 3}), 3.0);  // parallel
  EXPECT_DOUBLE_EQ(detail::segment_segment_distance({0, 0}, {1, 0}, {4, 4}, {4, 9}), 5.0);  // ends
  EXPECT_EQ(detail::segment_segment_distance({0, 0}, {2, 0}, {1, 0}, {1, 5}), 0.0);         // touching
  EXPECT_DOUBLE_EQ(detail::point_segment_distance({5, 1}, {0, 0}, {10, 0}), 1.0);
}

TEST(ClearanceRoadmap, CorridorPathRunsAlongTheMiddle) {
  // An L-shaped corridor 10 wide: the axis runs along its midlines (and
  // bends around the inner corner on a parabola of clearance >= 5).
  Scene scene;
  scene.boundary = Ring{{0, 0}, {100, 0}, {100, 10}, {10, 10}, {10, 100}, {0, 100}};
  NavWorld world;
  ASSERT_TRUE(world.load_scene(scene).is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap(kind_options(GraphKind::clearance), &rm).is_ok());
  EXPECT_GE(rm->stats().nodes, 3u);
  EXPECT_GT(rm->stats().boundary_samples, 100u);
  EXPECT_NEAR(rm->stats().min_clearance, 5.0, 0.05);
  SearchWorkspace ws;
  const PathResult r = find_path(*rm, ws, {{90, 2}, {2, 90}});
  ASSERT_EQ(r.status, StatusCode::ok) << r.message;
  ASSERT_TRUE(rm->path_valid(r.path));
  ASSERT_GE(r.path.size(), 4u);
  const auto rings = rm->boundary_rings();
  EXPECT_GT(path_clearance(rings, r.path, 1, r.path.size() - 2), 4.95);
  for (std::size_t i = 1; i + 1 < r.path.size(); ++i) {
    EXPECT_TRUE(std::abs(r.path[i].y - 5.0) < 1e-6 || std::abs(r.path[i].x - 5.0) < 1e-6 ||
                (r.path[i].x < 10.5 && r.path[i].y < 10.5))
        << i;
  }
  // A straight segment that keeps the clearance of its ends is taken as it
  // is: no path between them can be clearer, and it is the shortest.
  const PathResult straight = find_path(*rm, ws, {{20, 2}, {90, 8}});
  ASSERT_EQ(straight.status, StatusCode::ok);
  EXPECT_EQ(straight.path.size(), 2u);
  // One that comes closer to a wall than its ends are goes by the axis.
  const PathResult around = find_path(*rm, ws, {{20, 5}, {5, 20}});
  ASSERT_EQ(around.status, StatusCode::ok);
  EXPECT_GT(around.path.size(), 2u);
  EXPECT_GT(path_clearance(rings, around.path, 0, around.path.size()), 4.9);
}

TEST(ClearanceRoadmap, EdgesAreValidWithTheClaimedClearance) {
  std::mt19937 rng(11);
  for (int iter = 0; iter < 4; ++iter) {
    const Scene scene = lattice_scene(rng, 30, 10);
    for (double radius : {0.0, 0.3}) {
      NavWorld world;
      ASSERT_TRUE(world.load_scene(scene).is_ok());
      std::shared_ptr<const Roadmap> rm, plain;
      ASSERT_TRUE(world.roadmap(kind_options(GraphKind::clearance, radius), &rm).is_ok());
      ASSERT_TRUE(world.roadmap(kind_options(GraphKind::visibility), &plain).is_ok());
      const auto rings = rm->boundary_rings();         // inflated by the radius
      const auto obstacles = plain->boundary_rings();  // the obstacles themselves
      ASSERT_GT(rm->stats().edges, 0u);
      double min_clear = INFINITY;
      for (const auto& [u, v] : rm->edge_list()) {
        const Vec2 a = rm->node_position(u), b = rm->node_position(v);
        ASSERT_TRUE(rm->segment_valid(a, b)) << iter;
        const double c = ring_distance(rings, a, b);
        ASSERT_GT(c, 0.0);
        // Beyond the agent radius from the obstacles (inflation is conservative).
        ASSERT_GT(ring_distance(obstacles, a, b), radius) << iter;
        min_clear = std::min(min_clear, c);
      }
      EXPECT_NEAR(rm->stats().min_clearance, min_clear, 1e-9);
      for (std::uint32_t u = 0; u < rm->node_count(); ++u) ASSERT_FALSE(rm->is_blocked(rm->node_position(u)));
    }
  }
}

TEST(ClearanceRoadmap, ReachesWhatVisibilityReachesWithValidPaths) {
  std::mt19937 rng(5);
  int found = 0, checked = 0;
  for (int iter = 0; iter < 16; ++iter) {
    const Scene scene = lattice_scene(rng, 40, 14);
    NavWorld world;
    ASSERT_TRUE(world.load_scene(scene).is_ok());
    std::shared_ptr<const Roadmap> vis, clear;
    ASSERT_TRUE(world.roadmap(kind_options(GraphKind::visibility), &vis).is_ok());
    ASSERT_TRUE(world.roadmap(kind_options(GraphKind::clearance), &clear).is_ok());
    SearchWorkspace ws;
    for (int q = 0; q < 12; ++q) {
      const PathQuery query{random_point(rng, 40), random_point(rng, 40)};
      const PathResult shortest = find_path(*vis, ws, query);
      const PathResult r = find_path(*clear, ws, query);
      ++checked;
      ASSERT_EQ(r.status, shortest.status) << "scene " << iter << " query " << q << ": " << r.message;
      if (r.status != StatusCode::ok) continue;
      ++found;
      ASSERT_TRUE(clear->path_valid(r.path)) << iter << " " << q;
      ASSERT_GE(r.length, shortest.length - 1e-9);
      double len = 0;
      for (std::size_t i = 0; i + 1 < r.path.size(); ++i) len += distance(r.path[i], r.path[i + 1]);
      ASSERT_NEAR(len, r.length, 1e-9 * (1 + len));
      // Dijkstra finds the same length (A*'s heuristic is consistent).
      PathQuery dq = query;
      dq.algorithm = SearchAlgorithm::dijkstra;
      ASSERT_NEAR(find_path(*clear, ws, dq).length, r.length, 1e-9 * (1 + r.length));
    }
  }
  EXPECT_GT(found, checked / 2);
}

TEST(ClearanceRoadmap, SlicedSearchGivesTheUnslicedResult) {
  std::mt19937 rng(9);
  const Scene scene = lattice_scene(rng, 40, 14);
  NavWorld world;
  ASSERT_TRUE(world.load_scene(scene).is_ok());
  for (GraphKind kind : {GraphKind::clearance, GraphKind::gabriel}) {
    std::vector<Vec2> waypoints;
    for (int i = 0; i < 40; ++i) waypoints.push_back(random_point(rng, 40));
    std::sort(waypoints.begin(), waypoints.end(),
              [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    waypoints.erase(std::unique(waypoints.begin(), waypoints.end()), waypoints.end());
    ASSERT_TRUE(world.set_waypoints(waypoints).is_ok());
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(kind_options(kind), &rm).is_ok());
    SearchWorkspace whole_ws, sliced_ws;
    for (int q = 0; q < 10; ++q) {
      const PathQuery query{random_point(rng, 40), random_point(rng, 40)};
      const PathResult whole = find_path(*rm, whole_ws, query);
      detail::SlicedSearch search;
      search.begin(*rm, sliced_ws.impl(), query);
      const std::uint64_t budget = 1 + static_cast<std::uint64_t>(q % 3);
      for (int steps = 0; !search.finished(); ++steps) {
        ASSERT_LE(search.step(budget), budget);
        ASSERT_LT(steps, 100000);
      }
      const PathResult sliced = search.result();
      ASSERT_EQ(sliced.status, whole.status);
      ASSERT_EQ(sliced.path, whole.path);
      ASSERT_EQ(sliced.expanded, whole.expanded);
    }
  }
}

TEST(ClearanceRoadmap, UnboundedSceneGoesAroundTheObstacle) {
  Scene scene;
  scene.obstacles.push_back(ObstacleDef::make_polygon("wall", {{-1, -10}, {1, -10}, {1, 10}, {-1, 10}}));
  scene.obstacles.push_back(ObstacleDef::make_circle("pillar", {-20, 0}, 2));
  NavWorld world;
  ASSERT_TRUE(world.load_scene(scene).is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap(kind_options(GraphKind::clearance), &rm).is_ok());
  SearchWorkspace ws;
  const PathResult r = find_path(*rm, ws, {{-5, 0}, {5, 0}});
  ASSERT_EQ(r.status, StatusCode::ok) << r.message;
  ASSERT_TRUE(rm->path_valid(r.path));
  double top = -INFINITY, bottom = INFINITY;
  for (const Vec2 p : r.path) {
    top = std::max(top, p.y);
    bottom = std::min(bottom, p.y);
  }
  EXPECT_TRUE(top > 10 || bottom < -10);  // around an end of the wall
  // Points that cannot see each other and join nothing: none here; a goal
  // inside the wall is blocked.
  EXPECT_EQ(find_path(*rm, ws, {{-5, 0}, {0, 0}}).status, StatusCode::goal_blocked);
}

TEST(ClearanceRoadmap, EmptyWorldTakesTheStraightSegment) {
  NavWorld world;
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap(kind_options(GraphKind::clearance), &rm).is_ok());
  EXPECT_EQ(rm->node_count(), 0u);
  SearchWorkspace ws;
  const PathResult r = find_path(*rm, ws, {{0, 0}, {3, 4}});
  ASSERT_EQ(r.status, StatusCode::ok);
  EXPECT_DOUBLE_EQ(r.length, 5.0);
}

TEST(ClearanceRoadmap, SpacingIsAnOption) {
  Scene scene;
  scene.boundary = Ring{{0, 0}, {40, 0}, {40, 20}, {0, 20}};
  scene.obstacles.push_back(ObstacleDef::make_polygon("", {{10, 5}, {30, 5}, {30, 15}, {10, 15}}));
  WorldDef fine, coarse;
  fine.clearance_spacing = 0.1;
  coarse.clearance_spacing = 1.0;
  NavWorld a(fine), b(coarse);
  ASSERT_TRUE(a.load_scene(scene).is_ok());
  ASSERT_TRUE(b.load_scene(scene).is_ok());
  std::shared_ptr<const Roadmap> ra, rb;
  ASSERT_TRUE(a.roadmap(kind_options(GraphKind::clearance), &ra).is_ok());
  ASSERT_TRUE(b.roadmap(kind_options(GraphKind::clearance), &rb).is_ok());
  EXPECT_GT(ra->stats().boundary_samples, 5 * rb->stats().boundary_samples);
  // Both ring the box at clearance 2.5 (the axis between box and boundary).
  SearchWorkspace ws;
  for (const auto& rm : {ra, rb}) {
    const PathResult r = find_path(*rm, ws, {{5, 10}, {35, 10}});
    ASSERT_EQ(r.status, StatusCode::ok);
    ASSERT_TRUE(rm->path_valid(r.path));
    EXPECT_GT(path_clearance(rm->boundary_rings(), r.path, 1, r.path.size() - 2), 2.3);
  }
  WorldDef bad;
  bad.clearance_spacing = -1;
  NavWorld c(bad);
  std::shared_ptr<const Roadmap> rc;
  EXPECT_EQ(c.roadmap(kind_options(GraphKind::clearance), &rc).code, StatusCode::invalid_input);
}

TEST(WaypointRoadmap, EdgesAreTheProximityGraphFilteredByValidity) {
  std::mt19937 rng(3);
  for (int iter = 0; iter < 10; ++iter) {
    const Scene scene = lattice_scene(rng, 30, 8);
    std::vector<Vec2> waypoints;
    for (int i = 0; i < 60; ++i) waypoints.push_back(random_point(rng, 30));
    std::sort(waypoints.begin(), waypoints.end(),
              [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    waypoints.erase(std::unique(waypoints.begin(), waypoints.end()), waypoints.end());
    std::shuffle(waypoints.begin(), waypoints.end(), rng);
    NavWorld world;
    ASSERT_TRUE(world.load_scene(scene).is_ok());
    ASSERT_TRUE(world.set_waypoints(waypoints).is_ok());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> gg, rn;
    for (GraphKind kind : {GraphKind::gabriel, GraphKind::rng}) {
      std::shared_ptr<const Roadmap> rm;
      ASSERT_TRUE(world.roadmap(kind_options(kind), &rm).is_ok());
      ASSERT_EQ(rm->node_count(), waypoints.size());
      for (std::uint32_t i = 0; i < waypoints.size(); ++i) ASSERT_EQ(rm->node_position(i), waypoints[i]);
      std::vector<PointIndexPair> all;
      ASSERT_TRUE(
          (kind == GraphKind::gabriel ? gabriel_edges(waypoints, &all) : rng_edges(waypoints, &all)).is_ok());
      std::vector<std::pair<std::uint32_t, std::uint32_t>> expected;
      for (const auto& [a, b] : all) {
        if (rm->segment_valid(waypoints[a], waypoints[b])) expected.emplace_back(a, b);
      }
      ASSERT_EQ(rm->edge_list(), expected);
      ASSERT_EQ(rm->stats().edges, expected.size());
      (kind == GraphKind::gabriel ? gg : rn) = expected;
    }
    ASSERT_TRUE(std::includes(gg.begin(), gg.end(), rn.begin(), rn.end()));  // RNG ⊆ GG
  }
}

TEST(WaypointRoadmap, PathsGoThroughTheWaypoints) {
  Scene scene;
  scene.boundary = Ring{{0, 0}, {20, 0}, {20, 20}, {0, 20}};
  scene.obstacles.push_back(ObstacleDef::make_polygon("wall", {{9, 0}, {11, 0}, {11, 15}, {9, 15}}));
  scene.waypoints = {{5, 17}, {10, 17.5}, {15, 17}, {5, 5}, {15, 5}, {10, 8}};  // the last one is blocked
  NavWorld world;
  ASSERT_TRUE(world.load_scene(scene).is_ok());
  EXPECT_EQ(world.waypoints().size(), 6u);
  for (GraphKind kind : {GraphKind::gabriel, GraphKind::rng}) {
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(kind_options(kind), &rm).is_ok());
    EXPECT_TRUE(rm->neighbors(5).empty());
    SearchWorkspace ws;
    const PathResult r = find_path(*rm, ws, {{3, 3}, {17, 3}});
    ASSERT_EQ(r.status, StatusCode::ok) << r.message;
    ASSERT_TRUE(rm->path_valid(r.path));
    for (std::size_t i = 1; i + 1 < r.path.size(); ++i) {
      EXPECT_NE(std::find(scene.waypoints.begin(), scene.waypoints.end(), r.path[i]), scene.waypoints.end());
    }
    EXPECT_NE(std::find(r.path.begin(), r.path.end(), Vec2{10, 17.5}), r.path.end());
    // A straight line of sight needs no waypoint.
    EXPECT_EQ(find_path(*rm, ws, {{3, 3}, {3, 12}}).path.size(), 2u);
  }
  // Without waypoints only the line of sight remains.
  NavWorld bare;
  scene.waypoints.clear();
  ASSERT_TRUE(bare.load_scene(scene).is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(bare.roadmap(kind_options(GraphKind::gabriel), &rm).is_ok());
  SearchWorkspace ws;
  EXPECT_EQ(find_path(*rm, ws, {{3, 3}, {17, 3}}).status, StatusCode::unreachable);
  EXPECT_EQ(find_path(*rm, ws, {{3, 3}, {3, 12}}).status, StatusCode::ok);
}

TEST(WaypointRoadmap, BadWaypointsAreRejected) {
  NavWorld world;
  const std::uint64_t v = world.version();
  Status s = world.set_waypoints({{0, 0}, {1, 1}, {0, 0}});
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  EXPECT_NE(s.message.find("waypoints 0 and 2"), std::string::npos) << s.message;
  s = world.set_waypoints({{0, 0}, {NAN, 1}});
  EXPECT_NE(s.message.find("waypoint 1"), std::string::npos) << s.message;
  EXPECT_EQ(world.version(), v);
  EXPECT_TRUE(world.waypoints().empty());
  ASSERT_TRUE(world.set_waypoints({{0, 0}, {1, 1}}).is_ok());
  EXPECT_GT(world.version(), v);
  Scene scene;
  scene.waypoints = {{2e9, 0}};
  EXPECT_NE(validate_scene(scene).message.find("waypoint 0"), std::string::npos);
}

TEST(GraphSpec, PointRoadmapKinds) {
  for (const char* text : {"clearance", "gabriel", "rng"}) {
    GraphSpec spec;
    ASSERT_TRUE(parse_graph_spec(text, &spec).is_ok()) << text;
    EXPECT_FALSE(uses_cones(spec.kind));
    EXPECT_EQ(to_string(spec), text);
  }
  GraphSpec spec;
  EXPECT_FALSE(parse_graph_spec("clearance:4", &spec).is_ok());
  EXPECT_FALSE(parse_graph_spec("delaunay", &spec).is_ok());
}

}  // namespace
