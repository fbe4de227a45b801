// Debug draw: the view transform, what the draw_* functions emit for a known
// world (counted by a recording backend), pending searches, and the SVG text.
#include <gtest/gtest.h>

#include <string>

#include "navcore/debug_draw.h"
#include "navcore/query_service.h"
#include "navcore/world.h"

namespace {

using namespace navcore;

// Counts every primitive and remembers the points handed to it.
struct RecordingDraw : DebugDraw {
  int polygons = 0, solids = 0, segments = 0, points = 0, circles = 0, solid_circles = 0, texts = 0;
  std::vector<Vec2> point_positions;
  std::vector<std::pair<Vec2, Vec2>> segment_ends;
  void polygon(std::span<const Vec2>, Color, double) override { ++polygons; }
  void solid_polygon(std::span<const Ring>, Color) override { ++solids; }
  void segment(Vec2 a, Vec2 b, Color, double) override {
    ++segments;
    segment_ends.push_back({a, b});
  }
  void point(Vec2 p, double, Color) override {
    ++points;
    point_positions.push_back(p);
  }
  void circle(Vec2, double, Color, double) override { ++circles; }
  void solid_circle(Vec2, double, Color) override { ++solid_circles; }
};

NavWorld two_boxes_world() {
  NavWorld world;
  EXPECT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("a", {{0, 0}, {2, 0}, {2, 2}, {0, 2}})).is_ok());
  EXPECT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("b", {{5, 0}, {7, 0}, {7, 2}, {5, 2}})).is_ok());
  EXPECT_TRUE(world.add_obstacle(ObstacleDef::make_circle("c", {3.5, 5}, 1.0)).is_ok());
  return world;
}

TEST(ViewTransform, FitKeepsAspectCentresAndPutsYUp) {
  Bounds box;
  box.add({0, 0});
  box.add({10, 5});
  const ViewTransform t = ViewTransform::fit(box, Viewport{0, 0, 220, 220}, 10);
  EXPECT_DOUBLE_EQ(t.scale, 20.0);  // width limits: 200 px / 10 units
  const Vec2 lo = t.to_pixels({0, 0}), hi = t.to_pixels({10, 5});
  EXPECT_DOUBLE_EQ(lo.x, 10.0);
  EXPECT_DOUBLE_EQ(hi.x, 210.0);
  EXPECT_GT(lo.y, hi.y);  // y up in the world is up (smaller row) in the image
  EXPECT_DOUBLE_EQ(0.5 * (lo.y + hi.y), 110.0);
  const Vec2 back = t.to_world(t.to_pixels({3.25, -1.5}));
  EXPECT_NEAR(back.x, 3.25, 1e-12);
  EXPECT_NEAR(back.y, -1.5, 1e-12);
}

TEST(ViewTransform, SecondPanelIsOffsetByItsViewport) {
  Bounds box;
  box.add({0, 0});
  box.add({4, 4});
  const ViewTransform left = ViewTransform::fit(box, Viewport{0, 0, 100, 100}, 0);
  const ViewTransform right = ViewTransform::fit(box, Viewport{100, 0, 100, 100}, 0);
  EXPECT_DOUBLE_EQ(right.to_pixels({1, 1}).x - left.to_pixels({1, 1}).x, 100.0);
  EXPECT_DOUBLE_EQ(right.to_pixels({1, 1}).y, left.to_pixels({1, 1}).y);
}

TEST(DebugDraw, ObstaclesRoadmapAndPathEmitOnePrimitivePerItem) {
  NavWorld world = two_boxes_world();
  std::shared_ptr<const Roadmap> roadmap;
  ASSERT_TRUE(world.roadmap(RoadmapOptions{}, &roadmap).is_ok());

  RecordingDraw obstacles;
  draw_obstacles(obstacles, world);
  EXPECT_EQ(obstacles.solids, 2);         // the two boxes
  EXPECT_EQ(obstacles.polygons, 2);       // their outlines
  EXPECT_EQ(obstacles.solid_circles, 1);  // the circle
  EXPECT_EQ(obstacles.circles, 1);

  RecordingDraw graph;
  draw_roadmap(graph, *roadmap);
  EXPECT_EQ(static_cast<std::size_t>(graph.segments), roadmap->edge_list().size());
  EXPECT_EQ(static_cast<std::size_t>(graph.points), roadmap->node_count());
  EXPECT_GT(graph.segments, 0);
  for (std::uint32_t v = 0; v < roadmap->node_count(); ++v)
    EXPECT_EQ(graph.point_positions[v], roadmap->node_position(v));

  RecordingDraw path;
  const PathResult r = world.find_path({{-1, 1}, {8, 1}});
  ASSERT_EQ(r.status, StatusCode::ok);
  draw_path(path, r.path, Color{1, 0, 0, 1}, 2.0);
  EXPECT_EQ(static_cast<std::size_t>(path.segments), r.path.size() - 1);
  EXPECT_EQ(static_cast<std::size_t>(path.points), r.path.size());
}

TEST(DebugDraw, InflatedDrawsEveryBoundaryRingAndOneFill) {
  NavWorld world = two_boxes_world();
  std::shared_ptr<const Roadmap> roadmap;
  ASSERT_TRUE(world.roadmap(RoadmapOptions{GraphSpec{}, 0.5}, &roadmap).is_ok());
  RecordingDraw d;
  draw_inflated(d, *roadmap);
  EXPECT_EQ(static_cast<std::size_t>(d.polygons), roadmap->boundary_rings().size());
  EXPECT_EQ(d.solids, 1);
}

TEST(DebugDraw, PendingShowsWaitingAndActiveRequestsUntilTheyFinish) {
  NavWorld world = two_boxes_world();
  QueryServiceDef def;
  def.max_active = 1;
  QueryService service(world, def);
  const RequestId a = service.request({-1, 1}, {8, 1});
  service.request({-1, 3}, {8, 3});
  auto views = service.pending_requests();
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].id, a);
  EXPECT_EQ(views[0].start, (Vec2{-1, 1}));
  EXPECT_FALSE(views[0].active);  // nobody admitted before the first tick

  service.tick(TickBudget{1});  // admits one request and joins its ends
  views = service.pending_requests();
  ASSERT_FALSE(views.empty());
  int active = 0;
  for (const auto& v : views) active += v.active ? 1 : 0;
  EXPECT_EQ(active, 1);  // max_active = 1

  RecordingDraw d;
  draw_pending(d, service);
  EXPECT_EQ(static_cast<std::size_t>(d.segments), views.size());
  EXPECT_EQ(static_cast<std::size_t>(d.circles), views.size());

  while (service.pending() > 0) service.tick(TickBudget{});
  EXPECT_TRUE(service.pending_requests().empty());
  RecordingDraw none;
  draw_pending(none, service);
  EXPECT_EQ(none.segments, 0);
}

TEST(SvgDraw, WritesOneElementPerPrimitiveInPixelCoordinates) {
  SvgDraw svg(100, 50, Color{1, 1, 1, 1});
  Bounds box;
  box.add({0, 0});
  box.add({10, 5});
  svg.set_view(ViewTransform::fit(box, Viewport{0, 0, 100, 50}, 0));
  svg.segment({0, 0}, {10, 5}, Color{1, 0, 0, 0.5f}, 2.0);
  svg.solid_polygon(std::vector<Ring>{{{0, 0}, {1, 0}, {1, 1}}}, Color{0, 0, 1, 1});
  svg.text({1, 1}, "a<b & \"c\"", 10, Color{0, 0, 0, 1});
  const std::string doc = svg.finish();
  EXPECT_EQ(doc.rfind("<svg ", 0), 0u);
  EXPECT_NE(doc.find("</svg>"), std::string::npos);
  // World (0,0) is the bottom-left pixel corner, (10,5) the top-right one.
  EXPECT_NE(doc.find("<line x1=\"0.00\" y1=\"50.00\" x2=\"100.00\" y2=\"0.00\""), std::string::npos) << doc;
  EXPECT_NE(doc.find("stroke=\"rgb(255,0,0)\" stroke-opacity=\"0.500\""), std::string::npos) << doc;
  EXPECT_NE(doc.find("fill-rule=\"evenodd\""), std::string::npos);
  EXPECT_NE(doc.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos) << doc;
  EXPECT_EQ(doc.find("a<b"), std::string::npos);
}

TEST(SvgDraw, ClipRectanglesWrapWhatFollowsInAGroup) {
  SvgDraw svg(200, 100, Color{0, 0, 0, 0});
  const Viewport left{0, 0, 100, 100};
  svg.set_clip(&left);
  svg.point({1, 1}, 3, Color{});
  svg.set_clip(nullptr);
  svg.point({2, 2}, 3, Color{});
  const std::string doc = svg.finish();
  EXPECT_NE(
      doc.find("<clipPath id=\"clip1\"><rect x=\"0.00\" y=\"0.00\" width=\"100.00\" height=\"100.00\"/>"),
      std::string::npos)
      << doc;
  const std::size_t open = doc.find("<g clip-path=\"url(#clip1)\">");
  const std::size_t close = doc.find("</g>");
  ASSERT_NE(open, std::string::npos);
  ASSERT_NE(close, std::string::npos);
  EXPECT_LT(open, doc.find("<circle"));
  EXPECT_LT(doc.find("<circle"), close);   // the first dot is clipped
  EXPECT_GT(doc.rfind("<circle"), close);  // the second is not
  EXPECT_EQ(doc.find("<rect x=\"0\""), std::string::npos);
}

TEST(WorldBounds, CoversObstaclesAndCircles) {
  const NavWorld world = two_boxes_world();
  const Bounds b = world_bounds(world);
  EXPECT_EQ(b.lo, (Vec2{0, 0}));
  EXPECT_EQ(b.hi, (Vec2{7, 6}));
  EXPECT_TRUE(world_bounds(NavWorld{}).empty());
}

}  // namespace
