// Box2DWorldAdapter::sync(): incremental updates when bodies and fixtures are
// created, destroyed, moved, refiltered, disabled or change type.
#include <gtest/gtest.h>

#include <string>

#include "box2d_test_support.h"
#include "navcore/box2d.h"
#include "navcore/world.h"

namespace navcore::box2d {
namespace {

using test::MixedScene;

constexpr std::size_t kMixedObstacles = 23;
constexpr std::size_t kMixedFixtures = 14;  // obstacle-making fixtures of MixedScene

WorldDef quiet_world() {
  WorldDef def;
  def.build_threads = 1;
  return def;
}

IngestOptions mixed_options() {
  IngestOptions options;
  options.obstacle_category_mask = MixedScene::kMask;
  return options;
}

Vec2 centroid(const Ring& ring) {
  Vec2 c;
  for (const Vec2& p : ring) c = c + p;
  return (1.0 / static_cast<double>(ring.size())) * c;
}

// A few random queries checked against Box2D after each change.
void check_random_paths(b2World& world, NavWorld& nav, std::uint64_t seed) {
  test::Oracle oracle;
  oracle.world = &world;
  oracle.mask = MixedScene::kMask;
  oracle.scan();
  test::Rng rng(seed);
  int found = 0;
  for (int i = 0; i < 60; ++i) {
    const PathQuery q{{rng.uniform(0.0, 42.0), rng.uniform(0.0, 30.0)},
                      {rng.uniform(0.0, 42.0), rng.uniform(0.0, 30.0)}};
    const PathResult r = nav.find_path(q);
    if (r.status != StatusCode::ok) continue;
    ++found;
    for (std::size_t k = 0; k + 1 < r.path.size(); ++k) {
      std::string why;
      EXPECT_FALSE(oracle.box2d_blocks(r.path[k], r.path[k + 1], &why))
          << test::describe(r.path[k], r.path[k + 1]) << ": " << why;
      EXPECT_GE(oracle.margin(r.path[k], r.path[k + 1]), -1e-6);
    }
  }
  EXPECT_GT(found, 10);
}

TEST(Box2DSync, FirstSyncIngestsSecondChangesNothing) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  Box2DWorldAdapter adapter(scene.world, nav, mixed_options());
  SyncReport report;
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added, kMixedObstacles);
  EXPECT_EQ(report.removed, 0u);
  EXPECT_TRUE(report.warnings.empty());
  EXPECT_EQ(adapter.obstacle_count(), kMixedObstacles);
  EXPECT_EQ(nav.obstacle_count(), kMixedObstacles);
  const auto sources = adapter.sources();
  ASSERT_EQ(sources.size(), kMixedObstacles);
  EXPECT_EQ(sources.front().name, "body0/fixture0");
  for (const ObstacleSource& s : sources) {
    const auto found = adapter.find(s.id);
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(found->fixture, s.fixture);
    EXPECT_EQ(found->name, s.name);
  }
  EXPECT_EQ(adapter.obstacles_of(scene.loop).size(), 7u);
  EXPECT_TRUE(adapter.obstacles_of(scene.sensor).empty());

  const std::uint64_t version = nav.version();
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added + report.removed + report.moved, 0u);
  EXPECT_EQ(report.unchanged_fixtures, kMixedFixtures);
  EXPECT_EQ(nav.version(), version) << "an unchanged b2World does not touch the NavWorld";
}

TEST(Box2DSync, MovedBodiesMoveTheirObstacles) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  Box2DWorldAdapter adapter(scene.world, nav, mixed_options());
  ASSERT_TRUE(adapter.sync().is_ok());
  b2Fixture* box = scene.body[0]->GetFixtureList();
  const ObstacleId box_id = adapter.obstacles_of(box).at(0);

  scene.body[0]->SetTransform({8.0f, 9.0f}, 0.5f);
  scene.body[5]->SetTransform({22.0f, 18.0f}, 0.1f);
  SyncReport report;
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.moved, 5u);  // the box, and the chain's four segments
  EXPECT_EQ(report.added, 0u);
  EXPECT_EQ(report.removed, 0u);
  EXPECT_EQ(report.unchanged_fixtures, kMixedFixtures - 2);
  ASSERT_TRUE(nav.is_valid(box_id)) << "a moved obstacle keeps its handle";
  const ObstacleDef* def = nav.obstacle(box_id);
  ASSERT_NE(def, nullptr);
  EXPECT_EQ(def->id, "body0/fixture0");
  const Vec2 c = centroid(def->polygon);
  EXPECT_NEAR(c.x, 8.0, 1e-3);
  EXPECT_NEAR(c.y, 9.0, 1e-3);
  EXPECT_EQ(nav.find_path({{1.0, 1.0}, {5.0, 5.0}}).status, StatusCode::ok) << "the old place is free";
  EXPECT_EQ(nav.find_path({{1.0, 1.0}, {8.0, 9.0}}).status, StatusCode::goal_blocked);
  check_random_paths(scene.world, nav, 1);
}

TEST(Box2DSync, CreatedAndDestroyedBodiesAndFixtures) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  Box2DWorldAdapter adapter(scene.world, nav, mixed_options());
  ASSERT_TRUE(adapter.sync().is_ok());
  SyncReport report;

  // A new body gets the next body number.
  b2Body* extra = test::make_body(scene.world, b2_staticBody, {25.0f, 8.0f}, 0.0f);
  test::add_box(extra, 1.0f, 1.0f);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added, 1u);
  EXPECT_FALSE(nav.find_obstacle("body15/fixture0").is_null());

  // Destroying one of body 3's fixtures; a new one there gets the next number.
  b2Fixture* second = scene.body[3]->GetFixtureList();  // newest first: fixture1
  ASSERT_EQ(adapter.find(adapter.obstacles_of(second).at(0))->name, "body3/fixture1");
  scene.body[3]->DestroyFixture(second);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.removed, 1u);
  EXPECT_TRUE(nav.find_obstacle("body3/fixture1").is_null());
  EXPECT_FALSE(nav.find_obstacle("body3/fixture0").is_null());
  test::add_box(scene.body[3], 0.5f, 0.5f, {0.0f, -3.0f}, 0.0f);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added, 1u);
  EXPECT_FALSE(nav.find_obstacle("body3/fixture2").is_null());

  // Destroying the room opens it.
  EXPECT_EQ(nav.find_path({{1.0, 1.0}, {37.0, 15.0}}).status, StatusCode::unreachable);
  scene.world.DestroyBody(scene.body[11]);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.removed, 4u);
  EXPECT_EQ(nav.find_path({{1.0, 1.0}, {37.0, 15.0}}).status, StatusCode::ok);
  EXPECT_EQ(adapter.obstacle_count(), nav.obstacle_count());
  check_random_paths(scene.world, nav, 2);
}

TEST(Box2DSync, FilterSensorEnabledAndTypeChanges) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  Box2DWorldAdapter adapter(scene.world, nav, mixed_options());
  ASSERT_TRUE(adapter.sync().is_ok());
  SyncReport report;
  b2Fixture* box = scene.body[0]->GetFixtureList();

  b2Filter filter = box->GetFilterData();
  filter.categoryBits = 0x0004;
  box->SetFilterData(filter);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.removed, 1u);
  filter.categoryBits = 0x0002;
  box->SetFilterData(filter);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added, 1u);
  EXPECT_FALSE(nav.find_obstacle("body0/fixture0").is_null()) << "same fixture, same id string";

  box->SetSensor(true);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.removed, 1u);
  box->SetSensor(false);

  scene.body[2]->SetEnabled(false);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.removed, 1u);
  EXPECT_EQ(report.added, 1u) << "the box is back";
  scene.body[2]->SetEnabled(true);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added, 1u);

  scene.body[4]->SetType(b2_dynamicBody);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.removed, 1u);
  EXPECT_TRUE(nav.find_obstacle("body4/fixture0").is_null());
  EXPECT_EQ(nav.obstacle_count(), kMixedObstacles - 1);

  // Newly sensed sensor and a sensor turned solid.
  scene.sensor->SetSensor(false);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added, 1u);
  EXPECT_FALSE(nav.find_obstacle("body8/fixture0").is_null());
  check_random_paths(scene.world, nav, 3);
}

TEST(Box2DSync, ReusedFixtureMemoryIsDetectedByShape) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* body = test::make_body(world, b2_staticBody, {0.0f, 0.0f}, 0.0f);
  b2Fixture* first = test::add_box(body, 1.0f, 1.0f);
  NavWorld nav(quiet_world());
  Box2DWorldAdapter adapter(world, nav);
  ASSERT_TRUE(adapter.sync().is_ok());
  body->DestroyFixture(first);
  // Box2D's block allocator hands the freed fixture's memory to the next one.
  b2CircleShape circle;
  circle.m_radius = 2.0f;
  b2Fixture* second = body->CreateFixture(&circle, 0.0f);
  SyncReport report;
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added + report.moved, 1u);
  ASSERT_EQ(nav.obstacle_count(), 1u);
  const auto ids = adapter.obstacles_of(second);
  ASSERT_EQ(ids.size(), 1u);
  const ObstacleDef* def = nav.obstacle(ids[0]);
  ASSERT_NE(def, nullptr);
  EXPECT_EQ(def->kind, ObstacleDef::Kind::circle);
  EXPECT_NEAR(def->radius, 2.0, 1e-6);
}

TEST(Box2DSync, DestructionNotifications) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  Box2DWorldAdapter adapter(scene.world, nav, mixed_options());
  ASSERT_TRUE(adapter.sync().is_ok());

  // b2DestructionListener::SayGoodbye(b2Fixture*) fires for each fixture of a
  // body destroyed with b2World::DestroyBody (not for b2Body::DestroyFixture).
  struct Listener : b2DestructionListener {
    Box2DWorldAdapter* adapter = nullptr;
    int calls = 0;
    void SayGoodbye(b2Joint*) override {}
    void SayGoodbye(b2Fixture* fixture) override {
      ++calls;
      EXPECT_TRUE(adapter->notify_fixture_destroyed(fixture).is_ok());
    }
  } listener;
  listener.adapter = &adapter;
  scene.world.SetDestructionListener(&listener);
  scene.world.DestroyBody(scene.body[11]);
  EXPECT_EQ(listener.calls, 4);
  EXPECT_EQ(nav.obstacle_count(), kMixedObstacles - 4) << "removed at once, before any sync";

  // Explicit fixture destruction: notify first, then destroy.
  b2Fixture* box = scene.body[0]->GetFixtureList();
  ASSERT_TRUE(adapter.notify_fixture_destroyed(box).is_ok());
  scene.body[0]->DestroyFixture(box);
  EXPECT_EQ(nav.obstacle_count(), kMixedObstacles - 5);
  ASSERT_TRUE(adapter.notify_body_destroyed(scene.body[6]).is_ok());
  scene.world.DestroyBody(scene.body[6]);
  EXPECT_EQ(nav.obstacle_count(), kMixedObstacles - 12);
  scene.world.SetDestructionListener(nullptr);

  SyncReport report;
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added + report.removed + report.moved, 0u);
  EXPECT_EQ(adapter.obstacle_count(), nav.obstacle_count());
}

TEST(Box2DSync, BoundaryFollowsItsBody) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* ground = test::make_body(world, b2_staticBody, {0.0f, 0.0f}, 0.0f);
  const b2Vec2 v[4] = {{0, 0}, {10, 0}, {10, 8}, {0, 8}};
  b2ChainShape shape;
  shape.CreateLoop(v, 4);
  b2Fixture* outline = ground->CreateFixture(&shape, 0.0f);
  test::add_box(test::make_body(world, b2_staticBody, {5.0f, 4.0f}, 0.0f), 1.0f, 1.0f);

  NavWorld nav(quiet_world());
  IngestOptions options;
  options.boundary_fixture = outline;
  Box2DWorldAdapter adapter(world, nav, options);
  SyncReport report;
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_TRUE(report.boundary_changed);
  ASSERT_TRUE(nav.boundary().has_value());
  EXPECT_EQ(nav.obstacle_count(), 5u);  // 4 skin walls + the box
  EXPECT_EQ(nav.find_path({{1, 1}, {11, 1}}).status, StatusCode::goal_blocked);

  ground->SetTransform({5.0f, 0.0f}, 0.0f);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_TRUE(report.boundary_changed);
  EXPECT_EQ(report.moved, 4u);
  ASSERT_TRUE(nav.boundary().has_value());
  EXPECT_NEAR((*nav.boundary())[0].x, 5.0, 1e-9);
  EXPECT_EQ(nav.find_path({{6, 1}, {14, 1}}).status, StatusCode::ok);
  EXPECT_EQ(nav.find_path({{6, 1}, {1, 1}}).status, StatusCode::goal_blocked);

  // Without a boundary fixture the loop is an ordinary blocked loop.
  adapter.set_boundary_fixture(nullptr);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_TRUE(report.boundary_changed);
  EXPECT_FALSE(nav.boundary().has_value());
  EXPECT_FALSE(nav.find_obstacle("body0/fixture0").is_null()) << "the loop's interior";
  EXPECT_EQ(nav.find_path({{6, 1}, {14, 1}}).status, StatusCode::start_blocked);

  ASSERT_TRUE(adapter.clear().is_ok());
  EXPECT_EQ(nav.obstacle_count(), 0u);
  EXPECT_EQ(adapter.obstacle_count(), 0u);
}

TEST(Box2DSync, ClearThenSyncRestoresTheSameIds) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  Box2DWorldAdapter adapter(scene.world, nav, mixed_options());
  ASSERT_TRUE(adapter.sync().is_ok());
  std::vector<std::string> names;
  for (const ObstacleSource& s : adapter.sources()) names.push_back(s.name);
  ASSERT_TRUE(adapter.clear().is_ok());
  EXPECT_EQ(nav.obstacle_count(), 0u);
  SyncReport report;
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added, kMixedObstacles);
  std::vector<std::string> again;
  for (const ObstacleSource& s : adapter.sources()) again.push_back(s.name);
  EXPECT_EQ(again, names);
}

TEST(Box2DSync, KinematicBodiesFollowWhenIncluded) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  IngestOptions options = mixed_options();
  options.include_kinematic = true;
  Box2DWorldAdapter adapter(scene.world, nav, options);
  ASSERT_TRUE(adapter.sync().is_ok());
  EXPECT_EQ(nav.obstacle_count(), kMixedObstacles + 1);
  scene.body[12]->SetLinearVelocity({-2.0f, 0.0f});
  for (int i = 0; i < 30; ++i) scene.world.Step(1.0f / 60.0f, 8, 3);
  SyncReport report;
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_GE(report.moved, 1u);  // the kinematic box (the dynamic box fell, but it does not count)
  const ObstacleDef* def = nav.obstacle(nav.find_obstacle("body12/fixture0"));
  ASSERT_NE(def, nullptr);
  EXPECT_NEAR(centroid(def->polygon).x, scene.body[12]->GetPosition().x, 1e-4);
  EXPECT_LT(centroid(def->polygon).x, 29.5);
}

}  // namespace
}  // namespace navcore::box2d

namespace navcore::box2d {
namespace {

TEST(Box2DSync, LargeWorldUpdatesIncrementally) {
  // 40 x 40 static boxes on one body plus 200 single-box bodies: a sync of
  // the unchanged world touches nothing; moving one body moves its obstacle only.
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* grid = test::make_body(world, b2_staticBody, {0.0f, 0.0f}, 0.0f);
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      test::add_box(grid, 0.3f, 0.3f, {2.0f * static_cast<float>(i), 2.0f * static_cast<float>(j)}, 0.1f);
    }
  }
  std::vector<b2Body*> singles;
  for (int k = 0; k < 200; ++k) {
    singles.push_back(test::make_body(
        world, b2_staticBody, {100.0f + 2.0f * static_cast<float>(k % 20), 2.0f * static_cast<float>(k / 20)},
        0.0f));
    test::add_box(singles.back(), 0.4f, 0.4f);
  }
  NavWorld nav(quiet_world());
  Box2DWorldAdapter adapter(world, nav);
  SyncReport report;
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.added, 1800u);
  const std::uint64_t version = nav.version();
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.unchanged_fixtures, 1800u);
  EXPECT_EQ(nav.version(), version);

  singles[77]->SetTransform({150.0f, 50.0f}, 1.0f);
  world.DestroyBody(singles[78]);
  ASSERT_TRUE(adapter.sync(&report).is_ok());
  EXPECT_EQ(report.moved, 1u);
  EXPECT_EQ(report.removed, 1u);
  EXPECT_EQ(report.added, 0u);
  EXPECT_EQ(report.unchanged_fixtures, 1798u);
  EXPECT_EQ(nav.obstacle_count(), 1799u);
  // The grid body is number 0, the singles 1..200.
  const ObstacleDef* moved = nav.obstacle(nav.find_obstacle("body78/fixture0"));
  ASSERT_NE(moved, nullptr);
  EXPECT_NEAR(centroid(moved->polygon).x, 150.0, 1e-3);
  EXPECT_TRUE(nav.find_obstacle("body79/fixture0").is_null());
  EXPECT_FALSE(nav.find_obstacle("body0/fixture1599").is_null());
}

}  // namespace
}  // namespace navcore::box2d
