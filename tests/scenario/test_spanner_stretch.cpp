// Θ / Yao roadmaps keep the seed lecture's promise on every query: on every
// query of every bundled scene and on every scenario of the smaller Moving AI
// maps, a spanner path has the exact search's status, is valid (the roadmap's
// exact check, and for the maps the independent grid checker too), is no
// shorter than the shortest path and no longer than 1 / (1 - 2 sin(π/M))
// times it; smoothing keeps it valid and never makes it longer.
#include <gtest/gtest.h>

#include <filesystem>

#include "grid_path_check.h"
#include "navcore/cone_spanner.h"
#include "navcore/io/movingai.h"
#include "navcore/io/scene_json.h"
#include "navcore/world.h"
#include "test_data.h"

namespace {

using namespace navcore;

constexpr GraphSpec kSpanners[] = {{GraphKind::theta, 7},  {GraphKind::theta, 8}, {GraphKind::theta, 12},
                                   {GraphKind::theta, 16}, {GraphKind::yao, 7},   {GraphKind::yao, 12}};

std::shared_ptr<const Roadmap> build(NavWorld& world, GraphSpec graph) {
  RoadmapOptions o;
  o.graph = graph;
  std::shared_ptr<const Roadmap> rm;
  const Status st = world.roadmap(o, &rm);
  EXPECT_TRUE(st.is_ok()) << to_string(graph) << ": " << st.message;
  return rm;
}

// A shared Moving AI map and its scenarios, the map set as the world's grid.
struct MapData {
  std::string path;
  GridMap grid;
  std::vector<io::Scenario> scen;
  NavWorld world;
};
// False when the shared data is not there (the test skips); a file that
// does not load is a failure.
bool load_map(const std::string& name, MapData* m) {
  m->path = test::movingai_dir() + "/" + name;
  if (!std::filesystem::exists(m->path)) return false;
  EXPECT_TRUE(io::load_movingai_map(m->path, &m->grid).is_ok()) << m->path;
  EXPECT_TRUE(io::load_movingai_scen(m->path + ".scen", &m->scen).is_ok()) << m->path;
  EXPECT_TRUE(m->world.set_grid(m->grid).is_ok()) << m->path;
  return true;
}

// Checks one query on one spanner; returns false on the first failure.
void check_query(const Roadmap& exact, const Roadmap& spanner, SearchWorkspace& ws, PathQuery q,
                 const std::string& what, const GridMap* grid) {
  const GraphSpec graph = spanner.options().graph;
  const PathResult best = find_path(exact, ws, q);
  const PathResult raw = find_path(spanner, ws, q);
  q.smooth = true;
  const PathResult smooth = find_path(spanner, ws, q);
  ASSERT_EQ(raw.status, best.status) << what << " " << to_string(graph);
  ASSERT_EQ(smooth.status, best.status) << what << " " << to_string(graph);
  if (best.status != StatusCode::ok) return;
  const double bound = spanner_stretch_bound(graph.cones);
  EXPECT_TRUE(spanner.path_valid(raw.path)) << what << " " << to_string(graph);
  EXPECT_TRUE(spanner.path_valid(smooth.path)) << what << " " << to_string(graph) << " smoothed";
  if (grid) {
    EXPECT_EQ(test::check_lattice_path(*grid, raw.path), "") << what << " " << to_string(graph);
    EXPECT_EQ(test::check_lattice_path(*grid, smooth.path), "") << what << " " << to_string(graph);
  }
  EXPECT_GE(raw.length, best.length * (1 - 1e-12) - 1e-9) << what;
  EXPECT_LE(raw.length, bound * best.length + 1e-9) << what << " " << to_string(graph);
  EXPECT_LE(smooth.length, raw.length + 1e-9) << what << " " << to_string(graph);
  EXPECT_GE(smooth.length, best.length * (1 - 1e-12) - 1e-9) << what;
}

TEST(SpannerStretch, EveryQueryOfEveryBundledScene) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::assets_dir() + "/scenes")) {
    const std::string file = entry.path().filename().string();
    if (entry.path().extension() != ".json" || file == "expected.json") continue;
    Scene scene;
    ASSERT_TRUE(io::load_scene_file(entry.path().string(), &scene).is_ok()) << file;
    NavWorld world;
    ASSERT_TRUE(world.load_scene(scene).is_ok()) << file;
    for (double radius : {0.0, 0.25}) {
      RoadmapOptions exact_options;
      exact_options.radius = radius;
      std::shared_ptr<const Roadmap> exact;
      ASSERT_TRUE(world.roadmap(exact_options, &exact).is_ok());
      for (GraphSpec graph : kSpanners) {
        RoadmapOptions o = exact_options;
        o.graph = graph;
        std::shared_ptr<const Roadmap> spanner;
        ASSERT_TRUE(world.roadmap(o, &spanner).is_ok()) << file << " " << to_string(graph);
        SearchWorkspace ws;
        for (const QueryDef& q : scene.queries) {
          check_query(*exact, *spanner, ws, {q.start, q.goal}, file + " " + q.id, nullptr);
          if (HasFatalFailure()) return;
          ++checked;
        }
      }
    }
  }
  EXPECT_GE(checked, 100);
}

class SpannerMaps : public ::testing::TestWithParam<const char*> {};

TEST_P(SpannerMaps, EveryScenarioWithinTheBound) {
  MapData m;
  if (!load_map(GetParam(), &m)) GTEST_SKIP() << "no Moving AI data at " << m.path;
  if (HasFailure()) return;
  const GridMap& grid = m.grid;
  const std::vector<io::Scenario>& scen = m.scen;
  NavWorld& world = m.world;
  const auto exact = build(world, {});
  // Sanitizer builds are several times slower: every fourth scenario there.
  const std::size_t stride = test::sanitized_build() ? 4 : 1;
  for (GraphSpec graph :
       {GraphSpec{GraphKind::theta, 7}, GraphSpec{GraphKind::theta, 12}, GraphSpec{GraphKind::yao, 12}}) {
    const auto spanner = build(world, graph);
    ASSERT_TRUE(spanner);
    SearchWorkspace ws;
    for (std::size_t i = 0; i < scen.size(); i += stride) {
      check_query(*exact, *spanner, ws, {io::scenario_start(scen[i], true), io::scenario_goal(scen[i], true)},
                  std::string(GetParam()) + " scenario " + std::to_string(i), &grid);
      if (HasFatalFailure()) return;
    }
  }
}

// Caldera scenarios where the Θ_12 search goes round an island on the side
// that is cheaper in the spanner but longer once taut (4.7 % and 4.1 % over
// the optimum after the funnel alone): smoothing's other-side step must bring
// them to the shortest length.
TEST(SpannerIslands, WrongSideOfAnIslandIsMended) {
  MapData m;
  if (!load_map("sc1/Caldera.map", &m)) GTEST_SKIP() << "no Moving AI data at " << m.path;
  if (HasFailure()) return;
  const GridMap& grid = m.grid;
  const std::vector<io::Scenario>& scen = m.scen;
  NavWorld& world = m.world;
  const auto exact = build(world, {});
  const auto spanner = build(world, {GraphKind::theta, 12});
  ASSERT_TRUE(exact && spanner);
  SearchWorkspace ws;
  for (std::size_t i : {std::size_t{1059}, std::size_t{1006}}) {
    ASSERT_LT(i, scen.size());
    PathQuery q{io::scenario_start(scen[i], true), io::scenario_goal(scen[i], true)};
    const PathResult best = find_path(*exact, ws, q);
    q.smooth = true;
    const PathResult smooth = find_path(*spanner, ws, q);
    ASSERT_EQ(best.status, StatusCode::ok) << "scenario " << i;
    ASSERT_EQ(smooth.status, StatusCode::ok) << "scenario " << i;
    EXPECT_GT(smooth.unsmoothed_length, best.length * 1.03) << "scenario " << i;  // a real detour
    EXPECT_NEAR(smooth.length, best.length, 1e-9 * best.length) << "scenario " << i;
    EXPECT_EQ(test::check_lattice_path(grid, smooth.path), "") << "scenario " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, SpannerMaps,
                         ::testing::Values("dao/arena.map", "dao/arena2.map", "dao/den520d.map",
                                           "bgmaps/AR0011SR.map", "rooms/32room_000.map"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string name = std::filesystem::path(p.param).stem().string();
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

}  // namespace
