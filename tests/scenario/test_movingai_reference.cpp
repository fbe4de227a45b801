// The exact visibility-graph lengths equal the optimal Euclidean lengths that
// Polyanya computed (shared/movingai/reference/polyanya-lengths), on every
// scenario of the maps, in the lattice convention (CONTRACT.md §2). This only
// holds with the contract's visibility rule: diagonal pinches are closed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "grid_path_check.h"
#include "navcore/io/movingai.h"
#include "navcore/world.h"
#include "test_data.h"

namespace {

using namespace navcore;

std::vector<double> read_reference(const std::string& path) {
  std::vector<double> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header: index;polyanya_length;scen_octile
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string idx, len;
    std::getline(ls, idx, ';');
    std::getline(ls, len, ';');
    if (!len.empty()) out.push_back(std::stod(len));
  }
  return out;
}

struct MapCase {
  const char* map;        // relative to the Moving AI folder
  const char* reference;  // reference CSV name
  bool large;             // skipped in sanitizer builds (too slow there)
  // Scenarios whose reference length is longer than a path that the
  // independent exact grid check (grid_path_check.h) accepts: the reference
  // is not optimal there (see docs/movingai-reference.md). Listed one by one
  // so that a new deviation fails the test.
  std::vector<std::size_t> reference_longer = {};
};

class MovingAiReference : public ::testing::TestWithParam<MapCase> {};

TEST_P(MovingAiReference, VisibilityLengthsEqualPolyanyaOptimum) {
  const MapCase& c = GetParam();
  if (c.large && test::sanitized_build()) GTEST_SKIP() << "large map skipped under sanitizers";
  const std::string dir = test::movingai_dir();
  const std::string map_path = dir + "/" + c.map;
  if (!std::filesystem::exists(map_path)) GTEST_SKIP() << "no Moving AI data at " << dir;
  GridMap grid;
  ASSERT_TRUE(io::load_movingai_map(map_path, &grid).is_ok());
  std::vector<io::Scenario> scen;
  ASSERT_TRUE(io::load_movingai_scen(map_path + ".scen", &scen).is_ok());
  const auto reference = read_reference(dir + "/reference/polyanya-lengths/" + c.reference);
  ASSERT_EQ(reference.size(), scen.size());

  NavWorld world;
  ASSERT_TRUE(world.set_grid(grid).is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  SearchWorkspace ws;
  int mismatches = 0;
  for (std::size_t i = 0; i < scen.size(); ++i) {
    PathQuery q;
    q.start = io::scenario_start(scen[i], true);
    q.goal = io::scenario_goal(scen[i], true);
    const PathResult r = find_path(*rm, ws, q);
    ASSERT_EQ(r.status, StatusCode::ok) << c.map << " scenario " << i << ": " << r.message;
    const std::string invalid = test::check_lattice_path(grid, r.path);
    EXPECT_EQ(invalid, "") << c.map << " scenario " << i;
    const double rel = std::abs(r.length - reference[i]) / std::max(1.0, reference[i]);
    const bool known =
        std::find(c.reference_longer.begin(), c.reference_longer.end(), i) != c.reference_longer.end();
    if (known) {
      EXPECT_LT(r.length, reference[i]) << c.map << " scenario " << i << " no longer beats the reference";
      continue;
    }
    if (rel > 1e-6) {
      ++mismatches;
      ADD_FAILURE() << c.map << " scenario " << i << ": length " << r.length << ", optimum " << reference[i];
      if (mismatches > 10) break;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Maps, MovingAiReference,
    ::testing::Values(MapCase{"dao/arena.map", "arena.csv", false},
                      MapCase{"dao/arena2.map", "arena2.csv", false},
                      MapCase{"dao/den520d.map", "den520d.csv", false},
                      MapCase{"dao/hrt201n.map", "hrt201n.csv", false},
                      MapCase{"dao/lak303d.map", "lak303d.csv", false},
                      MapCase{"bgmaps/AR0011SR.map", "AR0011SR.csv", false},
                      MapCase{"rooms/32room_000.map", "32room_000.csv", false},
                      MapCase{"dao/brc202d.map", "brc202d.csv", true},
                      MapCase{"dao/orz100d.map", "orz100d.csv", true, {373, 1996, 2211, 2216}},
                      MapCase{"sc1/Caldera.map", "Caldera.csv", true},
                      MapCase{"gppc-maze/maze-400-4.map", "maze-400-4.csv", true},
                      MapCase{"sc1/Aurora.map", "Aurora.csv", true}),
    [](const ::testing::TestParamInfo<MapCase>& p) {
      std::string name = std::filesystem::path(p.param.map).stem().string();
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

}  // namespace

namespace {

// The three builders agree edge for edge on real maps too (the naive one is
// too slow here; it is held equal to both on random scenes in the unit tests).
TEST(MovingAiBuilders, SweepAndExpansionGiveTheSameGraph) {
  for (const char* map : {"dao/arena2.map", "dao/den520d.map"}) {
    const std::string path = navcore::test::movingai_dir() + "/" + map;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no Moving AI data";
    navcore::GridMap grid;
    ASSERT_TRUE(navcore::io::load_movingai_map(path, &grid).is_ok());
    navcore::NavWorld world;
    ASSERT_TRUE(world.set_grid(grid).is_ok());
    navcore::RoadmapOptions sweep, expansion;
    sweep.method = navcore::BuildMethod::sweep;
    expansion.method = navcore::BuildMethod::expansion;
    std::shared_ptr<const navcore::Roadmap> a, b;
    ASSERT_TRUE(world.roadmap(sweep, &a).is_ok());
    ASSERT_TRUE(world.roadmap(expansion, &b).is_ok());
    EXPECT_EQ(a->edge_list(), b->edge_list()) << map;
    EXPECT_GT(a->edge_list().size(), 1000u);
  }
}

}  // namespace
