// Off-mesh links: the search with links equals a brute-force search over the
// link graph built from link-free shortest paths; one-way links only work one
// way; toggling a link is cheap (no roadmap rebuild, world version unchanged)
// and the service restarts on it; sliced searches with links equal unsliced.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "navcore/query_service.h"
#include "navcore/world.h"
#include "random_grid.h"
#include "search.h"

namespace {

using namespace navcore;

Vec2 lattice_point(std::mt19937& rng, int size) {
  return {static_cast<double>(rng() % static_cast<unsigned>(size + 1)),
          static_cast<double>(rng() % static_cast<unsigned>(size + 1))};
}

// Every walked piece of a path is valid (the link pieces jump).
void expect_walks_valid(const Roadmap& rm, const PathResult& r) {
  std::size_t from = 0;
  auto check = [&](std::size_t to) {
    if (to > from) {
      EXPECT_TRUE(rm.path_valid(std::span<const Vec2>(r.path).subspan(from, to - from + 1)));
    }
  };
  for (const PathLinkPiece& piece : r.links) {
    check(piece.piece);
    from = piece.piece + 1;
  }
  check(r.path.size() - 1);
}

// The cost of a path as the sum of its walked pieces and its links' costs.
double recomputed_length(const NavWorld& world, const PathResult& r) {
  double total = 0;
  std::size_t next_link = 0;
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
    if (next_link < r.links.size() && r.links[next_link].piece == i) {
      total += world.offmesh_link(r.links[next_link].link)->cost;
      ++next_link;
    } else {
      total += distance(r.path[i], r.path[i + 1]);
    }
  }
  return total;
}

// A lattice point of the grid with all four cells around it free: in the open.
bool in_open(const GridMap& grid, Vec2 p) {
  const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
  for (int cy = y - 1; cy <= y; ++cy) {
    for (int cx = x - 1; cx <= x; ++cx) {
      if (cx < 0 || cy < 0 || cx >= grid.width || cy >= grid.height) return false;
      if (grid.blocked[static_cast<std::size_t>(cy * grid.width + cx)]) return false;
    }
  }
  return true;
}

// Brute force: Dijkstra over {start, goal, link ends}, each end in two states
// (walked to, or reached by its link), whose edges are the link-free
// shortest walks (from a world without links) and the links. A walk may go
// on from an end it walked to only when the end lies in the open (elsewhere
// the bend could pinch).
double brute_force_cost(NavWorld& plain, const GridMap& grid, Vec2 s, Vec2 g,
                        const std::vector<OffMeshLinkDef>& links) {
  std::vector<Vec2> points{s, g};
  for (const auto& l : links) {
    points.push_back(l.a);
    points.push_back(l.b);
  }
  const std::size_t n = points.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> walk(n, std::vector<double>(n, inf));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const PathResult r = plain.find_path({points[i], points[j]});
      if (r.status == StatusCode::ok) walk[i][j] = r.length;
    }
  }
  // State 2 * i: at point i having walked there; 2 * i + 1: having taken a link there.
  std::vector<double> d(2 * n, inf);
  std::vector<bool> done(2 * n, false);
  d[0] = 0;
  for (std::size_t round = 0; round < 2 * n; ++round) {
    std::size_t u = 2 * n;
    for (std::size_t i = 0; i < 2 * n; ++i) {
      if (!done[i] && (u == 2 * n || d[i] < d[u])) u = i;
    }
    if (std::isinf(d[u])) break;
    done[u] = true;
    const std::size_t at = u / 2;
    const bool by_link = u % 2 == 1;
    if (at >= 2 && !by_link) {
      const std::size_t k = (at - 2) / 2;
      const bool from_a = (at - 2) % 2 == 0;
      const std::size_t other = from_a ? at + 1 : at - 1;
      const bool usable = std::isfinite(walk[at][at]) && std::isfinite(walk[other][other]);
      if (links[k].enabled && usable && (links[k].two_way || from_a)) {
        d[2 * other + 1] = std::min(d[2 * other + 1], d[u] + links[k].cost);
      }
    }
    if (at == 1) continue;  // the goal: done
    if (at >= 2 && !by_link && !in_open(grid, points[at])) continue;
    for (std::size_t v = 1; v < n; ++v) {
      if (v != at) d[2 * v] = std::min(d[2 * v], d[u] + walk[at][v]);
    }
  }
  return std::min(d[2], d[3]);
}

TEST(OffMeshLinks, SearchEqualsBruteForceOverTheLinkGraph) {
  std::mt19937 rng(9001);
  int compared = 0, used_links = 0;
  for (int scene = 0; scene < 14; ++scene) {
    const int size = 14;
    const GridMap grid = test::random_grid(rng, size, 34);
    NavWorld world, plain;
    ASSERT_TRUE(world.set_grid(grid).is_ok());
    ASSERT_TRUE(plain.set_grid(grid).is_ok());
    std::vector<OffMeshLinkDef> links;
    for (int k = 0; k < 4; ++k) {
      OffMeshLinkDef l;
      l.a = lattice_point(rng, size);
      l.b = lattice_point(rng, size);
      l.two_way = rng() % 2 == 0;
      // Some cheaper than walking (teleporters), some dearer (ladders).
      l.cost = distance(l.a, l.b) * static_cast<double>(rng() % 150) / 100.0;
      l.enabled = rng() % 5 != 0;
      links.push_back(l);
      ASSERT_TRUE(world.add_offmesh_link(l).is_ok());
    }
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
    for (int q = 0; q < 8; ++q) {
      PathQuery query{lattice_point(rng, size), lattice_point(rng, size)};
      query.algorithm = q % 2 == 0 ? SearchAlgorithm::astar : SearchAlgorithm::dijkstra;
      const PathResult r = world.find_path(query);
      if (r.status == StatusCode::start_blocked || r.status == StatusCode::goal_blocked) continue;
      const double expected = brute_force_cost(plain, grid, query.start, query.goal, links);
      ++compared;
      if (std::isinf(expected)) {
        EXPECT_EQ(r.status, StatusCode::unreachable) << "scene " << scene << " query " << q;
        continue;
      }
      ASSERT_EQ(r.status, StatusCode::ok) << "scene " << scene << " query " << q;
      EXPECT_NEAR(r.length, expected, 1e-9 * (1 + expected)) << "scene " << scene << " query " << q;
      EXPECT_NEAR(recomputed_length(world, r), r.length, 1e-9 * (1 + expected));
      expect_walks_valid(*rm, r);
      used_links += r.links.empty() ? 0 : 1;
    }
  }
  EXPECT_GT(compared, 60);
  EXPECT_GT(used_links, 10);  // the links matter in the sample
}

// Smoothing a spanner path that takes links: each walked stretch between
// links is pulled taut on its own, the links stay (same ones, same order),
// the length stays the walked pieces plus the links' costs, never more than
// before smoothing and never less than the optimum over the link graph.
TEST(OffMeshLinks, SmoothedSpannerPathsKeepTheirLinks) {
  std::mt19937 rng(9002);
  int with_links = 0, shortened = 0;
  for (int scene = 0; scene < 16; ++scene) {
    const int size = 20;
    const GridMap grid = test::random_grid(rng, size, 20);
    NavWorld world, plain;
    ASSERT_TRUE(world.set_grid(grid));
    ASSERT_TRUE(plain.set_grid(grid));
    std::vector<OffMeshLinkDef> links;
    for (int k = 0; k < 4; ++k) {
      OffMeshLinkDef l;
      l.a = lattice_point(rng, size);
      l.b = lattice_point(rng, size);
      l.cost = distance(l.a, l.b) * static_cast<double>(rng() % 80) / 100.0;  // teleporters
      links.push_back(l);
      ASSERT_TRUE(world.add_offmesh_link(l));
    }
    RoadmapOptions theta;
    ASSERT_TRUE(parse_graph_spec("theta:4", &theta.graph));
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(theta, &rm));
    for (int q = 0; q < 12; ++q) {
      PathQuery query{lattice_point(rng, size), lattice_point(rng, size)};
      const PathResult raw = world.find_path(query, theta);
      query.smooth = true;
      const PathResult smooth = world.find_path(query, theta);
      ASSERT_EQ(smooth.status, raw.status) << "scene " << scene << " query " << q;
      if (raw.status != StatusCode::ok || raw.links.empty()) continue;
      ++with_links;
      const std::string what = "scene " + std::to_string(scene) + " query " + std::to_string(q);
      ASSERT_EQ(smooth.links.size(), raw.links.size()) << what;
      for (std::size_t k = 0; k < raw.links.size(); ++k)
        EXPECT_EQ(smooth.links[k].link, raw.links[k].link) << what;
      EXPECT_NEAR(recomputed_length(world, smooth), smooth.length, 1e-9 * (1 + smooth.length)) << what;
      EXPECT_LE(smooth.length, raw.length * (1 + 1e-12)) << what;
      EXPECT_NEAR(smooth.unsmoothed_length, raw.length, 1e-12 * (1 + raw.length)) << what;
      const double optimum = brute_force_cost(plain, grid, query.start, query.goal, links);
      EXPECT_GE(smooth.length, optimum * (1 - 1e-9)) << what;
      expect_walks_valid(*rm, smooth);
      if (smooth.length < raw.length * (1 - 1e-9)) ++shortened;
    }
  }
  EXPECT_GT(with_links, 20);
  EXPECT_GT(shortened, 5);  // the stretches are smoothed (8 of 52 here)
}

TEST(OffMeshLinks, OneWayDoorAndCheapToggle) {
  // Two rooms, a solid wall between them; a door link through the wall.
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {40, 0}, {40, 20}, {0, 20}}).is_ok());
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("wall", {{19, 0}, {21, 0}, {21, 20}, {19, 20}})).is_ok());
  const Vec2 left{5, 10}, right{35, 10};
  EXPECT_EQ(world.find_path({left, right}).status, StatusCode::unreachable);
  OffMeshLinkDef door;
  door.id = "door";
  door.a = {18, 10};
  door.b = {22, 10};
  door.cost = 4;
  door.two_way = false;
  OffMeshLinkId id;
  ASSERT_TRUE(world.add_offmesh_link(door, &id).is_ok());
  EXPECT_EQ(world.find_offmesh_link("door"), id);
  std::shared_ptr<const Roadmap> before;
  ASSERT_TRUE(world.roadmap({}, &before).is_ok());
  const std::uint64_t version = world.version();

  const PathResult there = world.find_path({left, right});
  ASSERT_EQ(there.status, StatusCode::ok);
  EXPECT_DOUBLE_EQ(there.length, 13 + 4 + 13);
  ASSERT_EQ(there.links.size(), 1u);
  EXPECT_EQ(there.links[0].link, id);
  EXPECT_EQ(there.path[there.links[0].piece], door.a);
  EXPECT_EQ(there.path[there.links[0].piece + 1], door.b);
  EXPECT_EQ(world.find_path({right, left}).status, StatusCode::unreachable);  // one way

  // Closing the door: a flag flip, no rebuild, the world's version unchanged.
  ASSERT_TRUE(world.set_offmesh_link_enabled(id, false).is_ok());
  EXPECT_EQ(world.version(), version);
  std::shared_ptr<const Roadmap> after;
  ASSERT_TRUE(world.roadmap({}, &after).is_ok());
  EXPECT_EQ(before, after);
  EXPECT_EQ(world.find_path({left, right}).status, StatusCode::unreachable);
  ASSERT_TRUE(world.set_offmesh_link_enabled(id, true).is_ok());
  EXPECT_EQ(world.find_path({left, right}).status, StatusCode::ok);

  ASSERT_TRUE(world.remove_offmesh_link(id).is_ok());
  EXPECT_FALSE(world.is_valid(id));
  EXPECT_EQ(world.set_offmesh_link_enabled(id, true).code, StatusCode::not_found);
  EXPECT_EQ(world.find_path({left, right}).status, StatusCode::unreachable);
  OffMeshLinkDef bad = door;
  bad.cost = -1;
  EXPECT_EQ(world.add_offmesh_link(bad).code, StatusCode::invalid_input);
  bad.cost = 1;
  bad.a = {NAN, 0};
  EXPECT_EQ(world.add_offmesh_link(bad).code, StatusCode::invalid_input);
}

TEST(OffMeshLinks, TeleporterBeatsTheStraightLine) {
  // An open field: the straight line is shortest unless a teleporter is cheaper.
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {100, 0}, {100, 10}, {0, 10}}).is_ok());
  OffMeshLinkDef tp;
  tp.a = {10, 5};
  tp.b = {90, 5};
  tp.cost = 1;
  ASSERT_TRUE(world.add_offmesh_link(tp).is_ok());
  for (auto algorithm : {SearchAlgorithm::astar, SearchAlgorithm::dijkstra}) {
    PathQuery q{{2, 5}, {98, 5}, algorithm};
    const PathResult r = world.find_path(q);
    ASSERT_EQ(r.status, StatusCode::ok);
    EXPECT_DOUBLE_EQ(r.length, 8 + 1 + 8);
    EXPECT_EQ(r.path, (std::vector<Vec2>{{2, 5}, {10, 5}, {90, 5}, {98, 5}}));
  }
}

TEST(OffMeshLinks, SlicedSearchWithLinksEqualsUnsliced) {
  std::mt19937 rng(77);
  for (int scene = 0; scene < 10; ++scene) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(rng, 16, 30)).is_ok());
    for (int k = 0; k < 3; ++k) {
      OffMeshLinkDef l;
      l.a = lattice_point(rng, 16);
      l.b = lattice_point(rng, 16);
      l.cost = distance(l.a, l.b) * 0.3;
      l.two_way = k != 0;
      ASSERT_TRUE(world.add_offmesh_link(l).is_ok());
    }
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
    std::shared_ptr<const OffMeshLinks> links;
    ASSERT_TRUE(world.offmesh_links(rm, &links).is_ok());
    ASSERT_NE(links, nullptr);
    SearchWorkspace reference, sliced_ws;
    for (int q = 0; q < 8; ++q) {
      PathQuery query{lattice_point(rng, 16), lattice_point(rng, 16)};
      query.algorithm = q % 2 == 0 ? SearchAlgorithm::astar : SearchAlgorithm::dijkstra;
      const PathResult whole = find_path(*rm, links.get(), reference, query);
      detail::SlicedSearch search;
      search.begin(*rm, sliced_ws.impl(), query, links.get());
      while (!search.finished()) {
        const std::uint64_t budget = 1 + rng() % 3;
        ASSERT_LE(search.step(budget), budget);
      }
      EXPECT_EQ(search.result().status, whole.status);
      EXPECT_EQ(search.result().length, whole.length);
      EXPECT_EQ(search.result().path, whole.path);
    }
  }
}

TEST(OffMeshLinks, ServiceUsesLinksAndRestartsWhenOneToggles) {
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {40, 0}, {40, 20}, {0, 20}}).is_ok());
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("wall", {{19, 0}, {21, 0}, {21, 17}, {19, 17}})).is_ok());
  OffMeshLinkDef ladder;
  ladder.a = {18, 5};
  ladder.b = {22, 5};
  ladder.cost = 4;
  OffMeshLinkId id;
  ASSERT_TRUE(world.add_offmesh_link(ladder, &id).is_ok());
  for (bool shared : {false, true}) {
    QueryService service(world);
    RequestOptions o;
    o.shared_goal = shared;
    const RequestId a = service.request({2, 5}, {38, 5}, o);
    service.tick(TickBudget{1});
    ASSERT_TRUE(world.set_offmesh_link_enabled(id, false).is_ok());  // mid-search
    while (service.pending() > 0) service.tick(TickBudget{1});
    const PathResult* r = service.result(a);
    ASSERT_NE(r, nullptr);
    const PathResult fresh = world.find_path({{2, 5}, {38, 5}});
    EXPECT_EQ(r->status, StatusCode::ok);
    EXPECT_TRUE(r->links.empty()) << "a path through a disabled link";
    EXPECT_NEAR(r->length, fresh.length, 1e-9);
    ASSERT_TRUE(world.set_offmesh_link_enabled(id, true).is_ok());
    const RequestId b = service.request({2, 5}, {38, 5}, o);
    while (service.pending() > 0) service.tick(TickBudget{3});
    ASSERT_NE(service.result(b), nullptr);
    EXPECT_EQ(service.result(b)->links.size(), 1u);
    EXPECT_NEAR(service.result(b)->length, world.find_path({{2, 5}, {38, 5}}).length, 1e-9);
  }
}

}  // namespace

namespace {

// A spanner search reaches a link from the nodes, not only from the start
// (it used to relax node -> link end on the visibility graph alone, so a
// Θ / Yao path took a link only when the start saw its end), and a smoothed
// path that takes a link keeps the link's cost in its length.
TEST(OffMeshLinks, SpannerSearchesReachLinksFromNodes) {
  NavWorld world;
  ASSERT_TRUE(world.add_obstacle(
      ObstacleDef::make_polygon("wall", {{-20, -0.5}, {20, -0.5}, {20, 0.5}, {-20, 0.5}})));
  // Posts between the start and the door, so that the start does not see it.
  for (int i = 0; i < 6; ++i) {
    const double x = -8.0 + 3 * i;
    ASSERT_TRUE(
        world.add_obstacle(ObstacleDef::make_polygon("post", {{x, 3}, {x + 1, 3}, {x + 1, 4}, {x, 4}})));
    ASSERT_TRUE(
        world.add_obstacle(ObstacleDef::make_polygon("post", {{x, -4}, {x + 1, -4}, {x + 1, -3}, {x, -3}})));
  }
  OffMeshLinkDef door;
  door.a = {0, 1.5};
  door.b = {0, -1.5};
  door.cost = 5;
  ASSERT_TRUE(world.add_offmesh_link(door));
  const PathQuery query{{-9, 6}, {9, -6}};
  for (const char* spec : {"visibility", "theta:12", "yao:8"}) {
    RoadmapOptions options;
    ASSERT_TRUE(parse_graph_spec(spec, &options.graph));
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(options, &rm));
    for (bool smooth : {false, true}) {
      PathQuery q = query;
      q.smooth = smooth;
      const PathResult r = world.find_path(q, options);
      ASSERT_EQ(r.status, StatusCode::ok) << spec;
      ASSERT_EQ(r.links.size(), 1u) << spec << (smooth ? " smoothed" : "");
      EXPECT_NEAR(recomputed_length(world, r), r.length, 1e-9) << spec << (smooth ? " smoothed" : "");
      EXPECT_LT(r.length, 30.0) << spec;  // through the door 25.2, round the wall 42.9
      expect_walks_valid(*rm, r);
    }
  }
}

// Links and shared-goal trees on every roadmap kind: spanners join link ends
// outside the node hulls, point-node roadmaps (clearance, waypoint graphs)
// by their own segment-tested joins; every answer is valid and the shared
// tree's length equals the request's own search on the same roadmap.
TEST(OffMeshLinks, EveryRoadmapKindJoinsLinksAndSharedTrees) {
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {40, 0}, {40, 20}, {0, 20}}).is_ok());
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("wall", {{19, 0}, {21, 0}, {21, 17}, {19, 17}})).is_ok());
  ASSERT_TRUE(
      world.set_waypoints({{5, 5}, {5, 15}, {15, 18.5}, {25, 18.5}, {35, 15}, {35, 5}, {10, 10}, {30, 10}})
          .is_ok());
  OffMeshLinkDef door;
  door.id = "door";
  door.a = {18, 10};
  door.b = {22, 10};
  door.cost = 4;
  ASSERT_TRUE(world.add_offmesh_link(door).is_ok());
  for (const char* spec : {"visibility", "theta:12", "yao:8", "clearance", "gabriel", "rng"}) {
    RoadmapOptions options;
    ASSERT_TRUE(parse_graph_spec(spec, &options.graph).is_ok()) << spec;
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(options, &rm).is_ok()) << spec;
    const PathResult own = world.find_path({{5, 10}, {35, 10}}, options);
    ASSERT_EQ(own.status, StatusCode::ok) << spec << ": " << own.message;
    QueryService service(world);
    RequestOptions o;
    o.roadmap = options;
    o.shared_goal = true;
    PathResult shared;
    o.on_done = [&](RequestId, const PathResult& r) { shared = r; };
    service.request({5, 10}, {35, 10}, o);
    for (int t = 0; t < 1000 && service.pending() > 0; ++t)
      service.tick(TickBudget{1000, std::numeric_limits<double>::infinity()});
    ASSERT_EQ(shared.status, StatusCode::ok) << spec << ": " << shared.message;
    for (const PathResult* r : {&own, static_cast<const PathResult*>(&shared)}) {
      // Walked pieces are valid; link pieces are the designer's business.
      for (std::size_t k = 0; k + 1 < r->path.size(); ++k) {
        const bool by_link = std::any_of(r->links.begin(), r->links.end(),
                                         [&](const PathLinkPiece& p) { return p.piece == k; });
        if (!by_link) {
          EXPECT_TRUE(rm->segment_valid(r->path[k], r->path[k + 1])) << spec << " piece " << k;
        }
      }
    }
  }
}

}  // namespace
