// navcore::box2d ingestion: what becomes an obstacle, with which id and source.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

#include "box2d_test_support.h"
#include "navcore/box2d.h"
#include "navcore/world.h"

namespace navcore::box2d {
namespace {

using test::MixedScene;

WorldDef quiet_world() {
  WorldDef def;
  def.build_threads = 1;
  return def;
}

std::map<std::string, ObstacleSource> by_name(const std::vector<ObstacleSource>& sources) {
  std::map<std::string, ObstacleSource> out;
  for (const ObstacleSource& s : sources) out.emplace(s.name, s);
  return out;
}

TEST(Box2DIngest, MixedSceneObstaclesAndSources) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  IngestOptions options;
  options.obstacle_category_mask = MixedScene::kMask;
  Ingestion result;
  ASSERT_TRUE(ingest(scene.world, nav, options, &result).is_ok());
  EXPECT_TRUE(result.warnings.empty());
  EXPECT_EQ(result.boundary, nullptr);

  // box, rotated box, pentagon, 2 boxes, circle, 4 chain segments, loop
  // interior + 6 skin walls, edge, 4 room walls, one-sided edge.
  EXPECT_EQ(result.obstacles.size(), 23u);
  EXPECT_EQ(nav.obstacle_count(), 23u);
  const auto named = by_name(result.obstacles);
  ASSERT_EQ(named.size(), result.obstacles.size()) << "obstacle id strings must be unique";

  const auto expect_source = [&](const std::string& name, b2Body* body, int child) {
    const auto it = named.find(name);
    ASSERT_NE(it, named.end()) << name;
    EXPECT_EQ(it->second.body, body) << name;
    EXPECT_EQ(it->second.child, child) << name;
    ASSERT_NE(it->second.fixture, nullptr);
    EXPECT_EQ(it->second.fixture->GetBody(), body) << name;
    const ObstacleDef* def = nav.obstacle(it->second.id);
    ASSERT_NE(def, nullptr) << name;
    EXPECT_EQ(def->id, name);
    EXPECT_EQ(nav.find_obstacle(name), it->second.id);
  };
  expect_source("body0/fixture0", scene.body[0], -1);
  expect_source("body1/fixture0", scene.body[1], -1);
  expect_source("body2/fixture0", scene.body[2], -1);
  expect_source("body3/fixture0", scene.body[3], -1);
  expect_source("body3/fixture1", scene.body[3], -1);
  expect_source("body4/fixture0", scene.body[4], -1);
  for (int s = 0; s < 4; ++s) expect_source("body5/fixture0/seg" + std::to_string(s), scene.body[5], s);
  EXPECT_EQ(named.count("body5/fixture0"), 0u) << "an open chain has no interior";
  expect_source("body6/fixture0", scene.body[6], -1);
  for (int s = 0; s < 6; ++s) expect_source("body6/fixture0/seg" + std::to_string(s), scene.body[6], s);
  expect_source("body7/fixture0", scene.body[7], -1);
  for (int f = 0; f < 4; ++f) expect_source("body11/fixture" + std::to_string(f), scene.body[11], -1);
  expect_source("body14/fixture0", scene.body[14], -1);

  // Skipped: sensor, filtered category, dynamic, kinematic, disabled.
  for (const ObstacleSource& s : result.obstacles) {
    EXPECT_NE(s.fixture, scene.sensor);
    EXPECT_NE(s.fixture, scene.filtered);
    EXPECT_NE(s.body, scene.body[8]);
    EXPECT_NE(s.body, scene.body[9]);
    EXPECT_NE(s.body, scene.body[10]);
    EXPECT_NE(s.body, scene.body[12]);
    EXPECT_NE(s.body, scene.body[13]);
  }

  // Shapes: the circle stays a circle with Box2D's radius and world centre.
  const ObstacleDef* circle = nav.obstacle(named.at("body4/fixture0").id);
  ASSERT_NE(circle, nullptr);
  EXPECT_EQ(circle->kind, ObstacleDef::Kind::circle);
  EXPECT_NEAR(circle->center.x, 14.5, 1e-6);
  EXPECT_NEAR(circle->center.y, 14.0, 1e-6);
  EXPECT_NEAR(circle->radius, 1.2, 1e-6);
  // The loop interior is the loop's ring through the body transform (6 vertices, no skin on it).
  const ObstacleDef* loop = nav.obstacle(named.at("body6/fixture0").id);
  ASSERT_NE(loop, nullptr);
  EXPECT_EQ(loop->kind, ObstacleDef::Kind::polygon);
  ASSERT_EQ(loop->polygon.size(), 6u);
  const b2Vec2 v1 = scene.body[6]->GetWorldPoint({4.0f, 0.0f});
  EXPECT_NEAR(loop->polygon[1].x, v1.x, 1e-5);
  EXPECT_NEAR(loop->polygon[1].y, v1.y, 1e-5);
}

TEST(Box2DIngest, BodyAndFixtureRulesFollowOptions) {
  {
    MixedScene scene;
    NavWorld nav(quiet_world());
    IngestOptions options;  // default mask 0xFFFF: the category-4 box counts too
    ASSERT_TRUE(ingest(scene.world, nav, options).is_ok());
    EXPECT_EQ(nav.obstacle_count(), 24u);
  }
  {
    MixedScene scene;
    NavWorld nav(quiet_world());
    IngestOptions options;
    options.obstacle_category_mask = MixedScene::kMask;
    options.include_kinematic = true;
    options.include_disabled = true;
    Ingestion result;
    ASSERT_TRUE(ingest(scene.world, nav, options, &result).is_ok());
    EXPECT_EQ(nav.obstacle_count(), 25u);
    const auto named = by_name(result.obstacles);
    EXPECT_EQ(named.at("body12/fixture0").body, scene.body[12]);
    EXPECT_EQ(named.at("body13/fixture0").body, scene.body[13]);
  }
  {
    // The predicate replaces the sensor and category rules: here it takes
    // exactly the sensor. b2Fixture::GetUserData has no const overload in
    // Box2D 2.4.1, hence the const_cast in game code that reads it.
    MixedScene scene;
    scene.sensor->GetUserData().pointer = 42;
    NavWorld nav(quiet_world());
    IngestOptions options;
    options.fixture_filter = [](const b2Fixture& f) {
      return const_cast<b2Fixture&>(f).GetUserData().pointer == 42;
    };
    Ingestion result;
    ASSERT_TRUE(ingest(scene.world, nav, options, &result).is_ok());
    ASSERT_EQ(result.obstacles.size(), 1u);
    EXPECT_EQ(result.obstacles[0].fixture, scene.sensor);
    EXPECT_EQ(result.obstacles[0].name, "body8/fixture0");
    EXPECT_EQ(scene.sensor->GetUserData().pointer, 42u) << "the game's user data is left alone";
  }
  {
    MixedScene scene;
    NavWorld nav(quiet_world());
    IngestOptions options;
    options.obstacle_category_mask = MixedScene::kMask;
    options.id_prefix = "level1/";
    Ingestion result;
    ASSERT_TRUE(ingest(scene.world, nav, options, &result).is_ok());
    EXPECT_FALSE(nav.find_obstacle("level1/body5/fixture0/seg3").is_null());
  }
}

TEST(Box2DIngest, SkinInflationContainsTheRoundedPolygon) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* body = test::make_body(world, b2_staticBody, {1.0f, 2.0f}, 0.4f);
  test::add_box(body, 1.0f, 0.5f);
  NavWorld nav(quiet_world());
  Ingestion result;
  ASSERT_TRUE(ingest(world, nav, {}, &result).is_ok());
  ASSERT_EQ(result.obstacles.size(), 1u);
  const ObstacleDef* def = nav.obstacle(result.obstacles[0].id);
  ASSERT_NE(def, nullptr);
  // Every vertex of the inflated outline lies between r and r + arc_tolerance
  // from the core box, and the box's own corners are strictly inside.
  const auto& shape = *static_cast<const b2PolygonShape*>(result.obstacles[0].fixture->GetShape());
  std::vector<Vec2> core;
  for (int i = 0; i < shape.m_count; ++i) core.push_back(test::world_point(*body, shape.m_vertices[i]));
  const double r = shape.m_radius;
  const double tol = nav.def().arc_tolerance;
  ASSERT_GE(def->polygon.size(), 8u);
  for (const Vec2& p : def->polygon) {
    const double d = test::segment_ring_distance(p, p, core);
    EXPECT_GE(d, r - 1e-12);
    EXPECT_LE(d, r + tol + 1e-9);
  }
  for (const Vec2& c : core) EXPECT_TRUE(test::point_in_ring(c, def->polygon));
  // The outline's edges keep the skin distance too (checked densely).
  for (std::size_t i = 0; i < def->polygon.size(); ++i) {
    const Vec2 a = def->polygon[i], b = def->polygon[(i + 1) % def->polygon.size()];
    for (int k = 0; k <= 20; ++k) {
      const Vec2 p = a + (k / 20.0) * (b - a);
      EXPECT_GE(test::segment_ring_distance(p, p, core), r - 1e-12);
    }
  }

  // Without the skin the polygon is the core box itself.
  NavWorld exact(quiet_world());
  IngestOptions no_skin;
  no_skin.include_skin = false;
  Ingestion result2;
  ASSERT_TRUE(ingest(world, exact, no_skin, &result2).is_ok());
  const ObstacleDef* def2 = exact.obstacle(result2.obstacles[0].id);
  ASSERT_NE(def2, nullptr);
  ASSERT_EQ(def2->polygon.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(def2->polygon[i].x, core[i].x, 1e-12);
    EXPECT_NEAR(def2->polygon[i].y, core[i].y, 1e-12);
  }
}

TEST(Box2DIngest, InflateConvexIsConservative) {
  // A triangle with a sharp corner and a segment (capsule).
  const std::vector<Vec2> tri = {{0, 0}, {10, 0}, {0, 1}};
  for (double r : {0.01, 0.5, 3.0}) {
    for (double tol : {1e-4, 1e-3, 0.1}) {
      const Ring out = inflate_convex(tri, r, tol);
      for (const Vec2& p : out) {
        const double d = test::segment_ring_distance(p, p, tri);
        EXPECT_GE(d, r - 1e-12) << r << " " << tol;
        EXPECT_LE(d, r + tol + 1e-8) << r << " " << tol;
      }
      // Counter-clockwise, convex.
      for (std::size_t i = 0; i < out.size(); ++i) {
        const Vec2 a = out[i], b = out[(i + 1) % out.size()], c = out[(i + 2) % out.size()];
        EXPECT_GE(cross(b - a, c - b), -1e-12);
      }
    }
  }
  const std::vector<Vec2> seg = {{1, 1}, {4, 5}};
  const Ring cap = inflate_convex(seg, 0.01, 1e-3);
  EXPECT_GE(cap.size(), 6u);
  for (const Vec2& p : cap) {
    const double d = test::point_segment_distance(p, seg[0], seg[1]);
    EXPECT_GE(d, 0.01 - 1e-12);
    EXPECT_LE(d, 0.011 + 1e-9);
  }
}

TEST(Box2DIngest, DegenerateShapesAreSkippedWithWarnings) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* body = test::make_body(world, b2_staticBody, {0.0f, 0.0f}, 0.0f);
  {
    b2EdgeShape edge;
    edge.SetTwoSided({1.0f, 1.0f}, {1.0f, 1.0f});
    body->CreateFixture(&edge, 0.0f);  // fixture0: zero-length edge
  }
  {
    // A polygon whose vertices were written directly (Set() would have
    // rejected it): two vertices.
    b2PolygonShape poly;
    poly.SetAsBox(1.0f, 1.0f);
    poly.m_count = 2;
    body->CreateFixture(&poly, 0.0f);  // fixture1
  }
  {
    // Non-convex quadrilateral written directly.
    b2PolygonShape poly;
    poly.SetAsBox(1.0f, 1.0f, {5.0f, 0.0f}, 0.0f);
    poly.m_vertices[2].Set(4.9f, 0.0f);
    body->CreateFixture(&poly, 0.0f);  // fixture2
  }
  {
    b2CircleShape circle;  // radius 0
    circle.m_p.Set(9.0f, 9.0f);
    body->CreateFixture(&circle, 0.0f);  // fixture3
  }
  {
    b2PolygonShape ok;
    ok.SetAsBox(0.5f, 0.5f, {-5.0f, 0.0f}, 0.0f);
    body->CreateFixture(&ok, 0.0f);  // fixture4: fine
  }
  NavWorld nav(quiet_world());
  Ingestion result;
  ASSERT_TRUE(ingest(world, nav, {}, &result).is_ok());
  ASSERT_EQ(result.obstacles.size(), 1u);
  EXPECT_EQ(result.obstacles[0].name, "body0/fixture4");
  ASSERT_EQ(result.warnings.size(), 4u);
  for (const IngestWarning& w : result.warnings) {
    EXPECT_EQ(w.body, body);
    EXPECT_NE(w.fixture, nullptr);
    EXPECT_FALSE(w.message.empty());
  }
  EXPECT_NE(result.warnings[0].message.find("body0/fixture0"), std::string::npos)
      << result.warnings[0].message;
  EXPECT_NE(result.warnings[0].message.find("zero-length"), std::string::npos) << result.warnings[0].message;
}

TEST(Box2DIngest, WallsWithoutSkinAndSelfIntersectingLoops) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* body = test::make_body(world, b2_staticBody, {0.0f, 0.0f}, 0.0f);
  b2EdgeShape edge;
  edge.SetTwoSided({0.0f, 0.0f}, {4.0f, 0.0f});
  b2Fixture* wall = body->CreateFixture(&edge, 0.0f);
  // A bow-tie loop: its ring is not simple, so it has no interior polygon.
  const b2Vec2 bow[4] = {{10, 0}, {14, 4}, {14, 0}, {10, 4}};
  b2ChainShape chain;
  chain.CreateLoop(bow, 4);
  b2Fixture* bowtie = body->CreateFixture(&chain, 0.0f);

  for (bool skin : {true, false}) {
    NavWorld nav(quiet_world());
    IngestOptions options;
    options.include_skin = skin;
    options.min_wall_half_width = skin ? 0.01 : 0.25;
    Box2DWorldAdapter adapter(world, nav, options);
    SyncReport report;
    ASSERT_TRUE(adapter.sync(&report).is_ok());
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_EQ(report.warnings[0].fixture, bowtie);
    EXPECT_EQ(report.warnings[0].child, -1);
    EXPECT_EQ(adapter.obstacles_of(bowtie).size(), 4u) << "the loop's four segments as walls";
    const auto ids = adapter.obstacles_of(wall);
    ASSERT_EQ(ids.size(), 1u);
    const ObstacleDef* def = nav.obstacle(ids[0]);
    ASSERT_NE(def, nullptr);
    double min_y = 0.0, max_y = 0.0, min_x = 0.0;
    for (const Vec2& p : def->polygon) {
      min_y = std::min(min_y, p.y);
      max_y = std::max(max_y, p.y);
      min_x = std::min(min_x, p.x);
    }
    const double w = options.min_wall_half_width;
    EXPECT_NEAR(max_y, w, 1e-8);
    EXPECT_NEAR(min_y, -w, 1e-8);
    EXPECT_LE(min_x, -w + 1e-8) << "round end cap";
    EXPECT_EQ(nav.find_path({{2.0, -1.0}, {2.0, w + 0.001}}).status, StatusCode::ok);
    EXPECT_EQ(nav.find_path({{2.0, -1.0}, {2.0, w * 0.5}}).status, StatusCode::goal_blocked);
  }
}

TEST(Box2DIngest, ErrorsLeaveTheWorldUnchanged) {
  MixedScene scene;
  NavWorld nav(quiet_world());
  IngestOptions bad;
  bad.min_wall_half_width = 0.0;
  EXPECT_EQ(ingest(scene.world, nav, bad).code, StatusCode::invalid_input);
  EXPECT_EQ(nav.obstacle_count(), 0u);

  IngestOptions not_loop;
  not_loop.boundary_fixture = scene.chain;  // open chain: not a loop
  Status st = ingest(scene.world, nav, not_loop);
  EXPECT_EQ(st.code, StatusCode::invalid_input);
  EXPECT_NE(st.message.find("body5/fixture0"), std::string::npos) << st.message;
  EXPECT_EQ(nav.obstacle_count(), 0u);
  EXPECT_FALSE(nav.boundary().has_value());

  b2World other(b2Vec2(0.0f, 0.0f));
  IngestOptions foreign;
  foreign.boundary_fixture = scene.loop;  // not a fixture of `other`
  EXPECT_EQ(ingest(other, nav, foreign).code, StatusCode::not_found);
  EXPECT_EQ(ingest_boundary_loop(nav, *scene.chain).code, StatusCode::invalid_input);
  EXPECT_FALSE(nav.boundary().has_value());
}

TEST(Box2DIngest, LoopAsBoundary) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* ground = test::make_body(world, b2_staticBody, {0.0f, 0.0f}, 0.0f);
  const b2Vec2 v[4] = {{0, 0}, {10, 0}, {10, 8}, {0, 8}};
  b2ChainShape shape;
  shape.CreateLoop(v, 4);
  b2Fixture* outline = ground->CreateFixture(&shape, 0.0f);
  EXPECT_TRUE(is_loop_chain(*outline));

  NavWorld nav(quiet_world());
  IngestOptions options;
  options.boundary_fixture = outline;
  Ingestion result;
  ASSERT_TRUE(ingest(world, nav, options, &result).is_ok());
  EXPECT_EQ(result.boundary, outline);
  ASSERT_TRUE(nav.boundary().has_value());
  EXPECT_EQ(nav.boundary()->size(), 4u);
  EXPECT_EQ(result.obstacles.size(), 4u) << "the skin along the boundary: one wall per segment";
  for (const ObstacleSource& s : result.obstacles) EXPECT_GE(s.child, 0);

  PathResult inside = nav.find_path({{1, 1}, {9, 7}});
  EXPECT_EQ(inside.status, StatusCode::ok) << inside.message;
  EXPECT_EQ(nav.find_path({{1, 1}, {12, 7}}).status, StatusCode::goal_blocked);
  EXPECT_EQ(nav.find_path({{0.005, 4}, {5, 4}}).status, StatusCode::start_blocked) << "inside the skin";

  // The free function does the same for one fixture.
  NavWorld nav2(quiet_world());
  Ingestion r2;
  ASSERT_TRUE(ingest_boundary_loop(nav2, *outline, {}, "outline", &r2).is_ok());
  ASSERT_TRUE(nav2.boundary().has_value());
  EXPECT_EQ(r2.obstacles.size(), 4u);
  EXPECT_FALSE(nav2.find_obstacle("outline/seg2").is_null());
}

}  // namespace
}  // namespace navcore::box2d
