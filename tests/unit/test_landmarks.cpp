// test_landmarks.cpp: the landmark tables against a brute-force twin, and
// A* with landmark bounds against A* without (same lengths, never more
// expansions than Dijkstra).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <string>

#include "cone_roadmap.h"
#include "landmarks.h"
#include "navcore/navcore.h"
#include "random_grid.h"
#include "roadmap_impl.h"

namespace navcore {
namespace {

GraphSpec graph_of(int which) {
  GraphSpec g;
  if (which == 1) {
    g.kind = GraphKind::theta;
    g.cones = 8;
  } else if (which == 2) {
    g.kind = GraphKind::yao;
    g.cones = 12;
  }
  return g;
}

// Each table entry is the landmark-to-node distance of a brute-force twin:
// the landmark's point joined to every node by exact segment tests (the
// query start's rule), then Floyd-Warshall over the roadmap's edges. On a
// visibility roadmap it is never below the geodesic distance find_path gives.
TEST(Landmarks, TablesEqualABruteForceShortestPath) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    for (int which = 0; which < 2; ++which) {
      const GridMap grid = test::random_grid(seed, 12, 30);
      NavWorld world(WorldDef{.landmarks = 4}), plain(WorldDef{.landmarks = 0});
      ASSERT_TRUE(world.set_grid(grid));
      ASSERT_TRUE(plain.set_grid(grid));
      RoadmapOptions options;
      options.graph = graph_of(which);
      std::shared_ptr<const Roadmap> rm;
      ASSERT_TRUE(world.roadmap(options, &rm));
      const auto& impl = rm->impl();
      ASSERT_TRUE(impl.landmarks);
      const detail::LandmarkTable& table = *impl.landmarks;
      EXPECT_EQ(rm->stats().landmarks, table.count);
      const detail::FreeSpace& fs = *impl.space;
      const auto locs = fs.locations();
      const std::size_t n = impl.node_point.size();
      const double inf = std::numeric_limits<double>::infinity();
      std::vector<double> d(n * n, inf);
      for (std::size_t v = 0; v < n; ++v) {
        d[v * n + v] = 0.0;
        for (std::uint32_t k = impl.offsets[v]; k < impl.offsets[v + 1]; ++k)
          d[v * n + impl.targets[k]] = std::min(d[v * n + impl.targets[k]], impl.lengths[k]);
      }
      for (std::size_t m = 0; m < n; ++m)
        for (std::size_t a = 0; a < n; ++a)
          for (std::size_t b = 0; b < n; ++b)
            d[a * n + b] = std::min(d[a * n + b], d[a * n + m] + d[m * n + b]);
      for (unsigned k = 0; k < table.count; ++k) {
        const std::uint32_t source = table.nodes[k];
        const detail::IPoint q = impl.node_point[source];
        const detail::PointContext cq = fs.classify(q);
        std::vector<double> expected(n, inf);
        expected[source] = 0.0;
        for (std::size_t w = 0; w < n; ++w) {
          const std::uint32_t loc = impl.node_location[w];
          const detail::IPoint dir = detail::sub(locs[loc].p, q);
          if (w == source || !fs.direction_free(cq, dir) || !fs.segment_interior_clear_naive(q, locs[loc].p))
            continue;
          const bool joins = which == 0 ? fs.passes_through(loc, dir)
                                        : detail::outside_hull(locs[loc], detail::IPoint{-dir.x, -dir.y});
          if (!joins) continue;
          const double first = detail::world_distance(q, locs[loc].p);
          for (std::size_t v = 0; v < n; ++v) expected[v] = std::min(expected[v], first + d[w * n + v]);
        }
        for (std::size_t v = 0; v < n; ++v) {
          const double got = table.distance[v * table.count + k];
          const std::string where = "seed " + std::to_string(seed) + " graph " + std::to_string(which) +
                                    " landmark " + std::to_string(k) + " node " + std::to_string(v);
          if (std::isinf(expected[v])) {
            EXPECT_TRUE(std::isinf(got)) << where;
            continue;
          }
          EXPECT_NEAR(got, expected[v], 1e-9 * (1 + expected[v])) << where;
          if (which == 0) {
            PathQuery query;
            query.start = impl.node_world[source];
            query.goal = impl.node_world[v];
            const PathResult r = plain.find_path(query, options);
            ASSERT_EQ(r.status, StatusCode::ok) << where;
            EXPECT_GE(got, r.length - 1e-9 * (1 + r.length)) << where;
          }
        }
      }
    }
  }
}

// A* with landmark bounds returns the lengths of A* without them, on the
// visibility graph and on spanners, and expands no more than Dijkstra.
TEST(Landmarks, SearchLengthsEqualTheEuclideanSearch) {
  std::mt19937 rng(7);
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const GridMap grid = test::random_grid(seed, 24, 35);
    for (int which = 0; which < 3; ++which) {
      NavWorld with_landmarks(WorldDef{.landmarks = 6}), plain(WorldDef{.landmarks = 0});
      ASSERT_TRUE(with_landmarks.set_grid(grid));
      ASSERT_TRUE(plain.set_grid(grid));
      RoadmapOptions options;
      options.graph = graph_of(which);
      for (int i = 0; i < 40; ++i) {
        PathQuery q;
        q.start = {static_cast<double>(rng() % 25), static_cast<double>(rng() % 25)};
        q.goal = {static_cast<double>(rng() % 25), static_cast<double>(rng() % 25)};
        const PathResult a = with_landmarks.find_path(q, options);
        const PathResult b = plain.find_path(q, options);
        ASSERT_EQ(a.status, b.status) << "seed " << seed << " graph " << which << " query " << i;
        if (a.status != StatusCode::ok) continue;
        EXPECT_NEAR(a.length, b.length, 1e-9 * (1 + b.length))
            << "seed " << seed << " graph " << which << " query " << i << " from (" << q.start.x << ", "
            << q.start.y << ") to (" << q.goal.x << ", " << q.goal.y << ")";
        q.algorithm = SearchAlgorithm::dijkstra;
        const PathResult c = plain.find_path(q, options);
        EXPECT_LE(a.expanded, c.expanded + 1) << "seed " << seed << " graph " << which << " query " << i;
      }
    }
  }
}

// After incremental updates the repaired potentials stay 1-Lipschitz on every
// edge of the new roadmap (what admissibility needs, landmarks.h), and A*
// with them returns the lengths of a world without landmarks.
TEST(Landmarks, RepairedPotentialsStayValidThroughEdits) {
  std::mt19937 rng(23);
  auto obstacle = [&]() {
    const double x = static_cast<double>(rng() % 30), y = static_cast<double>(rng() % 30);
    const double w = 1.0 + static_cast<double>(rng() % 6), h = 1.0 + static_cast<double>(rng() % 6);
    return ObstacleDef::make_polygon("box", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}});
  };
  int repaired = 0;
  for (int scene = 0; scene < 8; ++scene) {
    NavWorld world(WorldDef{.landmarks = 5}), plain(WorldDef{.landmarks = 0});
    world.set_boundary({{0, 0}, {36, 0}, {36, 36}, {0, 36}});
    plain.set_boundary({{0, 0}, {36, 0}, {36, 36}, {0, 36}});
    std::vector<ObstacleId> live, plain_live;
    // The same new obstacle in both worlds.
    auto add_to_both = [&]() {
      const ObstacleDef o = obstacle();
      ObstacleId a, b;
      const bool added = world.add_obstacle(o, &a).is_ok() && plain.add_obstacle(o, &b).is_ok();
      live.push_back(a);
      plain_live.push_back(b);
      return added;
    };
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(add_to_both());
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm));
    for (int step = 0; step < 12; ++step) {
      const std::size_t i = rng() % live.size();
      switch (rng() % 3) {
        case 0: {  // remove
          ASSERT_TRUE(world.remove_obstacle(live[i]));
          ASSERT_TRUE(plain.remove_obstacle(plain_live[i]));
          live.erase(live.begin() + static_cast<std::ptrdiff_t>(i));
          plain_live.erase(plain_live.begin() + static_cast<std::ptrdiff_t>(i));
          if (live.empty()) {
            ASSERT_TRUE(add_to_both());
          }
          break;
        }
        case 1: {  // move
          const ObstacleDef o = obstacle();
          ASSERT_TRUE(world.move_obstacle(live[i], o));
          ASSERT_TRUE(plain.move_obstacle(plain_live[i], o));
          break;
        }
        default:  // add
          ASSERT_TRUE(add_to_both());
      }
      ASSERT_TRUE(world.roadmap({}, &rm));
      const auto& impl = rm->impl();
      ASSERT_TRUE(impl.landmarks);
      const detail::LandmarkTable& table = *impl.landmarks;
      if (rm->stats().incremental) {
        EXPECT_GT(table.repairs, 0u);
        ++repaired;
      }
      for (std::size_t u = 0; u < impl.node_point.size(); ++u) {
        for (std::uint32_t e = impl.offsets[u]; e < impl.offsets[u + 1]; ++e) {
          for (unsigned k = 0; k < table.count; ++k) {
            const double pu = table.distance[u * table.count + k];
            const double pw = table.distance[impl.targets[e] * table.count + k];
            if (std::isinf(pu) || std::isinf(pw)) {
              EXPECT_EQ(std::isinf(pu), std::isinf(pw)) << "scene " << scene << " step " << step;
              continue;
            }
            EXPECT_LE(std::abs(pu - pw), impl.lengths[e] * (1 + 1e-12))
                << "scene " << scene << " step " << step;
          }
        }
      }
      for (int q = 0; q < 30; ++q) {
        PathQuery query;
        query.start = {0.5 + static_cast<double>(rng() % 35), 0.5 + static_cast<double>(rng() % 35)};
        query.goal = {0.5 + static_cast<double>(rng() % 35), 0.5 + static_cast<double>(rng() % 35)};
        const PathResult a = world.find_path(query, {});
        const PathResult b = plain.find_path(query, {});
        ASSERT_EQ(a.status, b.status) << "scene " << scene << " step " << step << " query " << q;
        if (a.status == StatusCode::ok) {
          EXPECT_NEAR(a.length, b.length, 1e-9 * (1 + b.length)) << "scene " << scene << " step " << step;
        }
      }
    }
  }
  EXPECT_GT(repaired, 40);  // the edits went through the incremental path
}

// The repair after an update looks for violated edges only in the rows the
// update rebuilt. Checked here: every other row holds the same edges as the
// previous roadmap's row of the node at the same point (the invariant the
// repair relies on), and the repaired table equals, bit for bit, a repair
// that looks at every row.
TEST(Landmarks, LocalRepairEqualsARepairOverEveryRow) {
  std::mt19937 rng(29);
  auto obstacle = [&]() {
    const double x = static_cast<double>(rng() % 30), y = static_cast<double>(rng() % 30);
    const double w = 0.5 + 0.5 * static_cast<double>(rng() % 4),
                 h = 0.5 + 0.5 * static_cast<double>(rng() % 4);
    return ObstacleDef::make_polygon("box", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}});
  };
  int compared = 0, local = 0;
  for (int which = 0; which < 2; ++which) {
    RoadmapOptions options;
    options.graph = graph_of(which);
    for (int scene = 0; scene < 3; ++scene) {
      NavWorld world(WorldDef{.landmarks = 6});
      world.set_boundary({{0, 0}, {36, 0}, {36, 36}, {0, 36}});
      std::vector<ObstacleId> live;
      for (int i = 0; i < 24; ++i) {
        ObstacleId id;
        ASSERT_TRUE(world.add_obstacle(obstacle(), &id));
        live.push_back(id);
      }
      std::shared_ptr<const Roadmap> previous;
      ASSERT_TRUE(world.roadmap(options, &previous));
      for (int step = 0; step < 10; ++step) {
        const std::size_t i = rng() % live.size();
        if (rng() % 2 == 0) {
          ASSERT_TRUE(world.move_obstacle(live[i], obstacle()));
        } else {
          ASSERT_TRUE(world.remove_obstacle(live[i]));
          ObstacleId id;
          ASSERT_TRUE(world.add_obstacle(obstacle(), &id));
          live[i] = id;
        }
        std::shared_ptr<const Roadmap> rm;
        ASSERT_TRUE(world.roadmap(options, &rm));
        const auto& now = rm->impl();
        const auto& before = previous->impl();
        if (rm->stats().incremental) {
          ASSERT_TRUE(now.landmarks);
          std::vector<std::uint8_t> rebuilt(now.node_point.size(), 0);
          for (std::uint32_t u : now.rebuilt_rows) rebuilt[u] = 1;
          std::map<std::pair<std::int64_t, std::int64_t>, std::uint32_t> old_node;
          for (std::uint32_t v = 0; v < before.node_point.size(); ++v)
            old_node[{before.node_point[v].x, before.node_point[v].y}] = v;
          auto row_points = [](const Roadmap::Impl& r, std::uint32_t u) {
            std::vector<std::pair<std::int64_t, std::int64_t>> pts;
            for (std::uint32_t e = r.offsets[u]; e < r.offsets[u + 1]; ++e)
              pts.push_back({r.node_point[r.targets[e]].x, r.node_point[r.targets[e]].y});
            std::sort(pts.begin(), pts.end());
            return pts;
          };
          for (std::uint32_t u = 0; u < now.node_point.size(); ++u) {
            if (rebuilt[u]) continue;
            const auto it = old_node.find({now.node_point[u].x, now.node_point[u].y});
            ASSERT_NE(it, old_node.end()) << "a new node's row was not rebuilt";
            EXPECT_EQ(row_points(now, u), row_points(before, it->second))
                << "graph " << which << " scene " << scene << " step " << step << " node " << u;
          }
          Roadmap::Impl everywhere = now;
          everywhere.rebuilt_rows.resize(now.node_point.size());
          std::iota(everywhere.rebuilt_rows.begin(), everywhere.rebuilt_rows.end(), 0u);
          detail::repair_landmarks(before, everywhere);
          ASSERT_TRUE(everywhere.landmarks);
          EXPECT_EQ(everywhere.landmarks->distance, now.landmarks->distance)
              << "graph " << which << " scene " << scene << " step " << step;
          ++compared;
          if (now.rebuilt_rows.size() < now.node_point.size()) ++local;
        }
        previous = rm;
      }
    }
  }
  EXPECT_GT(compared, 40);
  EXPECT_GT(local, compared * 3 / 4);  // most updates kept rows: the local path was exercised
}

}  // namespace
}  // namespace navcore
