// One roadmap, many threads: queries with one SearchWorkspace per thread give
// exactly the results of the same queries run one after another (the roadmap
// is never modified by a query; all search state lives in the workspace).
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "navcore/io/movingai.h"
#include "navcore/world.h"
#include "test_data.h"

namespace {

using namespace navcore;

TEST(Concurrency, ThreadsSharingOneRoadmapGetTheSequentialResults) {
  const std::string path = test::movingai_dir() + "/dao/den520d.map";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no Moving AI data";
  GridMap grid;
  ASSERT_TRUE(io::load_movingai_map(path, &grid).is_ok());
  std::vector<io::Scenario> scen;
  ASSERT_TRUE(io::load_movingai_scen(path + ".scen", &scen).is_ok());
  NavWorld world;
  ASSERT_TRUE(world.set_grid(grid).is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());

  const std::size_t count = std::min<std::size_t>(scen.size(), 400);
  std::vector<PathResult> sequential(count);
  {
    SearchWorkspace ws;
    for (std::size_t i = 0; i < count; ++i) {
      sequential[i] =
          find_path(*rm, ws, {io::scenario_start(scen[i], true), io::scenario_goal(scen[i], true)});
    }
  }
  constexpr int kThreads = 4;
  std::vector<PathResult> parallel(count);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      SearchWorkspace ws;
      // Interleaved and in reverse, so threads hit the same regions at once.
      for (std::size_t i = count - 1 - static_cast<std::size_t>(t); i < count; i -= kThreads) {
        parallel[i] =
            find_path(*rm, ws, {io::scenario_start(scen[i], true), io::scenario_goal(scen[i], true)});
        if (i < kThreads) break;
      }
    });
  }
  for (auto& th : pool) th.join();
  for (std::size_t i = 0; i < count; ++i) {
    EXPECT_EQ(parallel[i].status, sequential[i].status) << i;
    EXPECT_EQ(parallel[i].length, sequential[i].length) << i;
    EXPECT_EQ(parallel[i].path, sequential[i].path) << i;
    EXPECT_EQ(parallel[i].expanded, sequential[i].expanded) << i;
  }
}

}  // namespace
