// Incremental roadmaps (incremental.h) against rebuilds: random runs of
// obstacle edits (adds, removes, moves, batches; overlapping, touching,
// merging and splitting obstacles; with and without an agent radius, a
// boundary, a grid layer). After every step the world's roadmap, carried
// over from the previous one, must equal
//  - build_roadmap over the same free space, array for array (nodes, rows in
//    their order, lengths, sides), and
//  - the roadmap of a fresh world holding the same obstacles (nodes and edges
//    as point sets), built from nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "incremental.h"
#include "navcore/cone_spanner.h"
#include "navcore/query_service.h"
#include "navcore/world.h"
#include "roadmap_impl.h"

namespace {

using namespace navcore;
using namespace navcore::detail;

struct Setup {
  double radius = 0.0;
  bool boundary = false;
  bool grid = false;
  unsigned grid_density = 12;  // percent of blocked cells
  const char* graph = "visibility";
  BuildMethod method = BuildMethod::expansion;
};

RoadmapOptions options_of(const Setup& setup) {
  RoadmapOptions options;
  options.radius = setup.radius;
  options.method = setup.method;
  EXPECT_TRUE(parse_graph_spec(setup.graph, &options.graph).is_ok()) << setup.graph;
  return options;
}

GridMap random_grid(std::mt19937& rng, unsigned density = 12) {
  GridMap g;
  g.width = 12 + static_cast<int>(rng() % 8);
  g.height = 12 + static_cast<int>(rng() % 8);
  g.cell_size = 2.0;
  g.blocked.resize(static_cast<std::size_t>(g.width * g.height));
  for (auto& c : g.blocked) c = (rng() % 100) < density ? 1 : 0;
  return g;
}

// Obstacles on a coarse lattice (so that edges overlap, touch and meet
// corners exactly) or anywhere; rectangles, triangles, circles, and now and
// then a polygon with a hole.
ObstacleDef random_obstacle(std::mt19937& rng) {
  std::uniform_int_distribution<int> cell(0, 18), extent(1, 6);
  std::uniform_real_distribution<double> any(0.0, 36.0), size(0.5, 6.0);
  const bool lattice = rng() % 3 != 0;
  const double x = lattice ? 2.0 * cell(rng) : any(rng), y = lattice ? 2.0 * cell(rng) : any(rng);
  switch (rng() % 6) {
    case 0:
    case 1:
    case 2: {
      const double w = lattice ? 2.0 * extent(rng) : size(rng), h = lattice ? 2.0 * extent(rng) : size(rng);
      return ObstacleDef::make_polygon("rect", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}});
    }
    case 3:
      return ObstacleDef::make_polygon("tri", {{x, y}, {x + size(rng), y + 1.0}, {x + 1.0, y + size(rng)}});
    case 4:
      return ObstacleDef::make_circle("disc", {x, y}, 0.5 + size(rng) / 4.0);
    default: {
      const double w = 2.0 * extent(rng) + 4.0;
      ObstacleDef d = ObstacleDef::make_polygon("ring", {{x, y}, {x + w, y}, {x + w, y + w}, {x, y + w}});
      d.holes.push_back({{x + 1, y + 1}, {x + 1, y + w - 1}, {x + w - 1, y + w - 1}, {x + w - 1, y + 1}});
      return d;
    }
  }
}

void apply_setup(NavWorld& world, const Setup& setup, const std::optional<GridMap>& grid) {
  if (setup.boundary) {
    ASSERT_TRUE(world.set_boundary({{-3, -3}, {43, -3}, {43, 43}, {-3, 43}}).is_ok());
  }
  if (grid) {
    ASSERT_TRUE(world.set_grid(*grid).is_ok());
  }
}

std::set<std::pair<std::pair<i64, i64>, std::pair<i64, i64>>> edge_points(const Roadmap::Impl& rm) {
  std::set<std::pair<std::pair<i64, i64>, std::pair<i64, i64>>> out;
  for (std::uint32_t u = 0; u + 1 < rm.offsets.size(); ++u) {
    for (std::uint32_t k = rm.offsets[u]; k < rm.offsets[u + 1]; ++k) {
      const IPoint a = rm.node_point[u], b = rm.node_point[rm.targets[k]];
      if (a < b) out.insert({{a.x, a.y}, {b.x, b.y}});
    }
  }
  return out;
}

void expect_equal_arrays(const Roadmap::Impl& got, const Roadmap::Impl& want, const std::string& what) {
  ASSERT_EQ(got.node_point, want.node_point) << what;
  ASSERT_EQ(got.offsets, want.offsets) << what;
  ASSERT_EQ(got.targets, want.targets) << what;
  ASSERT_EQ(got.lengths, want.lengths) << what;
  ASSERT_EQ(got.depart_side, want.depart_side) << what;
  ASSERT_EQ(got.arrive_side, want.arrive_side) << what;
  ASSERT_EQ(got.location_node, want.location_node) << what;
  ASSERT_EQ(got.cone_choice, want.cone_choice) << what;
  ASSERT_EQ(got.cone_reach2, want.cone_reach2) << what;
  ASSERT_EQ(got.taut_pruning, want.taut_pruning) << what;
  ASSERT_EQ(got.stats.edges, want.stats.edges) << what;
}

// Checks the world's current roadmap against both references.
// `expect_incremental`: the previous roadmap had a triangulation, so this one
// must have been carried over from it if it has one too.
void check_step(NavWorld& world, const Setup& setup, const std::optional<GridMap>& grid,
                bool expect_incremental, const std::string& what) {
  const RoadmapOptions options = options_of(setup);
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap(options, &rm).is_ok()) << what;
  if (expect_incremental && rm->impl().space->mesh() != nullptr) {
    ASSERT_TRUE(rm->stats().incremental) << what;
  }
  std::unique_ptr<Roadmap::Impl> rebuilt;
  ASSERT_TRUE(build_roadmap(rm->impl().space, options, world.version(), 1, &rebuilt).is_ok());
  expect_equal_arrays(rm->impl(), *rebuilt, what + " (same free space)");
  if (::testing::Test::HasFatalFailure()) return;

  NavWorld fresh(world.def());
  apply_setup(fresh, setup, grid);
  for (ObstacleId id : world.obstacle_ids()) ASSERT_TRUE(fresh.add_obstacle(*world.obstacle(id)).is_ok());
  std::shared_ptr<const Roadmap> ref;
  ASSERT_TRUE(fresh.roadmap(options, &ref).is_ok());
  ASSERT_EQ(rm->impl().node_point, ref->impl().node_point) << what << " (fresh world)";
  ASSERT_EQ(edge_points(rm->impl()), edge_points(ref->impl())) << what << " (fresh world)";
}

// One random obstacle added to the world (its handle joins `live`), or one
// of `live` removed.
void add_random_obstacle(NavWorld& world, std::mt19937& rng, std::vector<ObstacleId>& live) {
  ObstacleId id;
  ASSERT_TRUE(world.add_obstacle(random_obstacle(rng), &id).is_ok());
  live.push_back(id);
}
void remove_random_obstacle(NavWorld& world, std::mt19937& rng, std::vector<ObstacleId>& live) {
  const std::size_t k = rng() % live.size();
  ASSERT_TRUE(world.remove_obstacle(live[k]).is_ok());
  live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
}

void run_sequences(std::uint32_t seed, int sequences, int steps, const Setup& base) {
  std::mt19937 rng(seed);
  for (int s = 0; s < sequences; ++s) {
    Setup setup = base;
    std::optional<GridMap> grid;
    if (setup.grid) grid = random_grid(rng, setup.grid_density);
    WorldDef def;
    def.build_threads = 1 + (s % 2);
    // Coarser round joins and circles: fewer corners, same logic, faster test.
    def.arc_tolerance = 0.02;
    def.circle_tolerance = 0.02;
    NavWorld world(def);
    apply_setup(world, setup, grid);
    std::vector<ObstacleId> live;
    for (int k = 0; k < 3; ++k) {
      ObstacleId id;
      ASSERT_TRUE(world.add_obstacle(random_obstacle(rng), &id).is_ok());
      live.push_back(id);
    }
    const std::string name = std::string(setup.graph) + " seed " + std::to_string(seed);
    check_step(world, setup, grid, false, name + " sequence " + std::to_string(s));
    if (::testing::Test::HasFatalFailure()) return;
    auto has_mesh = [&]() {
      std::shared_ptr<const Roadmap> rm;
      return world.roadmap(options_of(setup), &rm).is_ok() && rm->impl().space->mesh() != nullptr;
    };
    for (int step = 0; step < steps; ++step) {
      const bool had_mesh = has_mesh();
      const std::string what = name + " sequence " + std::to_string(s) + " step " + std::to_string(step);
      const auto roll = rng() % 10;
      if (roll < 3 || live.empty()) {
        add_random_obstacle(world, rng, live);
      } else if (roll < 5) {
        remove_random_obstacle(world, rng, live);
      } else if (roll < 8) {
        const std::size_t k = rng() % live.size();
        // A small push (stays merged with its neighbours, or splits off) or a jump.
        ObstacleDef moved = *world.obstacle(live[k]);
        if (rng() % 2 == 0) {
          const double dx = 0.5 * static_cast<double>(static_cast<int>(rng() % 5) - 2);
          const double dy = 0.5 * static_cast<double>(static_cast<int>(rng() % 5) - 2);
          moved.center = {moved.center.x + dx, moved.center.y + dy};
          for (auto& p : moved.polygon) p = {p.x + dx, p.y + dy};
          for (auto& h : moved.holes)
            for (auto& p : h) p = {p.x + dx, p.y + dy};
        } else {
          moved = random_obstacle(rng);
        }
        ASSERT_TRUE(world.move_obstacle(live[k], moved).is_ok());
      } else {
        // A batch: several edits in one commit.
        std::vector<ObstacleChange> batch;
        batch.push_back(ObstacleChange::add(random_obstacle(rng)));
        const std::size_t k = rng() % live.size();
        batch.push_back(ObstacleChange::move(live[k], random_obstacle(rng)));
        if (live.size() > 1) {
          const std::size_t r = (k + 1) % live.size();
          batch.push_back(ObstacleChange::remove(live[r]));
        }
        const std::uint64_t before = world.version();
        std::vector<ObstacleId> added;
        ASSERT_TRUE(world.apply_changes(batch, &added).is_ok()) << what;
        ASSERT_EQ(world.version(), before + 1) << what;
        ASSERT_EQ(added.size(), 1u);
        if (batch.size() == 3) {
          live.erase(std::find(live.begin(), live.end(), batch[2].id));
        }
        live.push_back(added[0]);
      }
      check_step(world, setup, grid, had_mesh, what);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(Incremental, PolygonEditsEqualRebuilds) { run_sequences(11, 120, 10, {}); }
TEST(Incremental, BoundedPolygonEditsEqualRebuilds) { run_sequences(12, 80, 10, {0.0, true, false}); }
TEST(Incremental, InflatedEditsEqualRebuilds) { run_sequences(13, 80, 10, {0.4, false, false}); }
TEST(Incremental, GridLayerEditsEqualRebuilds) { run_sequences(14, 80, 10, {0.0, false, true}); }
TEST(Incremental, DenseGridLayerEditsEqualRebuilds) { run_sequences(16, 40, 10, {0.0, false, true, 45}); }
TEST(Incremental, InflatedGridLayerEditsEqualRebuilds) { run_sequences(15, 60, 10, {0.3, false, true}); }

// A dropped roadmap's adjacency arrays serve the next update
// (recycle_adjacency): removing an obstacle and adding it back gives the
// first roadmap's size again, and the update takes the first roadmap's
// arrays, dropped when the second replaced it. The randomized runs above
// hold updates equal to rebuilds with arrays taken from the pool.
// Several edits between two roadmap requests: after additions only, the
// update takes the free space as shrunk and skips the looks from nodes whose
// edges the change does not touch; one remove or move among them (alone, or
// in a batch of additions) must turn that off. Held to rebuilds as above.
TEST(Incremental, EditsBetweenRoadmapsEqualRebuilds) {
  for (const char* graph : {"visibility", "theta:8"}) {
    std::mt19937 rng(77);
    for (int s = 0; s < 24; ++s) {
      ::Setup setup;
      setup.graph = graph;
      setup.boundary = s % 3 == 0;
      NavWorld world;
      apply_setup(world, setup, std::nullopt);
      std::vector<ObstacleId> live;
      for (int k = 0; k < 4; ++k) add_random_obstacle(world, rng, live);
      const std::string name = std::string(graph) + " sequence " + std::to_string(s);
      check_step(world, setup, std::nullopt, false, name);
      if (::testing::Test::HasFatalFailure()) return;
      for (int step = 0; step < 8; ++step) {
        const int edits = 1 + static_cast<int>(rng() % 3);
        for (int e = 0; e < edits; ++e) {
          const auto roll = rng() % 8;
          if (roll < 4 || live.size() < 2) {
            add_random_obstacle(world, rng, live);
          } else if (roll < 5) {
            remove_random_obstacle(world, rng, live);
          } else if (roll < 6) {
            ASSERT_TRUE(world.move_obstacle(live[rng() % live.size()], random_obstacle(rng)).is_ok());
          } else {
            std::vector<ObstacleChange> batch{ObstacleChange::add(random_obstacle(rng))};
            const std::size_t k = rng() % live.size();
            if (roll == 7) batch.push_back(ObstacleChange::remove(live[k]));
            std::vector<ObstacleId> added;
            ASSERT_TRUE(world.apply_changes(batch, &added).is_ok());
            if (roll == 7) live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
            live.push_back(added[0]);
          }
        }
        check_step(world, setup, std::nullopt, true, name + " step " + std::to_string(step));
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

// An obstacle that blocks nothing (a square whose hole is all of it), moved
// away, frees nothing. It used to leave an inverted box at the ends of the
// coordinate range in the world's growth log, and the update's cone towards
// it overflowed for nodes at negative coordinates (found by fuzz_world; the
// sanitizer build of this test stops on the overflow).
TEST(Incremental, MovingAnObstacleThatBlocksNothingEqualsRebuild) {
  for (const char* graph : {"visibility", "theta:8"}) {
    ::Setup setup;
    setup.graph = graph;
    NavWorld world;
    ASSERT_TRUE(
        world.add_obstacle(ObstacleDef::make_polygon("wall", {{-5, -3}, {-1, -3}, {-1, -2}, {-5, -2}})));
    ObstacleDef nothing = ObstacleDef::make_polygon("nothing", {{2, 2}, {4, 2}, {4, 4}, {2, 4}});
    nothing.holes.push_back({{2, 2}, {2, 4}, {4, 4}, {4, 2}});
    ObstacleId id;
    ASSERT_TRUE(world.add_obstacle(nothing, &id));
    check_step(world, setup, std::nullopt, false, std::string(graph) + " before");
    if (::testing::Test::HasFatalFailure()) return;
    ASSERT_TRUE(world.move_obstacle(id, ObstacleDef::make_circle("disc", {3, 3}, 1.0)));
    check_step(world, setup, std::nullopt, true, std::string(graph) + " after the move");
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// The world remembers where obstacles freed space for a bounded number of
// changes: a wall moved away, then more than that many small moves, and the
// next roadmap must still see through where the wall was.
TEST(Incremental, UpdateAfterTheGrowthLogOverflowedEqualsRebuild) {
  ::Setup setup;
  NavWorld world;
  apply_setup(world, setup, std::nullopt);
  ObstacleId wall, crate;
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("wall", {{10, 2}, {12, 2}, {12, 30}, {10, 30}}), &wall)
          .is_ok());
  for (double y : {6.0, 16.0, 26.0}) {
    ASSERT_TRUE(
        world.add_obstacle(ObstacleDef::make_polygon("left", {{4, y}, {6, y}, {6, y + 2}, {4, y + 2}}))
            .is_ok());
    ASSERT_TRUE(
        world.add_obstacle(ObstacleDef::make_polygon("right", {{18, y}, {20, y}, {20, y + 2}, {18, y + 2}}))
            .is_ok());
  }
  auto crate_at = [](double x) {
    return ObstacleDef::make_polygon("crate", {{x, 34}, {x + 1, 34}, {x + 1, 35}, {x, 35}});
  };
  ASSERT_TRUE(world.add_obstacle(crate_at(30), &crate).is_ok());
  check_step(world, setup, std::nullopt, false, "before");
  if (::testing::Test::HasFatalFailure()) return;
  ASSERT_TRUE(
      world.move_obstacle(wall, ObstacleDef::make_polygon("wall", {{34, 2}, {35, 2}, {35, 3}, {34, 3}}))
          .is_ok());
  for (int i = 0; i < 1500; ++i)
    ASSERT_TRUE(world.move_obstacle(crate, crate_at(30 + 0.001 * (i % 2))).is_ok());
  check_step(world, setup, std::nullopt, true, "after 1501 moves");
}

TEST(Incremental, DroppedRoadmapsArraysServeTheNextUpdate) {
  for (const char* graph : {"visibility", "theta:8"}) {
    ::Setup setup;
    setup.graph = graph;
    const RoadmapOptions options = options_of(setup);
    std::mt19937 rng(77);
    NavWorld world;
    GridMap grid;
    grid.width = grid.height = 40;
    grid.blocked.resize(40 * 40);
    for (auto& c : grid.blocked) c = rng() % 100 < 15 ? 1 : 0;
    grid.blocked[7 * 40 + 7] = 0;  // the crate's cell
    ASSERT_TRUE(world.set_grid(grid).is_ok());
    const ObstacleDef crate =
        ObstacleDef::make_polygon("crate", {{7.1, 7.1}, {7.9, 7.1}, {7.9, 7.9}, {7.1, 7.9}});
    ObstacleId id;
    ASSERT_TRUE(world.add_obstacle(crate, &id).is_ok());
    const void* first_targets = nullptr;
    std::size_t first_entries = 0;
    {
      std::shared_ptr<const Roadmap> rm;
      ASSERT_TRUE(world.roadmap(options, &rm).is_ok());
      first_targets = rm->impl().targets.data();
      first_entries = rm->impl().targets.size();
      ASSERT_GT(first_entries, 4096u) << graph;  // big enough to be kept
    }
    ASSERT_TRUE(world.remove_obstacle(id).is_ok());
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(options, &rm).is_ok());  // drops the first roadmap
    ASSERT_TRUE(world.add_obstacle(crate, &id).is_ok());
    ASSERT_TRUE(world.roadmap(options, &rm).is_ok());
    ASSERT_TRUE(rm->stats().incremental) << graph;
    EXPECT_EQ(rm->impl().targets.size(), first_entries) << graph;
    EXPECT_EQ(static_cast<const void*>(rm->impl().targets.data()), first_targets) << graph;
    std::unique_ptr<Roadmap::Impl> rebuilt;
    ASSERT_TRUE(build_roadmap(rm->impl().space, options, world.version(), 1, &rebuilt).is_ok());
    expect_equal_arrays(rm->impl(), *rebuilt, graph);
  }
}

// Θ / Yao roadmaps carried over (incremental_cone.cpp): the cone choices,
// node for node and cone for cone, and the rows equal a rebuild's after
// every edit, for few cones (wide, up to 72 degrees: regions reach far
// sideways) and many, Θ and Yao.
void run_cone_sequences(std::uint32_t seed, int sequences, const Setup& base) {
  for (const char* graph : {"theta:5", "theta:8", "theta:12", "yao:5", "yao:8", "yao:12"}) {
    Setup setup = base;
    setup.graph = graph;
    run_sequences(seed++, sequences, 10, setup);
    if (::testing::Test::HasFatalFailure()) return;
  }
}
TEST(Incremental, ConePolygonEditsEqualRebuilds) { run_cone_sequences(21, 20, {}); }
TEST(Incremental, ConeBoundedEditsEqualRebuilds) { run_cone_sequences(31, 12, {0.0, true, false}); }
TEST(Incremental, ConeInflatedEditsEqualRebuilds) { run_cone_sequences(41, 12, {0.4, false, false}); }
TEST(Incremental, ConeGridLayerEditsEqualRebuilds) { run_cone_sequences(51, 12, {0.0, false, true}); }
// The other builders re-search the cones a change reaches with their own
// visibility (no window pruning): the same roadmaps.
TEST(Incremental, ConeSweepAndNaiveBuildersEditsEqualRebuilds) {
  for (BuildMethod method : {BuildMethod::sweep, BuildMethod::naive}) {
    for (const char* graph : {"theta:8", "yao:5"}) {
      ::Setup setup;
      setup.graph = graph;
      setup.method = method;
      run_sequences(71, 6, 8, setup);
      if (HasFatalFailure()) return;
    }
  }
}
// Four cones: bisectors at 45 degrees, so lattice obstacles tie on Θ's key
// (and on Yao's distance) all the time; the tie-break must pick as before.
TEST(Incremental, ConeTiesOnLatticesEqualRebuilds) {
  for (const char* graph : {"theta:4", "yao:4"}) {
    ::Setup setup{0.0, false, true};
    setup.graph = graph;
    run_sequences(81, 30, 10, setup);
    if (HasFatalFailure()) return;
  }
}
TEST(Incremental, ConeDenseGridLayerEditsEqualRebuilds) { run_cone_sequences(61, 8, {0.0, false, true, 45}); }

// The local union of a grid and obstacles (grid_union.h) against the global
// one: the same world with the grid's rectangle given as an explicit
// boundary takes the global path (union, then the outline minus it).
TEST(Incremental, LocalGridUnionEqualsTheGlobalUnion) {
  std::mt19937 rng(77);
  for (int iter = 0; iter < 200; ++iter) {
    // Dense grids too: blocks with rooms inside them, rooms in those, pinches.
    const GridMap grid = random_grid(rng, iter % 2 == 0 ? 12u : 45u);
    NavWorld local, global;
    ASSERT_TRUE(local.set_grid(grid).is_ok());
    ASSERT_TRUE(global.set_grid(grid).is_ok());
    const double w = grid.width * grid.cell_size, h = grid.height * grid.cell_size;
    ASSERT_TRUE(global.set_boundary({{0, 0}, {w, 0}, {w, h}, {0, h}}).is_ok());
    const int count = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < count; ++k) {
      ObstacleDef o = random_obstacle(rng);
      if (k == 0 && iter % 4 == 0)
        o = ObstacleDef::make_polygon("out", {{-5, 10}, {3, 10}, {3, 12}, {-5, 12}});
      if (k == 0 && iter % 4 == 1) o = ObstacleDef::make_circle("far", {w + 20, h + 20}, 2);
      ASSERT_TRUE(local.add_obstacle(o).is_ok());
      ASSERT_TRUE(global.add_obstacle(o).is_ok());
    }
    std::shared_ptr<const Roadmap> a, b;
    ASSERT_TRUE(local.roadmap({}, &a).is_ok());
    ASSERT_TRUE(global.roadmap({}, &b).is_ok());
    ASSERT_EQ(a->impl().node_point, b->impl().node_point) << "iteration " << iter;
    ASSERT_EQ(edge_points(a->impl()), edge_points(b->impl())) << "iteration " << iter;
  }
}

// Θ / Yao roadmaps are rebuilt on the (incrementally made) free space: after
// edits they equal those of a fresh world.
TEST(Incremental, ConeRoadmapsAfterEditsEqualFreshWorlds) {
  std::mt19937 rng(91);
  for (int s = 0; s < 20; ++s) {
    // Every other scene has a grid layer (a plain flag and value: GCC 12
    // warns falsely about std::optional<GridMap> here).
    const bool has_grid = s % 2 == 0;
    const GridMap grid = has_grid ? random_grid(rng) : GridMap{};
    NavWorld world;
    if (has_grid) {
      ASSERT_TRUE(world.set_grid(grid).is_ok());
    }
    std::vector<ObstacleId> live;
    for (int step = 0; step < 6; ++step) {
      if (live.empty() || rng() % 3 != 0) {
        ObstacleId id;
        ASSERT_TRUE(world.add_obstacle(random_obstacle(rng), &id).is_ok());
        live.push_back(id);
      } else {
        ASSERT_TRUE(world.move_obstacle(live[rng() % live.size()], random_obstacle(rng)).is_ok());
      }
      for (const char* spec : {"theta:8", "yao:6"}) {
        RoadmapOptions options;
        ASSERT_TRUE(parse_graph_spec(spec, &options.graph).is_ok());
        std::shared_ptr<const Roadmap> rm, ref;
        ASSERT_TRUE(world.roadmap(options, &rm).is_ok());
        NavWorld fresh;
        if (has_grid) {
          ASSERT_TRUE(fresh.set_grid(grid).is_ok());
        }
        for (ObstacleId id : world.obstacle_ids())
          ASSERT_TRUE(fresh.add_obstacle(*world.obstacle(id)).is_ok());
        ASSERT_TRUE(fresh.roadmap(options, &ref).is_ok());
        ASSERT_EQ(rm->impl().node_point, ref->impl().node_point)
            << spec << " scene " << s << " step " << step;
        ASSERT_EQ(edge_points(rm->impl()), edge_points(ref->impl()))
            << spec << " scene " << s << " step " << step;
      }
    }
  }
}

// Requests in flight while obstacles come, go and move (single edits and
// batches between ticks): every result is reported on the roadmap of the
// world as it stands, valid there and as long as a fresh search, so no path
// through a new obstacle is ever returned.
TEST(Incremental, QueryServiceResultsFollowEdits) {
  std::mt19937 rng(5);
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(rng)).is_ok());
  std::vector<ObstacleId> live;
  for (int k = 0; k < 4; ++k) {
    ObstacleId id;
    ASSERT_TRUE(world.add_obstacle(random_obstacle(rng), &id).is_ok());
    live.push_back(id);
  }
  QueryService service(world);
  std::uniform_real_distribution<double> coord(0.0, 38.0);
  std::vector<RequestId> open;
  int checked = 0;
  for (int tick = 0; tick < 120; ++tick) {
    while (open.size() < 6)
      open.push_back(service.request({coord(rng), coord(rng)}, {coord(rng), coord(rng)}));
    if (tick % 3 == 1) {
      std::vector<ObstacleChange> batch{
          ObstacleChange::move(live[rng() % live.size()], random_obstacle(rng))};
      if (rng() % 2 == 0) batch.push_back(ObstacleChange::add(random_obstacle(rng)));
      std::vector<ObstacleId> added;
      ASSERT_TRUE(world.apply_changes(batch, &added).is_ok());
      live.insert(live.end(), added.begin(), added.end());
    } else if (tick % 7 == 3 && live.size() > 2) {
      const std::size_t k = rng() % live.size();
      ASSERT_TRUE(world.remove_obstacle(live[k]).is_ok());
      live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
    }
    service.tick(TickBudget{40});
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
    for (std::size_t i = 0; i < open.size();) {
      const PathResult* r = service.result(open[i]);
      if (r == nullptr) {
        ++i;
        continue;
      }
      EXPECT_EQ(r->roadmap_version, world.version());
      if (r->status == StatusCode::ok) {
        EXPECT_TRUE(rm->path_valid(r->path)) << "tick " << tick;
        const PathResult fresh = world.find_path({r->start_used, r->goal_used});
        EXPECT_NEAR(r->length, fresh.length, 1e-9) << "tick " << tick;
        ++checked;
      }
      service.release(open[i]);
      open.erase(open.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(Incremental, OldRoadmapStaysAsItWas) {
  NavWorld world;
  ObstacleId wall;
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("a", {{0, 0}, {2, 0}, {2, 2}, {0, 2}})).is_ok());
  std::shared_ptr<const Roadmap> before;
  ASSERT_TRUE(world.roadmap({}, &before).is_ok());
  const auto edges_before = before->edge_list();
  const Vec2 from{-1, 5}, to{6, 5};
  ASSERT_TRUE(before->segment_valid(from, to));
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("wall", {{2, 3}, {3, 3}, {3, 8}, {2, 8}}), &wall).is_ok());
  std::shared_ptr<const Roadmap> after;
  ASSERT_TRUE(world.roadmap({}, &after).is_ok());
  EXPECT_TRUE(after->stats().incremental);
  EXPECT_NE(before.get(), after.get());
  EXPECT_EQ(before->edge_list(), edges_before);  // the roadmap in flight is untouched
  EXPECT_TRUE(before->segment_valid(from, to));
  EXPECT_FALSE(after->segment_valid(from, to));
  EXPECT_LT(before->world_version(), after->world_version());
}

TEST(Incremental, BatchIsAllOrNothing) {
  NavWorld world;
  ObstacleId a;
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("a", {{0, 0}, {2, 0}, {2, 2}, {0, 2}}), &a).is_ok());
  const std::uint64_t version = world.version();
  std::vector<ObstacleChange> batch{ObstacleChange::remove(a),
                                    ObstacleChange::add(ObstacleDef::make_polygon("bad", {{0, 0}, {1, 1}}))};
  const Status st = world.apply_changes(batch);
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message.find("change 1"), std::string::npos) << st.message;
  EXPECT_TRUE(world.is_valid(a));
  EXPECT_EQ(world.version(), version);
  // Removing the same obstacle twice in one batch is refused too.
  std::vector<ObstacleChange> twice{ObstacleChange::remove(a), ObstacleChange::remove(a)};
  EXPECT_FALSE(world.apply_changes(twice).is_ok());
  EXPECT_TRUE(world.is_valid(a));
  std::vector<ObstacleChange> fine{ObstacleChange::remove(a)};
  EXPECT_TRUE(world.apply_changes(fine).is_ok());
  EXPECT_FALSE(world.is_valid(a));
  EXPECT_EQ(world.version(), version + 1);
}

}  // namespace

// A Θ_12 node u whose cones [0°, 30°) and [60°, 90°) are empty, but not
// for ever: u's hull runs from 20° to 80°, both its walls end at reflex
// vertices, and the free slivers of directions [0°, 20°) and (80°, 90°)
// beyond them reach over 100 units out. Every other cone of u holds a node
// within about 16 units, or lies behind the hull. A crate placed far out in
// a sliver becomes u's choice there: an update that took u's reach to be
// its nearest choices' (as if a sliver cone could never fill) misses it.
TEST(Incremental, ConeEmptySliversFilledFarAwayEqualRebuilds) {
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{-60, -100}, {350, -100}, {350, 200}, {-60, 200}}).is_ok());
  const double deg = std::numbers::pi / 180.0;
  auto at = [&](Vec2 from, double r, double angle) {
    return Vec2{from.x + r * std::cos(angle * deg), from.y + r * std::sin(angle * deg)};
  };
  // u = (0, 0) -> a (reflex) -> c -> f -> d -> e (reflex), counter-clockwise.
  const Vec2 u{0, 0}, a = at(u, 10, 20), c = at(a, 200, -1), e = at(u, 10, 80), d = at(e, 150, 91);
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("wedge", {u, a, c, {c.x, d.y}, d, e})).is_ok());
  for (double angle : {105.0, 135.0, 165.0, 195.0, 225.0, 255.0, 285.0, 315.0, 345.0}) {
    const Vec2 p = at(u, 15, angle);
    ASSERT_TRUE(world
                    .add_obstacle(ObstacleDef::make_polygon("post", {{p.x - 0.5, p.y - 0.5},
                                                                     {p.x + 0.5, p.y - 0.5},
                                                                     {p.x + 0.5, p.y + 0.5},
                                                                     {p.x - 0.5, p.y + 0.5}}))
                    .is_ok());
  }
  RoadmapOptions options;
  ASSERT_TRUE(parse_graph_spec("theta:12", &options.graph).is_ok());
  constexpr std::size_t m = 12;
  auto node_u = [](const Roadmap::Impl& rm) {
    return static_cast<std::size_t>(
        rm.location_node[static_cast<std::size_t>(rm.space->find_location({0, 0}))]);
  };
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap(options, &rm).is_ok());
  ASSERT_EQ(rm->impl().cone_choice[node_u(rm->impl()) * m + 0], kNoConeNeighbor);
  ASSERT_EQ(rm->impl().cone_choice[node_u(rm->impl()) * m + 2], kNoConeNeighbor);
  ASSERT_EQ(rm->impl().cone_reach2[node_u(rm->impl())], std::numeric_limits<double>::infinity());
  // One crate per sliver: (100, 0.9) at about 0.5°, (0.4, 60) at about 89.6°.
  const std::pair<Vec2, std::size_t> crates[] = {{{100.0, 0.9}, 0}, {{0.4, 60.0}, 2}};
  for (const auto& [centre, cone] : crates) {
    const double h = 0.2;
    ASSERT_TRUE(world
                    .add_obstacle(ObstacleDef::make_polygon("crate", {{centre.x - h, centre.y - h},
                                                                      {centre.x + h, centre.y - h},
                                                                      {centre.x + h, centre.y + h},
                                                                      {centre.x - h, centre.y + h}}))
                    .is_ok());
    ASSERT_TRUE(world.roadmap(options, &rm).is_ok());
    const Roadmap::Impl& now = rm->impl();
    ASSERT_TRUE(now.stats.incremental);
    const std::uint32_t chosen = now.cone_choice[node_u(now) * m + cone];
    ASSERT_NE(chosen, kNoConeNeighbor) << "the crate fills cone " << cone;
    EXPECT_LT(std::abs(now.node_world[chosen].x - centre.x) + std::abs(now.node_world[chosen].y - centre.y),
              0.5);
    std::unique_ptr<Roadmap::Impl> rebuilt;
    ASSERT_TRUE(build_roadmap(now.space, options, world.version(), 1, &rebuilt).is_ok());
    expect_equal_arrays(now, *rebuilt, "crate in cone " + std::to_string(cone));
  }
}

// The box-sight budget: after an update whose search gave up, seven updates
// without a search, then the full budget again.
TEST(Incremental, BoxSightBudgetBacksOffAfterAMissAndRetries) {
  EXPECT_EQ(box_sight_budget(0, 100), 1024u);
  EXPECT_EQ(box_sight_budget(0, 64000), 4000u);
  for (std::uint32_t misses = 1; misses < 8; ++misses) EXPECT_EQ(box_sight_budget(misses, 64000), 0u);
  EXPECT_EQ(box_sight_budget(8, 64000), 4000u);
  EXPECT_EQ(box_sight_budget(9, 64000), 0u);
}

// A budget of 0 does not search: every location may see every box, and it
// counts as a miss.
TEST(Incremental, BoxSightWithoutBudgetSeesEverything) {
  ::Setup setup;
  setup.boundary = true;
  NavWorld world;
  apply_setup(world, setup, std::nullopt);
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap(RoadmapOptions{}, &rm).is_ok());
  const detail::FreeSpace& fs = *rm->impl().space;
  const std::vector<detail::ChangeBox> boxes{{0, 0, 10, 10}};
  const detail::BoxSight blind(fs, fs, boxes, 0);
  EXPECT_TRUE(blind.gave_up());
  for (std::uint32_t l = 0; l < fs.locations().size(); ++l) EXPECT_TRUE(blind.may_see(0, l, l));
}

// An open scene: small crates scattered in a walled field, each seen
// from most of the others. The box-sight searches give up, the roadmap
// counts the misses, and the updates without a search that follow stay
// equal to a rebuild (visibility and Θ).
TEST(Incremental, OpenSceneUpdatesAfterBoxSightMissesEqualRebuilds) {
  for (const char* graph : {"visibility", "theta:12"}) {
    ::Setup setup;
    setup.boundary = true;
    setup.graph = graph;
    NavWorld world;
    apply_setup(world, setup, std::nullopt);
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> coord(-2.0, 41.0);
    std::vector<ObstacleId> crates;
    for (int k = 0; k < 400; ++k) {
      const double x = coord(rng), y = coord(rng);
      ObstacleId id;
      ASSERT_TRUE(world
                      .add_obstacle(ObstacleDef::make_polygon(
                                        "crate", {{x, y}, {x + 0.5, y}, {x + 0.5, y + 0.5}, {x, y + 0.5}}),
                                    &id)
                      .is_ok());
      crates.push_back(id);
    }
    check_step(world, setup, std::nullopt, false, std::string(graph) + " built");
    std::uint32_t most_misses = 0;
    for (int step = 0; step < 12; ++step) {
      const double x = coord(rng), y = coord(rng);
      ASSERT_TRUE(world
                      .move_obstacle(crates[rng() % crates.size()],
                                     ObstacleDef::make_polygon(
                                         "crate", {{x, y}, {x + 0.5, y}, {x + 0.5, y + 0.5}, {x, y + 0.5}}))
                      .is_ok());
      check_step(world, setup, std::nullopt, true, std::string(graph) + " move " + std::to_string(step));
      if (::testing::Test::HasFatalFailure()) return;
      std::shared_ptr<const Roadmap> rm;
      ASSERT_TRUE(world.roadmap(options_of(setup), &rm).is_ok());
      most_misses = std::max(most_misses, rm->impl().box_sight_misses);
    }
    // The probes ran: the searches gave up on several updates in a row.
    EXPECT_GE(most_misses, 2u) << graph;
  }
}
