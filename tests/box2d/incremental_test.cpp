// Box2D worlds that change (static bodies created, destroyed, moved with
// SetTransform, fixtures added to and destroyed on a body): after each
// Box2DWorldAdapter::sync() the NavWorld's roadmap is carried over
// incrementally and equals the roadmap of a fresh ingestion of the b2World.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "box2d_test_support.h"
#include "navcore/box2d.h"
#include "navcore/world.h"

namespace navcore::box2d {
namespace {

using Edge = std::pair<std::pair<double, double>, std::pair<double, double>>;

std::set<Edge> edges_by_point(const Roadmap& rm) {
  std::set<Edge> out;
  for (const auto& [u, v] : rm.edge_list()) {
    const Vec2 a = rm.node_position(u), b = rm.node_position(v);
    out.insert({{a.x, a.y}, {b.x, b.y}});
  }
  return out;
}

std::set<std::pair<double, double>> nodes_by_point(const Roadmap& rm) {
  std::set<std::pair<double, double>> out;
  for (std::uint32_t u = 0; u < rm.node_count(); ++u)
    out.insert({rm.node_position(u).x, rm.node_position(u).y});
  return out;
}

b2Body* add_static(b2World& world, std::mt19937& rng) {
  std::uniform_real_distribution<float> pos(0.0f, 30.0f), half(0.3f, 2.5f), turn(0.0f, 3.14159f);
  b2BodyDef bd;
  bd.type = b2_staticBody;
  bd.position.Set(pos(rng), pos(rng));
  bd.angle = rng() % 2 == 0 ? 0.0f : turn(rng);
  b2Body* body = world.CreateBody(&bd);
  switch (rng() % 3) {
    case 0: {
      b2PolygonShape box;
      box.SetAsBox(half(rng), half(rng));
      body->CreateFixture(&box, 0.0f);
      break;
    }
    case 1: {
      b2CircleShape circle;
      circle.m_radius = half(rng);
      body->CreateFixture(&circle, 0.0f);
      break;
    }
    default: {
      b2EdgeShape edge;
      edge.SetTwoSided({-half(rng), 0.0f}, {half(rng), 0.5f});
      body->CreateFixture(&edge, 0.0f);
      break;
    }
  }
  return body;
}

void expect_equals_fresh_ingestion(b2World& world, NavWorld& nav, const RoadmapOptions& options,
                                   const IngestOptions& ingest_options, const std::string& what) {
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(nav.roadmap(options, &rm).is_ok()) << what;
  NavWorld fresh(nav.def());
  ASSERT_TRUE(ingest(world, fresh, ingest_options).is_ok()) << what;
  std::shared_ptr<const Roadmap> ref;
  ASSERT_TRUE(fresh.roadmap(options, &ref).is_ok()) << what;
  ASSERT_EQ(nodes_by_point(*rm), nodes_by_point(*ref)) << what;
  ASSERT_EQ(edges_by_point(*rm), edges_by_point(*ref)) << what;
}

void run(std::uint32_t seed, double radius, bool skin) {
  std::mt19937 rng(seed);
  WorldDef def;
  def.build_threads = 1;
  def.arc_tolerance = 0.01;
  def.circle_tolerance = 0.01;
  RoadmapOptions options;
  options.radius = radius;
  IngestOptions ingest_options;
  ingest_options.include_skin = skin;
  for (int scene = 0; scene < 6; ++scene) {
    b2World world({0.0f, -10.0f});
    std::vector<b2Body*> bodies;
    for (int k = 0; k < 8; ++k) bodies.push_back(add_static(world, rng));
    NavWorld nav(def);
    Box2DWorldAdapter adapter(world, nav, ingest_options);
    ASSERT_TRUE(adapter.sync().is_ok());
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(nav.roadmap(options, &rm).is_ok());
    for (int step = 0; step < 12; ++step) {
      const std::string what = "seed " + std::to_string(seed) + " scene " + std::to_string(scene) + " step " +
                               std::to_string(step);
      // One to three physics-side changes per sync.
      const int changes = 1 + static_cast<int>(rng() % 3);
      for (int c = 0; c < changes; ++c) {
        const auto roll = rng() % 4;
        if (roll == 0 || bodies.size() < 3) {
          bodies.push_back(add_static(world, rng));
        } else if (roll == 1) {
          const std::size_t k = rng() % bodies.size();
          if (rng() % 2 == 0) {
            ASSERT_TRUE(adapter.notify_body_destroyed(bodies[k]).is_ok());
          }
          world.DestroyBody(bodies[k]);
          bodies.erase(bodies.begin() + static_cast<std::ptrdiff_t>(k));
        } else if (roll == 2) {
          b2Body* b = bodies[rng() % bodies.size()];
          const b2Vec2 p = b->GetPosition();
          const float dx = static_cast<float>(static_cast<int>(rng() % 5) - 2) * 0.4f;
          b->SetTransform({p.x + dx, p.y + 0.3f}, b->GetAngle() + 0.2f);
        } else {
          // A second fixture on an existing body, or one destroyed.
          b2Body* b = bodies[rng() % bodies.size()];
          if (b->GetFixtureList() != nullptr && b->GetFixtureList()->GetNext() != nullptr) {
            b2Fixture* f = b->GetFixtureList();
            ASSERT_TRUE(adapter.notify_fixture_destroyed(f).is_ok());
            b->DestroyFixture(f);
          } else {
            b2PolygonShape box;
            box.SetAsBox(0.8f, 0.4f, {1.0f, 0.5f}, 0.3f);
            b->CreateFixture(&box, 0.0f);
          }
        }
      }
      SyncReport report;
      ASSERT_TRUE(adapter.sync(&report).is_ok()) << what;
      ASSERT_TRUE(nav.roadmap(options, &rm).is_ok()) << what;
      EXPECT_TRUE(rm->stats().incremental || report.added + report.removed + report.moved == 0) << what;
      expect_equals_fresh_ingestion(world, nav, options, ingest_options, what);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(Box2DIncremental, StaticBodiesEqualFreshIngestion) { run(21, 0.0, true); }
TEST(Box2DIncremental, StaticBodiesWithoutSkinEqualFreshIngestion) { run(22, 0.0, false); }
TEST(Box2DIncremental, InflatedStaticBodiesEqualFreshIngestion) { run(23, 0.25, true); }

}  // namespace
}  // namespace navcore::box2d
