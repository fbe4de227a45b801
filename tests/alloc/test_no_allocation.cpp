// No heap allocation per expansion once warmed up: this binary replaces the
// global operator new with a counting one, warms a query service up on a
// request, then asks for the same work again and asserts that no tick in
// which nothing finishes allocates at all (a finishing tick allocates the
// result's path). Covers the sliced A* and Dijkstra searches, with off-mesh
// links, spanner (theta, yao) searches, and the shared-goal tree.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "navcore/query_service.h"
#include "navcore/world.h"
#include "random_grid.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_allocations{0};

std::atomic<std::size_t> g_largest{0};  // the largest allocation counted

void* counted_alloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    std::size_t seen = g_largest.load(std::memory_order_relaxed);
    while (size > seen && !g_largest.compare_exchange_weak(seen, size, std::memory_order_relaxed)) {
    }
  }
  return std::malloc(size == 0 ? 1 : size);
}
void* counted_aligned_alloc(std::size_t size, std::align_val_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(align);
  return std::aligned_alloc(a, (size + a - 1) / a * a);
}
// Out of line, so that the compiler does not pair an inlined free() with a
// new-expression (-Wmismatched-new-delete): these operators are the pair.
[[gnu::noinline]] void counted_free(void* p) noexcept { std::free(p); }
}  // namespace

void* operator new(std::size_t size) {
  if (void* p = counted_alloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  if (void* p = counted_aligned_alloc(size, align)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }

namespace {

using namespace navcore;

struct Counted {
  std::uint64_t quiet_ticks = 0;        // ticks in which nothing finished
  std::uint64_t quiet_allocations = 0;  // allocations in those ticks
  std::uint64_t expansions = 0;         // expansions in those ticks
};

// Ticks until nothing is pending, counting allocations per tick.
Counted run_counted(QueryService& service, TickBudget budget) {
  Counted c;
  while (service.pending() > 0) {
    g_allocations = 0;
    g_counting = true;
    const TickReport rep = service.tick(budget);
    g_counting = false;
    if (rep.finished == 0) {
      ++c.quiet_ticks;
      c.quiet_allocations += g_allocations;
      c.expansions += rep.expansions;
    }
  }
  return c;
}

// A random 64 x 64 map with its corners cleared (the agents stand there).
GridMap open_corner_grid(std::uint32_t seed) {
  GridMap g = test::random_grid(seed, 64, 28);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      if ((x < 3 || x > 60) && (y < 3 || y > 60)) g.blocked[static_cast<std::size_t>(y * 64 + x)] = 0;
    }
  }
  return g;
}

void drain(QueryService& service, std::uint64_t budget) {
  while (service.pending() > 0) service.tick(TickBudget{budget});
}

TEST(NoAllocation, SlicedSearchesOnceWarm) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(open_corner_grid(404u)).is_ok());
  ASSERT_TRUE(world.add_offmesh_link({"ladder", {10, 50}, {50, 10}, true, 70.0, true}).is_ok());
  const Vec2 start{0.5, 0.5}, goal{63.5, 63.5};
  ASSERT_EQ(world.find_path({start, goal}).status, StatusCode::ok);
  for (auto algorithm : {SearchAlgorithm::astar, SearchAlgorithm::dijkstra}) {
    QueryServiceDef def;
    def.max_active = 1;  // one slot: the measured request reuses the warm workspace
    QueryService service(world, def);
    RequestOptions o;
    o.algorithm = algorithm;
    const RequestId warm = service.request(start, goal, o);
    drain(service, 3);
    ASSERT_TRUE(service.release(warm).is_ok());
    const RequestId id = service.request(start, goal, o);
    const Counted c = run_counted(service, TickBudget{3});
    EXPECT_EQ(service.status(id), StatusCode::ok);
    EXPECT_GT(c.quiet_ticks, 40u);
    EXPECT_GT(c.expansions, 100u);
    EXPECT_EQ(c.quiet_allocations, 0u) << "over " << c.quiet_ticks << " ticks";
  }
}

// Spanner roadmaps: the start join's cone chooser is kept in the workspace.
TEST(NoAllocation, SpannerSearchesOnceWarm) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(open_corner_grid(404u)).is_ok());
  const Vec2 start{0.5, 0.5}, goal{63.5, 63.5};
  for (const char* spec : {"theta:12", "yao:8"}) {
    RequestOptions o;
    ASSERT_TRUE(parse_graph_spec(spec, &o.roadmap.graph).is_ok());
    ASSERT_EQ(world.find_path({start, goal}, o.roadmap).status, StatusCode::ok);
    QueryServiceDef def;
    def.max_active = 1;
    QueryService service(world, def);
    const RequestId warm = service.request(start, goal, o);
    drain(service, 3);
    ASSERT_TRUE(service.release(warm).is_ok());
    const RequestId id = service.request(start, goal, o);
    const Counted c = run_counted(service, TickBudget{3});
    EXPECT_EQ(service.status(id), StatusCode::ok) << spec;
    EXPECT_GT(c.quiet_ticks, 10u) << spec;
    EXPECT_EQ(c.quiet_allocations, 0u) << spec << " over " << c.quiet_ticks << " ticks";
  }
}

TEST(NoAllocation, SharedGoalTreeOnceWarm) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(open_corner_grid(404u)).is_ok());
  const Vec2 start{0.5, 0.5}, rally_a{63.5, 63.5}, rally_b{0.5, 63.5};
  ASSERT_EQ(world.find_path({start, rally_a}).status, StatusCode::ok);
  ASSERT_EQ(world.find_path({start, rally_b}).status, StatusCode::ok);
  QueryServiceDef def;
  def.max_shared_goals = 1;  // the goals take turns in one tree record
  QueryService service(world, def);
  RequestOptions o;
  o.shared_goal = true;
  for (Vec2 goal : {rally_a, rally_b}) {  // warm the tree on both goals
    const RequestId warm = service.request(start, goal, o);
    drain(service, 3);
    ASSERT_TRUE(service.release(warm).is_ok());
  }
  const RequestId id = service.request(start, rally_a, o);  // the tree regrows towards a
  const Counted c = run_counted(service, TickBudget{3});
  EXPECT_EQ(service.status(id), StatusCode::ok);
  EXPECT_GT(c.quiet_ticks, 40u);
  EXPECT_EQ(c.quiet_allocations, 0u) << "over " << c.quiet_ticks << " ticks";
}

}  // namespace

// A prepared service needs no warming: from its very first tick, a tick in
// which nothing finishes allocates nothing (the search slots' and trees'
// memory was sized and written by prepare, not by the first search).
TEST(NoAllocation, PreparedServiceFromItsFirstTick) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(open_corner_grid(404u)).is_ok());
  const Vec2 start{0.5, 0.5}, goal{63.5, 63.5}, rally{0.5, 63.5};
  for (const char* spec : {"visibility", "theta:12"}) {
    RequestOptions o;
    ASSERT_TRUE(parse_graph_spec(spec, &o.roadmap.graph).is_ok());
    QueryServiceDef def;
    def.max_active = 2;
    def.max_shared_goals = 1;
    QueryService service(world, def);
    ASSERT_TRUE(service.prepare(o.roadmap).is_ok()) << spec;
    const RequestId a = service.request(start, goal, o);
    const RequestId b = service.request(goal, start, o);
    RequestOptions shared = o;
    shared.shared_goal = true;
    const RequestId c = service.request(start, rally, shared);
    const RequestId d = service.request(goal, rally, shared);
    const Counted counted = run_counted(service, TickBudget{3});
    for (RequestId id : {a, b, c, d}) EXPECT_EQ(service.status(id), StatusCode::ok) << spec;
    EXPECT_GT(counted.quiet_ticks, 20u) << spec;
    EXPECT_EQ(counted.quiet_allocations, 0u) << spec << " over " << counted.quiet_ticks << " ticks";
  }
}

// Smoothed requests under a time budget: a search pauses once found and its
// smoothing waits for a tick with room (here each smoothing, with its
// callback, costs 200 us of a 300 us budget on an injected clock). The
// ticks in which a smoothing waits finish nothing, and allocate nothing:
// reading the path off is left for the smoothing's own unit.
TEST(NoAllocation, SmoothingThatWaitsAllocatesNothing) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(open_corner_grid(404u)).is_ok());
  RequestOptions o;
  o.roadmap.graph = {GraphKind::theta, 12};
  o.smooth = true;
  double fake = 0.0;
  o.on_done = [&](RequestId, const PathResult&) { fake += 200.0; };
  QueryServiceDef def;
  def.max_active = 2;
  def.max_shared_goals = 1;
  def.clock = [&] { return fake += 1.0; };
  QueryService service(world, def);
  ASSERT_TRUE(service.prepare(o.roadmap).is_ok());
  const Vec2 corners[4] = {{0.5, 0.5}, {63.5, 63.5}, {0.5, 63.5}, {63.5, 0.5}};
  std::vector<RequestId> ids;
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 4; ++k) ids.push_back(service.request(corners[k], corners[(k + 1 + round) % 4], o));
  }
  RequestOptions shared = o;
  shared.shared_goal = true;
  for (int k = 0; k < 3; ++k) ids.push_back(service.request(corners[k], corners[3], shared));
  const Counted counted = run_counted(service, TickBudget{std::numeric_limits<std::uint64_t>::max(), 300.0});
  for (RequestId id : ids) EXPECT_EQ(service.status(id), StatusCode::ok);
  EXPECT_GT(counted.quiet_ticks, 5u);
  EXPECT_EQ(counted.quiet_allocations, 0u) << "over " << counted.quiet_ticks << " ticks";
}

// prepare() reports a roadmap it cannot build, naming why.
TEST(NoAllocation, PrepareReportsAFailedRoadmap) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(open_corner_grid(404u)).is_ok());
  QueryService service(world);
  RoadmapOptions bad;
  bad.radius = -1.0;
  const Status st = service.prepare(bad);
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message.find("radius"), std::string::npos) << st.message;
}

// A shared-goal tree with a big crowd grows by small steps: no allocation
// inside a tick is bigger than one block of offers, however many starts have
// attached (the offers were one array, and one doubling of it, megabytes
// with a thousand starts on a large map, fell within a single attach).
TEST(NoAllocation, SharedGoalTreeGrowsInSmallSteps) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(open_corner_grid(404u)).is_ok());
  const GridMap grid = open_corner_grid(404u);
  QueryServiceDef def;
  def.max_shared_goals = 1;
  QueryService service(world, def);
  ASSERT_TRUE(service.prepare().is_ok());
  RequestOptions o;
  o.shared_goal = true;
  const Vec2 rally{63.5, 63.5};
  std::size_t crowd = 0;
  for (int round = 0; round < 3; ++round) {
    for (int y = 0; y < 64; ++y) {
      for (int x = 0; x < 64; ++x) {
        if (grid.blocked[static_cast<std::size_t>(y * 64 + x)] || (x + y) % 2 != 0) continue;
        service.request({x + 0.5, y + 0.5}, rally, o);
        ++crowd;
      }
    }
  }
  ASSERT_GT(crowd, 3000u);
  g_largest = 0;
  std::uint64_t ticks = 0;
  while (service.pending() > 0) {
    g_counting = true;
    service.tick(TickBudget{3});
    g_counting = false;
    ++ticks;
  }
  EXPECT_GT(ticks, 100u);
  // One block of offers is 4096 x 16 bytes; a block of starts is smaller.
  EXPECT_LE(g_largest.load(), std::size_t{64 * 1024 + 64}) << "over " << ticks << " ticks";
}
