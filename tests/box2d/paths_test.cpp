// Paths over an ingested Box2D world, checked by Box2D itself: every segment
// of every path is ray cast against the b2World (core shapes) and must touch
// nothing, and keep the 0.01 skin clearance from every core shape.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "box2d_test_support.h"
#include "navcore/box2d.h"
#include "navcore/world.h"

namespace navcore::box2d {
namespace {

using test::MixedScene;
using test::Oracle;

constexpr double kSkin = b2_polygonRadius;
// Float rounding of Box2D data and the core's fixed-point snapping.
constexpr double kTiny = 1e-6;
// The blocked region extends at most the arc / circle tolerance beyond the
// skin (Oracle::margin below that is blocked, above it free).
constexpr double kMaxInflation = 1e-3 + kTiny;

WorldDef quiet_world() {
  WorldDef def;
  def.build_threads = 1;
  return def;
}

struct Counts {
  int found = 0, unreachable = 0, start_blocked = 0, goal_blocked = 0;
};

// Checks one path against the oracle (gtest failures on violations).
void check_path(const Oracle& oracle, const PathQuery& q, const PathResult& r, double min_margin) {
  ASSERT_FALSE(r.path.empty());
  // The core snaps coordinates to its fixed-point grid (step 2^-31).
  EXPECT_LE(distance(r.path.front(), q.start), 1e-9);
  EXPECT_LE(distance(r.path.back(), q.goal), 1e-9);
  double len = 0.0;
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
    const Vec2 a = r.path[i], b = r.path[i + 1];
    len += distance(a, b);
    std::string why;
    EXPECT_FALSE(oracle.box2d_blocks(a, b, &why)) << test::describe(a, b) << ": " << why;
    const double c = oracle.margin(a, b);
    EXPECT_GE(c, min_margin) << test::describe(a, b);
  }
  EXPECT_NEAR(len, r.length, 1e-9 * (1.0 + len));
}

Counts run_random_queries(MixedScene& scene, NavWorld& nav, const Oracle& oracle, int pairs,
                          std::uint64_t seed, double min_margin) {
  Counts counts;
  test::Rng rng(seed);
  std::shared_ptr<const Roadmap> roadmap;
  EXPECT_TRUE(nav.roadmap({}, &roadmap).is_ok());
  for (int i = 0; i < pairs; ++i) {
    PathQuery q;
    q.start = {rng.uniform(0.0, 42.0), rng.uniform(0.0, 30.0)};
    q.goal = {rng.uniform(0.0, 42.0), rng.uniform(0.0, 30.0)};
    // Every eighth goal is put in the closed room.
    if (i % 8 == 3) q.goal = {rng.uniform(35.5, 38.5), rng.uniform(13.5, 16.5)};
    const PathResult r = nav.find_path(q);
    const double cs = oracle.margin(q.start), cg = oracle.margin(q.goal);
    switch (r.status) {
      case StatusCode::ok: {
        ++counts.found;
        EXPECT_GE(cs, min_margin);
        EXPECT_GE(cg, min_margin);
        EXPECT_EQ(scene.in_room(q.start), scene.in_room(q.goal)) << test::describe(q.start, q.goal);
        check_path(oracle, q, r, min_margin);
        if (roadmap) {
          EXPECT_TRUE(roadmap->path_valid(r.path));
        }
        break;
      }
      case StatusCode::unreachable:
        ++counts.unreachable;
        EXPECT_NE(scene.in_room(q.start), scene.in_room(q.goal)) << test::describe(q.start, q.goal);
        break;
      case StatusCode::start_blocked:
        ++counts.start_blocked;
        EXPECT_LT(cs, kMaxInflation) << test::describe(q.start, q.goal);
        break;
      case StatusCode::goal_blocked:
        ++counts.goal_blocked;
        EXPECT_LT(cg, kMaxInflation) << test::describe(q.start, q.goal);
        EXPECT_GE(cs, min_margin);
        break;
      default:
        ADD_FAILURE() << "status " << to_string(r.status) << ": " << r.message;
    }
    // A free start or goal (away from the inflation band) is never reported blocked.
    if (cs >= kMaxInflation) {
      EXPECT_NE(r.status, StatusCode::start_blocked);
    }
    if (cg >= kMaxInflation && cs >= kMaxInflation) {
      EXPECT_NE(r.status, StatusCode::goal_blocked);
    }
  }
  return counts;
}

TEST(Box2DPaths, OracleSeesEveryKindOfFixture) {
  // The oracle itself must catch crossings, or the path checks prove nothing.
  MixedScene scene;
  Oracle oracle;
  oracle.world = &scene.world;
  oracle.mask = MixedScene::kMask;
  oracle.scan();
  const auto blocked = [&](Vec2 a, Vec2 b) { return oracle.box2d_blocks(a, b, nullptr); };
  EXPECT_TRUE(blocked({3.0, 5.0}, {7.0, 5.0})) << "through a box";
  EXPECT_TRUE(blocked({5.0, 5.0}, {5.1, 5.1})) << "inside a box (rays starting inside miss)";
  EXPECT_TRUE(blocked({12.0, 14.0}, {17.0, 14.0})) << "through the circle";
  EXPECT_TRUE(blocked({14.4, 14.0}, {14.6, 14.1})) << "inside the circle";
  EXPECT_TRUE(blocked({24.0, 13.0}, {24.0, 16.0})) << "across the open chain";
  const Vec2 in_loop = test::to_nav(scene.body[6]->GetWorldPoint({0.7f, 3.0f}));
  EXPECT_TRUE(blocked(in_loop, in_loop + Vec2{0.1, 0.0})) << "inside the loop";
  EXPECT_TRUE(blocked({4.0, 21.0}, {4.0, 24.0})) << "across the edge";
  EXPECT_TRUE(blocked({39.0, 6.0}, {41.0, 6.0})) << "across the one-sided edge, from the front";
  EXPECT_TRUE(blocked({41.0, 6.0}, {39.0, 6.0})) << "and from behind";
  EXPECT_FALSE(blocked({9.0, 24.0}, {15.0, 24.0})) << "through the sensor";
  EXPECT_FALSE(blocked({17.0, 24.0}, {23.0, 24.0})) << "through the filtered box";
  EXPECT_FALSE(blocked({25.0, 24.0}, {31.0, 24.0})) << "through the dynamic box";
  EXPECT_LT(oracle.margin({6.005, 5.0}), 0.0) << "within the skin";
  EXPECT_GT(oracle.margin({6.02, 5.0}), 0.0);
}

TEST(Box2DPaths, RandomQueriesAgreeWithBox2DRayCasts) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  IngestOptions options;
  options.obstacle_category_mask = MixedScene::kMask;
  ASSERT_TRUE(ingest(scene.world, nav, options).is_ok());
  Oracle oracle;
  oracle.world = &scene.world;
  oracle.mask = MixedScene::kMask;
  oracle.scan();
  ASSERT_EQ(oracle.loop_interiors.size(), 1u);

  const Counts c = run_random_queries(scene, nav, oracle, 400, 20240611, -kTiny);
  // The mix must exercise every outcome.
  EXPECT_GT(c.found, 200);
  EXPECT_GT(c.unreachable, 10);
  EXPECT_GT(c.start_blocked + c.goal_blocked, 5);
}

TEST(Box2DPaths, ExpectedStatuses) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  IngestOptions options;
  options.obstacle_category_mask = MixedScene::kMask;
  ASSERT_TRUE(ingest(scene.world, nav, options).is_ok());
  const Vec2 free_point{1.0, 1.0};
  // Goal inside a box, the circle, the loop's interior, the room's wall.
  EXPECT_EQ(nav.find_path({free_point, {5.0, 5.0}}).status, StatusCode::goal_blocked);
  EXPECT_EQ(nav.find_path({{14.5, 14.0}, free_point}).status, StatusCode::start_blocked);
  const b2Vec2 in_loop = scene.body[6]->GetWorldPoint({0.7f, 3.0f});
  EXPECT_EQ(nav.find_path({free_point, test::to_nav(in_loop)}).status, StatusCode::goal_blocked);
  EXPECT_EQ(nav.find_path({free_point, {37.0, 17.0}}).status, StatusCode::goal_blocked);
  // Within the skin of a box (0.005 outside its core): blocked with the skin.
  EXPECT_EQ(nav.find_path({free_point, {6.005, 5.0}}).status, StatusCode::goal_blocked);
  // Inside the room: unreachable from outside, reachable from inside.
  EXPECT_EQ(nav.find_path({free_point, {37.0, 15.0}}).status, StatusCode::unreachable);
  EXPECT_EQ(nav.find_path({{36.0, 14.0}, {38.0, 16.0}}).status, StatusCode::ok);
  // Sensors, filtered fixtures and dynamic bodies do not block: straight lines through them.
  for (const Vec2 through : {Vec2{12.0, 24.0}, Vec2{20.0, 24.0}, Vec2{28.0, 24.0}}) {
    const PathResult r = nav.find_path({through - Vec2{3.0, 0.0}, through + Vec2{3.0, 0.0}});
    ASSERT_EQ(r.status, StatusCode::ok) << r.message;
    EXPECT_EQ(r.path.size(), 2u);
  }
}

TEST(Box2DPaths, SkinKeepsPathsOffTheBoxCore) {
  // A start and goal on either side of a rotated box: the path must bend
  // around it and keep at least the skin radius from the core polygon.
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* body = test::make_body(world, b2_staticBody, {0.0f, 0.0f}, 0.35f);
  b2Fixture* box = test::add_box(body, 2.0f, 1.0f);
  const auto& shape = *static_cast<const b2PolygonShape*>(box->GetShape());
  std::vector<Vec2> core;
  for (int i = 0; i < shape.m_count; ++i) core.push_back(test::world_point(*body, shape.m_vertices[i]));

  for (bool skin : {true, false}) {
    NavWorld nav(quiet_world());
    IngestOptions options;
    options.include_skin = skin;
    ASSERT_TRUE(ingest(world, nav, options).is_ok());
    double min_distance = 1e9;
    int bent = 0;
    test::Rng rng(7);
    for (int i = 0; i < 100; ++i) {
      const double a = rng.uniform(0.0, 6.283185307179586);
      const Vec2 start{5.0 * std::cos(a), 5.0 * std::sin(a)};
      const Vec2 goal = -1.0 * start + Vec2{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
      const PathResult r = nav.find_path({start, goal});
      ASSERT_EQ(r.status, StatusCode::ok) << r.message;
      if (r.path.size() > 2) ++bent;
      for (std::size_t k = 0; k + 1 < r.path.size(); ++k) {
        min_distance = std::min(min_distance, test::segment_ring_distance(r.path[k], r.path[k + 1], core));
      }
    }
    EXPECT_GT(bent, 50);
    if (skin) {
      EXPECT_GE(min_distance, -kTiny);
      EXPECT_LE(min_distance, kSkin + 2e-3) << "paths hug the inflated box";
    } else {
      EXPECT_GE(min_distance, 0.0);
      EXPECT_LE(min_distance, kTiny) << "without the skin paths touch the core corners";
    }
  }
}

TEST(Box2DPaths, RandomQueriesInsideABoundaryLoop) {
  // An L-shaped level outline (agents walk inside) with a few boxes and a wall.
  b2World world(b2Vec2(0.0f, -10.0f));
  b2Body* ground = test::make_body(world, b2_staticBody, {0.0f, 0.0f}, 0.0f);
  const b2Vec2 outline_v[6] = {{0, 0}, {30, 0}, {30, 20}, {15, 20}, {15, 10}, {0, 10}};
  b2ChainShape outline_shape;
  outline_shape.CreateLoop(outline_v, 6);
  b2Fixture* outline = ground->CreateFixture(&outline_shape, 0.0f);
  test::add_box(test::make_body(world, b2_staticBody, {5.0f, 5.0f}, 0.5f), 1.5f, 0.5f);
  test::add_box(test::make_body(world, b2_staticBody, {22.0f, 12.0f}, -0.2f), 2.0f, 2.0f);
  {
    b2Body* b = test::make_body(world, b2_staticBody, {10.0f, 2.0f}, 0.0f);
    b2EdgeShape edge;
    edge.SetTwoSided({0.0f, 0.0f}, {0.0f, 5.0f});
    b->CreateFixture(&edge, 0.0f);
  }

  NavWorld nav(quiet_world());
  IngestOptions options;
  options.boundary_fixture = outline;
  ASSERT_TRUE(ingest(world, nav, options).is_ok());
  ASSERT_TRUE(nav.boundary().has_value());
  Oracle oracle;
  oracle.world = &world;
  oracle.boundary = outline;
  oracle.scan();
  ASSERT_EQ(oracle.boundary_ring.size(), 6u);

  test::Rng rng(99);
  int found = 0, outside = 0;
  for (int i = 0; i < 300; ++i) {
    PathQuery q;
    q.start = {rng.uniform(-2.0, 32.0), rng.uniform(-2.0, 22.0)};
    q.goal = {rng.uniform(-2.0, 32.0), rng.uniform(-2.0, 22.0)};
    const PathResult r = nav.find_path(q);
    const double cs = oracle.margin(q.start), cg = oracle.margin(q.goal);
    if (r.status == StatusCode::ok) {
      ++found;
      check_path(oracle, q, r, -kTiny);
    } else if (r.status == StatusCode::start_blocked) {
      ++outside;
      EXPECT_LT(cs, kMaxInflation);
    } else if (r.status == StatusCode::goal_blocked) {
      ++outside;
      EXPECT_LT(cg, kMaxInflation);
    } else {
      ADD_FAILURE() << to_string(r.status) << " " << test::describe(q.start, q.goal);
    }
  }
  EXPECT_GT(found, 50);
  EXPECT_GT(outside, 50);
}

}  // namespace
}  // namespace navcore::box2d
