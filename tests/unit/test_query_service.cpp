// The budgeted query service: budgets are respected, slicing never changes a
// result, priorities and ageing order the work, cancellation, determinism,
// and world changes restart searches on the new roadmap.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "navcore/query_service.h"
#include "navcore/world.h"
#include "random_grid.h"

namespace {

using namespace navcore;

GridMap random_grid(std::uint32_t seed, int size = 24, unsigned percent = 30) {
  return test::random_grid(seed, size, percent);
}

std::vector<std::pair<Vec2, Vec2>> random_queries(std::uint32_t seed, int count, int size = 24) {
  std::mt19937 rng(seed);
  std::vector<std::pair<Vec2, Vec2>> out;
  for (int i = 0; i < count; ++i) {
    out.push_back({{static_cast<double>(rng() % (size + 1)), static_cast<double>(rng() % (size + 1))},
                   {static_cast<double>(rng() % (size + 1)), static_cast<double>(rng() % (size + 1))}});
  }
  return out;
}

TEST(QueryService, BudgetsHoldAndResultsEqualUnslicedSearches) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(7)).is_ok());
  const auto queries = random_queries(8, 40);
  for (std::uint64_t budget : {1u, 3u, 17u, 1000u}) {
    QueryServiceDef def;
    def.max_active = 4;
    QueryService service(world, def);
    std::vector<RequestId> ids;
    for (const auto& [a, b] : queries) ids.push_back(service.request(a, b));
    int ticks = 0;
    while (service.pending() > 0) {
      const TickReport rep = service.tick(TickBudget{budget});
      ASSERT_LE(rep.expansions, budget);
      ASSERT_LT(++ticks, 200000);
    }
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const PathResult* r = service.result(ids[i]);
      ASSERT_NE(r, nullptr);
      const PathResult whole = world.find_path({queries[i].first, queries[i].second});
      EXPECT_EQ(r->status, whole.status) << "budget " << budget << " request " << i;
      EXPECT_EQ(r->length, whole.length) << "budget " << budget << " request " << i;
      EXPECT_EQ(r->path, whole.path) << "budget " << budget << " request " << i;
    }
  }
}

TEST(QueryService, TimeBudgetOverrunsByAtMostOneUnit) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(11, 40, 25)).is_ok());
  std::shared_ptr<const Roadmap> warm;
  ASSERT_TRUE(world.roadmap({}, &warm).is_ok());
  // An injected clock that advances one microsecond per unit of work: each
  // read is made between units, so a budget of B microseconds allows B units.
  double fake = 0.0;
  QueryServiceDef def;
  def.clock = [&] { return fake += 1.0; };
  QueryService service(world, def);
  for (const auto& [a, b] : random_queries(12, 30, 40)) service.request(a, b);
  int ticks = 0;
  while (service.pending() > 0 && ticks < 100000) {
    const TickReport rep = service.tick(TickBudget{std::numeric_limits<std::uint64_t>::max(), 20.0});
    // The clock is read once at the start, then before every unit: at most
    // 20 units fit, and the last one read may start just before the limit.
    EXPECT_LE(rep.expansions, 21u);
    ++ticks;
  }
  EXPECT_EQ(service.pending(), 0u);
}

// Requests that ask for smoothing get find_path's smoothed result, whatever
// the budget: under a time budget the search pauses once found and smooths
// in a unit of its own, possibly a tick later. A quarter of them share
// their goal: a tree smooths each path as it hands it out.
TEST(QueryService, SmoothedRequestsEqualSmoothedSearches) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(5, 32, 25)).is_ok());
  const RoadmapOptions theta{{GraphKind::theta, 12}};
  const auto queries = random_queries(6, 40, 32);
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap(theta, &rm).is_ok());
  int smoothed = 0, shared_smoothed = 0;
  for (int mode = 0; mode < 3; ++mode) {
    double fake = 0.0;
    QueryServiceDef def;
    def.max_active = 3;
    if (mode > 0) def.clock = [&] { return fake += 1.0; };
    QueryService service(world, def);
    std::vector<RequestId> ids;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      RequestOptions o;
      o.roadmap = theta;
      o.smooth = true;
      o.shared_goal = i % 4 == 0;
      // (Mode 2: each finished request costs 30 us more, so that a smoothing
      // no longer fits at the end of a tick and waits for the next.)
      if (mode == 2) o.on_done = [&](RequestId, const PathResult&) { fake += 30.0; };
      ids.push_back(service.request(queries[i].first, queries[i].second, std::move(o)));
    }
    int ticks = 0;
    while (service.pending() > 0) {
      service.tick(mode == 0 ? TickBudget{3} : TickBudget{std::numeric_limits<std::uint64_t>::max(), 60.0});
      ASSERT_LT(++ticks, 200000);
    }
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const PathResult* r = service.result(ids[i]);
      ASSERT_NE(r, nullptr);
      PathQuery q{queries[i].first, queries[i].second};
      q.smooth = true;
      const PathResult whole = world.find_path(q, theta);
      const std::string where = "mode " + std::to_string(mode) + " request " + std::to_string(i);
      EXPECT_EQ(r->status, whole.status) << where;
      if (i % 4 == 0) {
        // Read off the tree: a shortest path of the graph, maybe another of
        // the same length (to rounding), smoothed as find_path smooths.
        EXPECT_NEAR(r->unsmoothed_length, whole.unsmoothed_length, 1e-9 * whole.unsmoothed_length) << where;
        EXPECT_LE(r->length, r->unsmoothed_length) << where;
        if (r->status == StatusCode::ok) {
          EXPECT_TRUE(rm->path_valid(r->path)) << where;
          EXPECT_EQ(r->path.front(), whole.path.front()) << where;
          EXPECT_EQ(r->path.back(), whole.path.back()) << where;
        }
        if (r->length < r->unsmoothed_length) ++shared_smoothed;
      } else {
        EXPECT_EQ(r->length, whole.length) << where;
        EXPECT_EQ(r->unsmoothed_length, whole.unsmoothed_length) << where;
        EXPECT_EQ(r->path, whole.path) << where;
      }
      if (whole.length < whole.unsmoothed_length) ++smoothed;
    }
  }
  EXPECT_GT(smoothed, 30);        // smoothing shortened many of them (a third of them per mode)
  EXPECT_GT(shared_smoothed, 6);  // and many of those a tree served
}

// Ticks a service with a time budget (on an injected clock) until nothing is
// pending: the ticks, the requests finished, and the ticks that ended past
// the budget by more than the readings that stop a tick.
struct TimedRun {
  int ticks = 0, overran = 0, finished = 0;
};
TimedRun serve_timed(QueryService& service, double budget) {
  TimedRun run;
  while (service.pending() > 0 && run.ticks < 100000) {
    const TickReport rep = service.tick(TickBudget{std::numeric_limits<std::uint64_t>::max(), budget});
    run.finished += static_cast<int>(rep.finished);
    if (rep.micros > budget + 3.0) ++run.overran;
    ++run.ticks;
  }
  return run;
}

// Under a time budget a large unit starts only when the cost measured for
// its kind fits in what is left of the tick. Here the clock advances one
// microsecond per reading and every smoothed request costs 40 more (its
// callback, called within the smoothing's unit), so a smoothing costs about
// 41: once one has been measured, no tick ends past its 100-microsecond
// budget by more than the readings that stop it. The same for a crowd whose
// tree smooths each path as it hands it out. Starting each smoothing
// wherever it fell overran in 20 ticks (own searches) and 18 (the tree).
TEST(QueryService, LargeUnitsWaitForATickWithRoom) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(9, 32, 25)).is_ok());
  const RoadmapOptions theta{{GraphKind::theta, 12}};
  const auto queries = random_queries(10, 60, 32);
  for (bool shared : {false, true}) {
    double fake = 0.0;
    QueryServiceDef def;
    def.max_active = 4;
    def.clock = [&] { return fake += 1.0; };
    QueryService service(world, def);
    for (const auto& [a, b] : queries) {
      RequestOptions o;
      o.roadmap = theta;
      o.smooth = true;
      o.shared_goal = shared;
      o.on_done = [&](RequestId, const PathResult& r) {
        // (A path that was smoothed: the others end in a join or failed.)
        if (r.status == StatusCode::ok && (r.path.size() > 2 || r.length < r.unsmoothed_length)) fake += 40.0;
      };
      service.request(a, shared ? Vec2{16, 16} : b, std::move(o));
    }
    const TimedRun run = serve_timed(service, 100.0);
    EXPECT_EQ(run.finished, 60) << (shared ? "shared" : "own");
    EXPECT_LE(run.overran, 1) << (shared ? "shared" : "own");  // the first smoothing, before one was measured
    EXPECT_GT(run.ticks, 25) << (shared ? "shared" : "own");   // each finish takes 41 of a 100 us tick
  }
}

// A smoothing that waits must not wait forever. Here each smoothed path
// costs about a whole 100 us budget (its callback), and one more agent
// heads for the shared goal every tick. The tree hands out what is settled
// before it joins new starts, so a waiting smoothing is the first unit of
// the next tick and runs: the crowd keeps up, one path per tick. (Handing
// out only after the joins left it behind them for good: 1 of 300.)
TEST(QueryService, WaitingSmoothingsKeepUpWithArrivals) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(9, 32, 25)).is_ok());
  double fake = 0.0;
  QueryServiceDef def;
  def.clock = [&] { return fake += 1.0; };
  QueryService service(world, def);
  RequestOptions o;
  o.roadmap = {{GraphKind::theta, 12}};
  o.smooth = true;
  o.shared_goal = true;
  int finished = 0;
  o.on_done = [&](RequestId, const PathResult& r) {
    ++finished;
    if (r.status == StatusCode::ok && (r.path.size() > 2 || r.length < r.unsmoothed_length)) fake += 99.0;
  };
  const auto queries = random_queries(21, 300, 32);
  for (const auto& [a, b] : queries) {
    service.request(a, {16, 16}, o);
    service.tick(TickBudget{std::numeric_limits<std::uint64_t>::max(), 100.0});
  }
  EXPECT_GT(finished, 250) << finished;
}

// The same for joins: in an open room every start sees its goal, so each
// request is answered by its join, which here costs 41 us with the
// callback. After the first join of each slot (its roadmap might have been
// built in it, so it is not measured) and the first measured one, no tick
// overruns.
TEST(QueryService, JoinsWaitForATickWithRoom) {
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {30, 0}, {30, 30}, {0, 30}}).is_ok());
  double fake = 0.0;
  QueryServiceDef def;
  def.max_active = 2;
  def.clock = [&] { return fake += 1.0; };
  QueryService service(world, def);
  for (const auto& [a, b] : random_queries(77, 50, 28)) {
    RequestOptions o;
    o.on_done = [&](RequestId, const PathResult&) { fake += 40.0; };
    service.request({a.x + 1.0, a.y + 1.0}, {b.x + 1.0, b.y + 1.0}, std::move(o));
  }
  const TimedRun run = serve_timed(service, 100.0);
  EXPECT_EQ(run.finished, 50);
  EXPECT_LE(run.overran, 2);  // the slots' unmeasured first joins
  EXPECT_GE(run.ticks, 25);   // two joins of 41 us fit in a tick
}

TEST(QueryService, PriorityFirstAndAgeingPreventsStarvation) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(21, 32, 30)).is_ok());
  const auto queries = random_queries(22, 200, 32);
  QueryServiceDef def;
  def.max_active = 1;  // one search at a time: the order is all that matters
  def.ageing_ticks = 4;
  QueryService service(world, def);
  RequestOptions low;
  low.priority = 0;
  const RequestId starving = service.request(queries[0].first, queries[0].second, low);
  std::size_t next = 1;
  int ticks = 0;
  // A stream of higher-priority requests, one new each tick.
  while (service.status(starving) == StatusCode::in_progress && ticks < 5000) {
    RequestOptions high;
    high.priority = 5;
    if (next < queries.size()) {
      service.request(queries[next].first, queries[next].second, high);
      ++next;
    }
    service.tick(TickBudget{4});
    ++ticks;
  }
  EXPECT_NE(service.status(starving), StatusCode::in_progress) << "the low-priority request starved";
  // With ageing every 4 ticks it overtakes the priority-5 stream after about
  // 20 ticks plus its own work.
  EXPECT_LT(ticks, 400);
}

TEST(QueryService, CancelAndCallbacks) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(31)).is_ok());
  QueryService service(world);
  int called = 0;
  RequestOptions opts;
  opts.on_done = [&](RequestId, const PathResult&) { ++called; };
  const auto q = random_queries(32, 3);
  const RequestId a = service.request(q[0].first, q[0].second, opts);
  const RequestId b = service.request(q[1].first, q[1].second, opts);
  EXPECT_EQ(service.status(a), StatusCode::in_progress);
  ASSERT_TRUE(service.cancel(b).is_ok());
  EXPECT_EQ(service.status(b), StatusCode::cancelled);
  while (service.pending() > 0) service.tick(TickBudget{2});
  EXPECT_EQ(called, 1);
  EXPECT_NE(service.status(a), StatusCode::in_progress);
  ASSERT_TRUE(service.release(a).is_ok());
  EXPECT_EQ(service.status(a), StatusCode::not_found);
  EXPECT_EQ(service.cancel(a).code, StatusCode::not_found);
  // A bad request finishes with its error instead of failing the call.
  const RequestId bad = service.request({NAN, 0}, {1, 1});
  service.tick({});
  EXPECT_EQ(service.status(bad), StatusCode::invalid_input);
}

TEST(QueryService, DeterministicTickByTick) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(41, 32, 28)).is_ok());
  const auto queries = random_queries(42, 60, 32);
  auto run = [&] {
    QueryServiceDef def;
    def.max_active = 3;
    QueryService service(world, def);
    std::vector<std::pair<int, std::size_t>> finished;  // (tick, request)
    int tick = 0;
    std::vector<RequestId> ids;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      RequestOptions o;
      o.priority = static_cast<int>(i % 3);
      o.on_done = [&finished, &tick, i](RequestId, const PathResult&) { finished.emplace_back(tick, i); };
      ids.push_back(service.request(queries[i].first, queries[i].second, o));
    }
    while (service.pending() > 0) {
      service.tick(TickBudget{7});
      ++tick;
    }
    return finished;
  };
  EXPECT_EQ(run(), run());
}

TEST(QueryService, WorldChangesRestartSearchesOnTheNewRoadmap) {
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {40, 0}, {40, 20}, {0, 20}}).is_ok());
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("pillar", {{18, 6}, {22, 6}, {22, 14}, {18, 14}}))
                  .is_ok());
  QueryService service(world);
  const RequestId id = service.request({2, 10}, {38, 10});
  service.tick(TickBudget{1});  // started on the old roadmap
  // A wall appears across the lower way round, and one across the upper way.
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("door", {{19, 0}, {21, 0}, {21, 6}, {19, 6}})).is_ok());
  while (service.pending() > 0) service.tick(TickBudget{1});
  const PathResult* r = service.result(id);
  ASSERT_NE(r, nullptr);
  const PathResult fresh = world.find_path({{2, 10}, {38, 10}});
  EXPECT_EQ(r->status, fresh.status);
  EXPECT_EQ(r->path, fresh.path);
  EXPECT_EQ(r->roadmap_version, world.version());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  EXPECT_TRUE(rm->path_valid(r->path));
}

}  // namespace

// prepare() between ticks (more roadmap options at level load, or again
// while agents are under way) leaves every search in progress and every
// kept shared-goal tree as it was: the same results in the same ticks as
// without it. (It once emptied the open lists of running searches, which
// then answered unreachable.)
TEST(QueryService, PrepareBetweenTicksChangesNoResult) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(random_grid(11, 40, 25)).is_ok());
  ASSERT_TRUE(world.add_offmesh_link({"ladder", {2, 38}, {38, 2}, true, 30.0, true}).is_ok());
  const auto queries = random_queries(12, 24, 40);
  RoadmapOptions theta;
  ASSERT_TRUE(parse_graph_spec("theta:12", &theta.graph).is_ok());
  struct Outcome {
    StatusCode status;
    double length;
    std::size_t points;
    int tick;
  };
  auto serve = [&](bool prepare_between) {
    QueryServiceDef def;
    def.max_active = 3;
    QueryService service(world, def);
    std::vector<RequestId> ids;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      RequestOptions o;
      o.shared_goal = i % 3 == 0;  // a third of them share goal (40, 40) or (0, 0)
      const Vec2 goal = o.shared_goal ? Vec2{i % 2 ? 40.0 : 0.0, i % 2 ? 40.0 : 0.0} : queries[i].second;
      ids.push_back(service.request(queries[i].first, goal, o));
    }
    std::vector<Outcome> out(ids.size(), Outcome{StatusCode::in_progress, 0.0, 0, -1});
    for (int tick = 0; service.pending() > 0 && tick < 100000; ++tick) {
      if (prepare_between && tick % 5 == 2) {
        EXPECT_TRUE(service.prepare(tick % 2 ? theta : RoadmapOptions{}).is_ok());
      }
      service.tick(TickBudget{4});
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (out[i].tick >= 0 || service.status(ids[i]) == StatusCode::in_progress) continue;
        const PathResult* r = service.result(ids[i]);
        out[i] = {r->status, r->length, r->path.size(), tick};
      }
    }
    return out;
  };
  const std::vector<Outcome> plain = serve(false), prepared = serve(true);
  std::size_t found = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(prepared[i].status, plain[i].status) << "request " << i;
    EXPECT_EQ(prepared[i].length, plain[i].length) << "request " << i;
    EXPECT_EQ(prepared[i].points, plain[i].points) << "request " << i;
    EXPECT_EQ(prepared[i].tick, plain[i].tick) << "request " << i;
    found += plain[i].status == StatusCode::ok ? 1 : 0;
  }
  EXPECT_GT(found, queries.size() / 2);
}
