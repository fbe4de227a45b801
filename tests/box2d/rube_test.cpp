// R.U.B.E. (b2dJson) scenes: every shape kind, body field and encoding is
// read as b2dJson would; malformed files give a Status naming the body and
// fixture and leave the world untouched; the bundled levels load.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "navcore/box2d.h"
#include "navcore/rube.h"

namespace {

using namespace navcore;
using namespace navcore::box2d;

constexpr const char* kAllShapes = R"({
  "gravity": {"x": 0, "y": "C1200000"},
  "body": [
    {"name": "ground", "type": 0, "position": 0, "angle": 0,
     "fixture": [
       {"name": "box", "polygon": {"vertices": {"x": [-1, 1, 1, -1], "y": [-1, -1, 1, 1]}},
        "filter-categoryBits": 4, "filter-maskBits": 65531, "filter-groupIndex": -2},
       {"name": "wall", "chain": {"vertices": {"x": [0, 5, 5], "y": [0, 0, 5]}}},
       {"name": "ring", "chain": {"vertices": {"x": [10, 12, 12, 10], "y": [0, 0, 2, 0]},
                                  "hasPrevVertex": true, "hasNextVertex": true}},
       {"name": "old-loop", "loop": {"vertices": {"x": [20, 22, 21], "y": [0, 0, 2]}}},
       {"name": "ledge", "edge": {"vertex1": {"x": 0, "y": 8}, "vertex2": {"x": 3, "y": 8},
                                  "hasVertex0": true, "hasVertex3": 1, "vertex0": {"x": -1, "y": 8}, "vertex3": {"x": 4, "y": 8}}},
       {"name": "stick", "polygon": {"vertices": {"x": [30, 31], "y": [0, 0]}}},
       {"name": "pillar", "circle": {"center": {"x": "3F800000", "y": 2}, "radius": 0.5}, "sensor": true}
     ]},
    {"name": "crate", "type": 2, "position": {"x": 3, "y": 4}, "angle": 1.5707964, "linearDamping": 0.5,
     "fixedRotation": true, "bullet": 1,
     "fixture": [{"density": 2, "friction": 0.3, "circle": {"center": 0, "radius": 0.25}}]},
    {"type": 1, "active": false}
  ]
})";

TEST(Rube, ReadsEveryShapeKindBodyFieldAndEncoding) {
  b2World world(b2Vec2(0, 0));
  RubeScene scene;
  const Status s = load_rube(kAllShapes, "all.json", world, &scene);
  ASSERT_TRUE(s.is_ok()) << s.message;
  EXPECT_FLOAT_EQ(world.GetGravity().y, -10.0f);  // "C1200000" is -10.0f
  ASSERT_EQ(scene.bodies.size(), 3u);
  ASSERT_EQ(scene.fixtures.size(), 8u);
  EXPECT_EQ(world.GetBodyCount(), 3);

  const b2Body* ground = scene.find_body("ground")->body;
  EXPECT_EQ(ground->GetType(), b2_staticBody);
  const b2Body* crate = scene.find_body("crate")->body;
  EXPECT_EQ(crate->GetType(), b2_dynamicBody);
  EXPECT_FLOAT_EQ(crate->GetPosition().x, 3.0f);
  EXPECT_FLOAT_EQ(crate->GetAngle(), 1.5707964f);
  EXPECT_FLOAT_EQ(crate->GetLinearDamping(), 0.5f);
  EXPECT_TRUE(crate->IsFixedRotation());
  EXPECT_TRUE(crate->IsBullet());
  EXPECT_FLOAT_EQ(crate->GetFixtureList()->GetDensity(), 2.0f);
  EXPECT_EQ(scene.bodies[2].body->GetType(), b2_kinematicBody);
  EXPECT_FALSE(scene.bodies[2].body->IsEnabled());

  const b2Fixture* box = scene.find_fixture("box")->fixture;
  ASSERT_EQ(box->GetType(), b2Shape::e_polygon);
  EXPECT_EQ(static_cast<const b2PolygonShape*>(box->GetShape())->m_count, 4);
  EXPECT_EQ(box->GetFilterData().categoryBits, 4);
  EXPECT_EQ(box->GetFilterData().maskBits, 65531);
  EXPECT_EQ(box->GetFilterData().groupIndex, -2);

  const b2Fixture* wall = scene.find_fixture("wall")->fixture;
  ASSERT_EQ(wall->GetType(), b2Shape::e_chain);
  EXPECT_FALSE(is_loop_chain(*wall));
  const auto* wall_chain = static_cast<const b2ChainShape*>(wall->GetShape());
  EXPECT_EQ(wall_chain->m_count, 3);
  EXPECT_FLOAT_EQ(wall_chain->m_prevVertex.x, -5.0f);  // no ghost given: the end segment extended

  EXPECT_TRUE(is_loop_chain(*scene.find_fixture("ring")->fixture));  // first vertex repeated: a loop
  EXPECT_EQ(static_cast<const b2ChainShape*>(scene.find_fixture("ring")->fixture->GetShape())->m_count, 4);
  EXPECT_TRUE(is_loop_chain(*scene.find_fixture("old-loop")->fixture));

  const auto* ledge = static_cast<const b2EdgeShape*>(scene.find_fixture("ledge")->fixture->GetShape());
  EXPECT_TRUE(ledge->m_oneSided);
  const auto* stick = static_cast<const b2EdgeShape*>(scene.find_fixture("stick")->fixture->GetShape());
  EXPECT_EQ(scene.find_fixture("stick")->fixture->GetType(), b2Shape::e_edge);
  EXPECT_FALSE(stick->m_oneSided);

  const b2Fixture* pillar = scene.find_fixture("pillar")->fixture;
  EXPECT_TRUE(pillar->IsSensor());
  EXPECT_FLOAT_EQ(static_cast<const b2CircleShape*>(pillar->GetShape())->m_p.x, 1.0f);
  EXPECT_FLOAT_EQ(pillar->GetShape()->m_radius, 0.5f);
}

TEST(Rube, IngestsIntoANavWorldThroughTheAdapter) {
  b2World world(b2Vec2(0, 0));
  ASSERT_TRUE(load_rube(kAllShapes, "all.json", world).is_ok());
  NavWorld nav;
  Ingestion ingestion;
  ASSERT_TRUE(ingest(world, nav, {}, &ingestion).is_ok());
  // Static, non-sensor fixtures only: box, 2 wall segments, ring loop interior
  // + 3 skin walls, old-loop interior + 3 skin walls, ledge, stick.
  EXPECT_EQ(nav.obstacle_count(), 1u + 2u + 4u + 4u + 1u + 1u);
  EXPECT_TRUE(ingestion.warnings.empty());
}

struct BadCase {
  const char* json;
  const char* expected;  // a piece of the message
};

TEST(Rube, MalformedFilesNameTheBodyAndFixtureAndLeaveTheWorldAlone) {
  const BadCase cases[] = {
      {"{\"body\": [", "not valid JSON"},
      {"[1, 2]", "expected a JSON object"},
      {"{\"body\": {}}", "\"body\" must be an array"},
      {"{\"body\": [7]}", "body 0: must be a JSON object"},
      {"{\"body\": [{\"type\": 3}]}", "body 0: \"type\" must be in 0..2"},
      {"{\"body\": [{\"name\": \"b\", \"position\": {\"x\": 1}}]}", "body 0 (\"b\"): \"position\" must be"},
      {"{\"body\": [{\"angle\": \"xyz\"}]}", "not a number or 8 hex digits"},
      {"{\"body\": [{\"angle\": 1e30}]}", "beyond 1e7"},
      {"{\"body\": [{\"name\": \"g\", \"fixture\": [{\"name\": \"f\"}]}]}",
       "body 0 (\"g\") fixture 0 (\"f\"): has no shape"},
      {"{\"body\": [{\"fixture\": [{}, {\"circle\": {\"radius\": 1}, \"edge\": {}}]}]}",
       "body 0 fixture 0: has no shape"},
      {"{\"body\": [{\"fixture\": [{\"circle\": {\"radius\": 1}, \"edge\": {}}]}]}", "more than one shape"},
      {"{\"body\": [{\"fixture\": [{\"circle\": {\"radius\": -1}}]}]}", "\"radius\" must not be negative"},
      {"{\"body\": [{}, {\"name\": \"w\", \"fixture\": [{\"polygon\": {\"vertices\": {\"x\": [0, 2, 1, 2], "
       "\"y\": [0, 0, 1, 2]}}}]}]}",
       "body 1 (\"w\") fixture 0: polygon is not strictly convex"},
      {"{\"body\": [{\"fixture\": [{\"polygon\": {\"vertices\": {\"x\": [0, 1, 2], \"y\": [0, 1, 2]}}}]}]}",
       "not strictly convex"},
      {"{\"body\": [{\"fixture\": [{\"polygon\": {\"vertices\": {\"x\": [0,1,2,3,4,5,6,7,8], \"y\": "
       "[0,1,2,3,4,5,6,7,8]}}}]}]}",
       "polygon has 9 vertices"},
      {"{\"body\": [{\"fixture\": [{\"polygon\": {\"vertices\": {\"x\": [0, 1], \"y\": [0]}}}]}]}",
       "2 x and 1 y values"},
      {"{\"body\": [{\"fixture\": [{\"chain\": {\"vertices\": {\"x\": [0, 0.001, 3], \"y\": [0, 0, 0]}}}]}]}",
       "chain vertices 0 and 1 are closer than b2_linearSlop"},
      {"{\"body\": [{\"fixture\": [{\"chain\": {\"vertices\": {\"x\": [0], \"y\": [0]}}}]}]}",
       "chain has 1 vertices"},
      {"{\"body\": [{\"fixture\": [{\"edge\": {\"vertex1\": 0, \"vertex2\": 0}}]}]}", "edge has zero length"},
      {"{\"body\": [{\"fixture\": [{\"filter-categoryBits\": 70000, \"circle\": {}}]}]}",
       "must be in 0..65535"},
      {"{\"body\": [{\"fixture\": [{\"sensor\": 2, \"circle\": {}}]}]}",
       "\"sensor\" must be true, false, 0 or 1"},
  };
  for (const BadCase& c : cases) {
    b2World world(b2Vec2(0, -10));
    RubeScene scene;
    const Status s = load_rube(c.json, "bad.json", world, &scene);
    EXPECT_EQ(s.code, StatusCode::invalid_input) << c.json;
    EXPECT_NE(s.message.find(c.expected), std::string::npos) << c.json << "\n  got: " << s.message;
    EXPECT_EQ(s.message.rfind("bad.json: ", 0), 0u) << s.message;
    EXPECT_EQ(world.GetBodyCount(), 0) << c.json;  // nothing created on error
    EXPECT_TRUE(scene.bodies.empty());
  }
  b2World world(b2Vec2(0, 0));
  const Status missing = load_rube_file("/nonexistent/level.json", world);
  EXPECT_NE(missing.message.find("/nonexistent/level.json"), std::string::npos);
}

TEST(Rube, BundledLevelsLoadAndIngestWithoutWarnings) {
  const std::filesystem::path dir = std::filesystem::path(NAVCORE_ASSETS_DIR) / "levels";
  int levels = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    ++levels;
    b2World world(b2Vec2(0, 0));
    RubeScene scene;
    const Status s = load_rube_file(entry.path().string(), world, &scene);
    ASSERT_TRUE(s.is_ok()) << s.message;
    EXPECT_FALSE(scene.bodies.empty()) << entry.path();
    IngestOptions options;
    if (const RubeFixture* b = scene.find_fixture("boundary")) options.boundary_fixture = b->fixture;
    NavWorld nav;
    Ingestion ingestion;
    const Status ing = ingest(world, nav, options, &ingestion);
    ASSERT_TRUE(ing.is_ok()) << entry.path() << ": " << ing.message;
    EXPECT_TRUE(ingestion.warnings.empty()) << entry.path() << ": " << ingestion.warnings.front().message;
    EXPECT_GT(nav.obstacle_count(), 0u) << entry.path();
  }
  EXPECT_GE(levels, 4);
}

}  // namespace
