// Shared-goal trees and partial results in the query service: a crowd's
// paths read off one tree equal each agent's own exact search in length (and
// are valid), whatever the budgets; the tree expands far less than the
// individual searches; results are deterministic tick by tick. Partial
// results end at the reached point closest to the goal and are valid.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "navcore/query_service.h"
#include "navcore/world.h"
#include "random_grid.h"

namespace {

using namespace navcore;

std::vector<Vec2> crowd(std::uint32_t seed, int count, int size) {
  std::mt19937 rng(seed);
  std::vector<Vec2> out;
  for (int i = 0; i < count; ++i) {
    // Cell centres and lattice points both: joins at nodes and in the open.
    const double offset = i % 2 == 0 ? 0.5 : 0.0;
    out.push_back({static_cast<double>(rng() % static_cast<unsigned>(size)) + offset,
                   static_cast<double>(rng() % static_cast<unsigned>(size)) + offset});
  }
  return out;
}

TEST(SharedGoal, CrowdPathsEqualIndividualSearches) {
  for (std::uint32_t seed : {3u, 4u, 5u}) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(seed, 28, 30)).is_ok());
    if (seed == 5) {  // with links, one of them one-way
      OffMeshLinkDef a{"tp", {1, 1}, {27, 27}, false, 2.0, true};
      OffMeshLinkDef b{"ladder", {14, 0}, {14, 28}, true, 40.0, true};
      ASSERT_TRUE(world.add_offmesh_link(a).is_ok());
      ASSERT_TRUE(world.add_offmesh_link(b).is_ok());
    }
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
    const Vec2 rally{14.5, 14.5};
    const auto starts = crowd(seed * 10, 60, 28);
    for (std::uint64_t budget : {2u, 25u, 100000u}) {
      QueryService service(world);
      RequestOptions o;
      o.shared_goal = true;
      std::vector<RequestId> ids;
      for (const Vec2& s : starts) ids.push_back(service.request(s, rally, o));
      std::uint64_t tree_expansions = 0;
      int ticks = 0;
      while (service.pending() > 0) {
        const TickReport rep = service.tick(TickBudget{budget});
        ASSERT_LE(rep.expansions, budget);
        tree_expansions += rep.expansions;
        ASSERT_LT(++ticks, 100000);
      }
      std::uint64_t individual_expansions = 0;
      int found = 0;
      for (std::size_t i = 0; i < starts.size(); ++i) {
        const PathResult* r = service.result(ids[i]);
        ASSERT_NE(r, nullptr);
        const PathResult own = world.find_path({starts[i], rally, SearchAlgorithm::dijkstra});
        individual_expansions += own.expanded;
        ASSERT_EQ(r->status, own.status) << "seed " << seed << " agent " << i;
        if (own.status != StatusCode::ok) continue;
        ++found;
        EXPECT_NEAR(r->length, own.length, 1e-9 * (1 + own.length)) << "seed " << seed << " agent " << i;
        EXPECT_EQ(r->path.front(), own.path.front());
        EXPECT_EQ(r->path.back(), own.path.back());
        EXPECT_EQ(r->links.size(), own.links.size());
        if (r->links.empty()) {
          EXPECT_TRUE(rm->path_valid(r->path)) << "seed " << seed << " agent " << i;
        }
      }
      EXPECT_GT(found, 30);
      // One tree instead of sixty searches.
      EXPECT_LT(tree_expansions * 4, individual_expansions);
    }
  }
}

// A crowd on a spanner asking for smoothed paths: the tree smooths each one
// as it hands it out, between the pieces that take links. Where the tree's
// raw path is the request's own search's, the smoothed path is find_path's
// to the last bit, links included. Every one is a spanner path no longer
// than its own search's, made no longer by smoothing, never shorter than
// the exact optimum, valid stretch by stretch between its links, with the
// same ends; many get shorter.
TEST(SharedGoal, SmoothedCrowdPathsOnASpanner) {
  int shortened = 0, took_links = 0, same_raw = 0;
  auto link_ids = [](const PathResult& r) {
    std::vector<std::pair<std::uint32_t, std::uint64_t>> ids;
    for (const PathLinkPiece& piece : r.links) ids.emplace_back(piece.piece, piece.link.value);
    return ids;
  };
  for (std::uint32_t seed : {6u, 5u}) {
    NavWorld world;
    ASSERT_TRUE(world.set_grid(test::random_grid(seed, 28, 25)).is_ok());
    if (seed == 5) {  // with links, one of them one-way
      // (The ladder first: the teleporter most paths take is link 1, not 0.)
      ASSERT_TRUE(world.add_offmesh_link({"ladder", {14, 0}, {14, 28}, true, 40.0, true}).is_ok());
      ASSERT_TRUE(world.add_offmesh_link({"tp", {1, 1}, {27, 27}, false, 2.0, true}).is_ok());
    }
    const RoadmapOptions theta{{GraphKind::theta, 12}};
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(theta, &rm).is_ok());
    // (Towards the teleporter's exit, so that the starts near its entry take it.)
    const Vec2 rally = seed == 5 ? Vec2{25.5, 25.5} : Vec2{14.5, 14.5};
    const auto starts = crowd(seed * 7, 60, 28);
    // Mode 0: expansion budget; 1: time budget (injected clock); 2: the
    // tree's raw paths (no smoothing).
    auto serve = [&](int mode) {
      double fake = 0.0;
      QueryServiceDef def;
      if (mode == 1) def.clock = [&] { return fake += 1.0; };
      QueryService service(world, def);
      RequestOptions o;
      o.roadmap = theta;
      o.shared_goal = true;
      o.smooth = mode != 2;
      std::vector<RequestId> ids;
      for (const Vec2& s : starts) ids.push_back(service.request(s, rally, o));
      for (int ticks = 0; service.pending() > 0 && ticks < 100000; ++ticks) {
        service.tick(mode == 1 ? TickBudget{std::numeric_limits<std::uint64_t>::max(), 30.0}
                               : TickBudget{25});
      }
      std::vector<PathResult> out;
      for (RequestId id : ids) out.push_back(service.result(id) ? *service.result(id) : PathResult{});
      return out;
    };
    const std::vector<PathResult> raw = serve(2);
    for (int mode = 0; mode < 2; ++mode) {
      const std::vector<PathResult> results = serve(mode);
      for (std::size_t i = 0; i < starts.size(); ++i) {
        const PathResult* r = &results[i];
        PathQuery q{starts[i], rally};
        q.smooth = true;
        const PathResult own = world.find_path(q, theta);
        q.smooth = false;
        const PathResult own_raw = world.find_path(q, theta);
        const std::string where =
            "seed " + std::to_string(seed) + " mode " + std::to_string(mode) + " agent " + std::to_string(i);
        ASSERT_EQ(r->status, own.status) << where;
        if (own.status != StatusCode::ok) continue;
        if (raw[i].path == own_raw.path && link_ids(raw[i]) == link_ids(own_raw)) {
          ++same_raw;
          EXPECT_EQ(r->path, own.path) << where;
          EXPECT_EQ(r->length, own.length) << where;
          EXPECT_EQ(link_ids(*r), link_ids(own)) << where;
        }
        const PathResult exact = world.find_path({starts[i], rally});
        // (A tree joins a start to every node it sees and its own search
        // only to those not hidden behind a grazed one, so the tree's graph
        // holds the search's, and its path may be the shorter one.)
        EXPECT_LE(r->unsmoothed_length, own.unsmoothed_length * (1 + 1e-9)) << where;
        EXPECT_LE(r->length, r->unsmoothed_length) << where;
        EXPECT_GE(r->length, exact.length * (1 - 1e-9)) << where;
        EXPECT_EQ(r->path.front(), own.path.front()) << where;
        EXPECT_EQ(r->path.back(), own.path.back()) << where;
        EXPECT_EQ(r->links.size(), own.links.size()) << where;
        // Each walked stretch (between the pieces that take links) is valid.
        std::size_t first = 0;
        for (std::size_t l = 0; l <= r->links.size(); ++l) {
          const std::size_t last = l < r->links.size() ? r->links[l].piece : r->path.size() - 1;
          const std::vector<Vec2> stretch(r->path.begin() + static_cast<std::ptrdiff_t>(first),
                                          r->path.begin() + static_cast<std::ptrdiff_t>(last + 1));
          if (stretch.size() >= 2) {
            EXPECT_TRUE(rm->path_valid(stretch)) << where << " stretch " << l;
          }
          first = last + 1;
        }
        if (r->length < r->unsmoothed_length * (1 - 1e-9)) ++shortened;
        if (!r->links.empty()) ++took_links;
      }
    }
  }
  EXPECT_GT(shortened, 60);
  EXPECT_GT(took_links, 4);
  EXPECT_GT(same_raw, 60);  // most raw paths are the own search's
}

TEST(SharedGoal, LaterRequestsAttachToTheGrownTreeAndRunsAreDeterministic) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(test::random_grid(8, 30, 28)).is_ok());
  const auto starts = crowd(80, 40, 30);
  const Vec2 rally_a{3.5, 3.5}, rally_b{26.5, 20.5};
  auto run = [&] {
    QueryServiceDef def;
    def.max_shared_goals = 1;  // the two goals take turns in one tree
    QueryService service(world, def);
    std::vector<std::pair<int, std::size_t>> finished;
    int tick = 0;
    std::vector<RequestId> ids;
    for (std::size_t i = 0; i < starts.size(); ++i) {
      RequestOptions o;
      o.shared_goal = true;
      o.priority = static_cast<int>(i % 2);
      o.on_done = [&finished, &tick, i](RequestId, const PathResult&) { finished.emplace_back(tick, i); };
      ids.push_back(service.request(starts[i], i < 30 ? rally_a : rally_b, o));
    }
    while (service.pending() > 0) {
      service.tick(TickBudget{9});
      ++tick;
    }
    for (std::size_t i = 0; i < starts.size(); ++i) {
      const PathResult own = world.find_path({starts[i], i < 30 ? rally_a : rally_b});
      EXPECT_EQ(service.result(ids[i])->status, own.status);
      if (own.status == StatusCode::ok) {
        EXPECT_NEAR(service.result(ids[i])->length, own.length, 1e-9 * own.length);
      }
    }
    return finished;
  };
  const auto first = run();
  EXPECT_EQ(first.size(), starts.size());
  EXPECT_EQ(first, run());
}

TEST(SharedGoal, TimeBudgetOverrunsByAtMostOneUnit) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(test::random_grid(13u, 40, 25)).is_ok());
  std::shared_ptr<const Roadmap> warm;
  ASSERT_TRUE(world.roadmap({}, &warm).is_ok());
  // One microsecond per clock reading, and the clock is read before every
  // unit of work (a join, an expansion, handing out a path) but a turn's
  // first: a budget of 20 allows 20 units, plus the one begun at the limit.
  double fake = 0.0;
  QueryServiceDef def;
  def.clock = [&] { return fake += 1.0; };
  QueryService service(world, def);
  RequestOptions o;
  o.shared_goal = true;
  for (const Vec2& s : crowd(130, 80, 40)) service.request(s, {20.5, 20.5}, o);
  int ticks = 0;
  while (service.pending() > 0 && ticks < 100000) {
    const double before = fake;
    const TickReport rep = service.tick(TickBudget{std::numeric_limits<std::uint64_t>::max(), 20.0});
    EXPECT_LE(rep.expansions + rep.finished, 21u);
    EXPECT_LE(fake - before, 24.0);  // the clock readings bound the units
    ++ticks;
  }
  EXPECT_EQ(service.pending(), 0u);
  EXPECT_GT(ticks, 10);
}

TEST(SharedGoal, BlockedGoalAndStartsAndCancel) {
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {20, 0}, {20, 20}, {0, 20}}).is_ok());
  ASSERT_TRUE(
      world.add_obstacle(ObstacleDef::make_polygon("box", {{8, 8}, {12, 8}, {12, 12}, {8, 12}})).is_ok());
  QueryService service(world);
  RequestOptions o;
  o.shared_goal = true;
  const RequestId into_box = service.request({1, 1}, {10, 10}, o);
  const RequestId from_box = service.request({10, 10}, {19, 19}, o);
  const RequestId fine = service.request({1, 19}, {19, 19}, o);
  const RequestId same = service.request({19, 19}, {19, 19}, o);
  const RequestId dropped = service.request({1, 2}, {19, 19}, o);
  ASSERT_TRUE(service.cancel(dropped).is_ok());
  while (service.pending() > 0) service.tick(TickBudget{1});
  EXPECT_EQ(service.status(into_box), StatusCode::goal_blocked);
  EXPECT_EQ(service.status(from_box), StatusCode::start_blocked);
  EXPECT_EQ(service.status(fine), StatusCode::ok);
  EXPECT_EQ(service.status(same), StatusCode::ok);
  EXPECT_EQ(service.result(same)->path.size(), 1u);
  EXPECT_EQ(service.status(dropped), StatusCode::cancelled);
  EXPECT_DOUBLE_EQ(service.result(fine)->length, 18.0);
}

TEST(PartialResults, UnreachableGoalGivesThePathToTheClosestReachedPoint) {
  // The goal sits inside a closed ring of walls: nothing reaches it.
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {40, 0}, {40, 30}, {0, 30}}).is_ok());
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("pillar", {{10, 5}, {14, 5}, {14, 25}, {10, 25}}))
                  .is_ok());
  ObstacleDef ring = ObstacleDef::make_polygon("ring", {{24, 8}, {36, 8}, {36, 22}, {24, 22}});
  ring.holes.push_back({{26, 10}, {34, 10}, {34, 20}, {26, 20}});
  ASSERT_TRUE(world.add_obstacle(ring).is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  const Vec2 start{2, 15}, goal{30, 15};
  EXPECT_EQ(world.find_path({start, goal}).status, StatusCode::unreachable);
  for (auto algorithm : {SearchAlgorithm::astar, SearchAlgorithm::dijkstra}) {
    PathQuery q{start, goal, algorithm};
    q.allow_partial = true;
    const PathResult r = world.find_path(q);
    ASSERT_EQ(r.status, StatusCode::partial);
    EXPECT_EQ(r.partial_cause, StatusCode::unreachable);
    EXPECT_TRUE(rm->path_valid(r.path));
    // Brute force: the reachable roadmap node nearest the goal.
    double nearest = distance(start, goal);
    for (std::uint32_t v = 0; v < rm->node_count(); ++v) {
      const Vec2 p = rm->node_position(v);
      if (world.find_path({start, p}).status == StatusCode::ok)
        nearest = std::min(nearest, distance(p, goal));
    }
    EXPECT_DOUBLE_EQ(distance(r.path.back(), goal), nearest);
    EXPECT_NEAR(r.length, world.find_path({start, r.path.back()}).length, 1e-9);
  }
}

TEST(PartialResults, ExpansionLimitGivesAValidPartialPathThroughTheService) {
  NavWorld world;
  ASSERT_TRUE(world.set_grid(test::random_grid(12, 32, 30)).is_ok());
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
  const auto points = crowd(120, 40, 32);
  QueryService service(world);
  std::vector<RequestId> ids;
  for (std::size_t i = 0; i + 1 < points.size(); i += 2) {
    RequestOptions o;
    o.allow_partial = true;
    o.shared_goal = true;  // ignored: a partial path needs its own search
    o.max_expansions = 6;
    ids.push_back(service.request(points[i], points[i + 1], o));
  }
  while (service.pending() > 0) service.tick(TickBudget{4});
  int partial = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const PathResult* r = service.result(ids[k]);
    ASSERT_NE(r, nullptr);
    if (r->status != StatusCode::partial) {
      EXPECT_NE(r->status, StatusCode::unreachable);  // partial was asked for
      continue;
    }
    ++partial;
    EXPECT_LE(r->expanded, 6u);
    EXPECT_TRUE(rm->path_valid(r->path));
    EXPECT_NEAR(r->length, world.find_path({points[2 * k], r->path.back()}).length, 1e-9);
    EXPECT_LE(distance(r->path.back(), points[2 * k + 1]), distance(points[2 * k], points[2 * k + 1]));
  }
  EXPECT_GT(partial, 5);
  // Without allow_partial the limit fails the request.
  NavWorld pillar;
  ASSERT_TRUE(pillar.set_boundary({{0, 0}, {40, 0}, {40, 30}, {0, 30}}).is_ok());
  ASSERT_TRUE(
      pillar.add_obstacle(ObstacleDef::make_polygon("p", {{10, 5}, {14, 5}, {14, 25}, {10, 25}})).is_ok());
  QueryService strict_service(pillar);
  RequestOptions strict;
  strict.max_expansions = 1;
  const RequestId id = strict_service.request({2, 15}, {38, 15}, strict);
  while (strict_service.pending() > 0) strict_service.tick({});
  EXPECT_EQ(strict_service.status(id), StatusCode::out_of_budget);
}

}  // namespace
