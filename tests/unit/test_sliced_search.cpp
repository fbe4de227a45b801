// The resumable search (search.h, SlicedSearch): any budget sequence gives
// exactly the unsliced result (same status, length, vertices, expansions),
// for A* and Dijkstra, and no step expands more than its budget.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "navcore/world.h"
#include "random_grid.h"
#include "search.h"

namespace {

using namespace navcore;

TEST(SlicedSearch, AnyBudgetSequenceGivesTheUnslicedResult) {
  std::mt19937 rng(4711);
  for (int iter = 0; iter < 60; ++iter) {
    GridMap g;
    g.width = 16;
    g.height = 16;
    g.blocked.resize(256);
    for (auto& c : g.blocked) c = (rng() % 100) < 30 ? 1 : 0;
    NavWorld world;
    ASSERT_TRUE(world.set_grid(g).is_ok());
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
    SearchWorkspace reference_ws, sliced_ws;
    for (int q = 0; q < 10; ++q) {
      PathQuery query{{static_cast<double>(rng() % 17), static_cast<double>(rng() % 17)},
                      {static_cast<double>(rng() % 17), static_cast<double>(rng() % 17)}};
      query.algorithm = q % 2 == 0 ? SearchAlgorithm::astar : SearchAlgorithm::dijkstra;
      const PathResult whole = find_path(*rm, reference_ws, query);
      detail::SlicedSearch search;
      search.begin(*rm, sliced_ws.impl(), query);
      int steps = 0;
      while (!search.finished()) {
        const std::uint64_t budget = 1 + rng() % 4;
        ASSERT_LE(search.step(budget), budget);
        ASSERT_LT(++steps, 100000);
      }
      const PathResult& sliced = search.result();
      EXPECT_EQ(sliced.status, whole.status) << "scene " << iter << " query " << q;
      EXPECT_EQ(sliced.length, whole.length) << "scene " << iter << " query " << q;
      EXPECT_EQ(sliced.path, whole.path) << "scene " << iter << " query " << q;
      EXPECT_EQ(sliced.expanded, whole.expanded) << "scene " << iter << " query " << q;
    }
  }
}

// A search told to pause before smoothing (as the query service does under
// a time budget) stops once found with the smoothing as its next step, which
// expands nothing and gives find_path's smoothed result to the last bit.
TEST(SlicedSearch, PausingBeforeSmoothingChangesNoResult) {
  std::mt19937 rng(815);
  int paused = 0;
  for (int iter = 0; iter < 30; ++iter) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(rng, 20, 25)).is_ok());
    RoadmapOptions options;
    options.graph = {GraphKind::theta, 8};
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(options, &rm).is_ok());
    SearchWorkspace reference_ws, sliced_ws;
    for (int q = 0; q < 10; ++q) {
      PathQuery query{{static_cast<double>(rng() % 21), static_cast<double>(rng() % 21)},
                      {static_cast<double>(rng() % 21), static_cast<double>(rng() % 21)}};
      query.smooth = true;
      const PathResult whole = find_path(*rm, reference_ws, query);
      PathQuery unsmoothed = query;
      unsmoothed.smooth = false;
      const PathResult raw = find_path(*rm, reference_ws, unsmoothed);
      detail::SlicedSearch search;
      search.begin(*rm, sliced_ws.impl(), query);
      int steps = 0;
      bool was_paused = false;
      while (!search.finished()) {
        if (search.smoothing_next()) {
          was_paused = true;
          EXPECT_EQ(search.step(1, true), 0u);
          EXPECT_TRUE(search.finished());
          break;
        }
        const std::uint64_t budget = 1 + rng() % 4;
        ASSERT_LE(search.step(budget, true), budget);
        ASSERT_LT(++steps, 100000);
      }
      const PathResult& sliced = search.result();
      const std::string where = "scene " + std::to_string(iter) + " query " + std::to_string(q);
      EXPECT_EQ(sliced.status, whole.status) << where;
      EXPECT_EQ(sliced.length, whole.length) << where;
      EXPECT_EQ(sliced.unsmoothed_length, whole.unsmoothed_length) << where;
      EXPECT_EQ(sliced.path, whole.path) << where;
      EXPECT_EQ(sliced.expanded, whole.expanded) << where;
      // Only a found path of three or more points is smoothed, so only such
      // a search pauses.
      EXPECT_EQ(was_paused, whole.status == StatusCode::ok && raw.path.size() > 2) << where;
      paused += was_paused ? 1 : 0;
    }
  }
  EXPECT_GT(paused, 50);  // the scenes make many bent paths
}

}  // namespace
