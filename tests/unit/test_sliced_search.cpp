// The resumable search (search.h, SlicedSearch): any budget sequence gives
// exactly the unsliced result (same status, length, vertices, expansions),
// for A* and Dijkstra, and no step expands more than its budget.
#include <gtest/gtest.h>

#include <random>

#include "navcore/world.h"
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

}  // namespace
