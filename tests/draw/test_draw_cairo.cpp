// The cairo backend: pixels land where the view transform says, even-odd
// holes stay unfilled, PNG encoding produces a PNG, bad sizes are a Status.
#include <gtest/gtest.h>

#include <cmath>

#include "navcore/draw_cairo.h"
#include "navcore/world.h"

namespace {

using namespace navcore;

bool near(Color a, Color b, float tol = 0.02f) {
  return std::fabs(a.r - b.r) < tol && std::fabs(a.g - b.g) < tol && std::fabs(a.b - b.b) < tol &&
         std::fabs(a.a - b.a) < tol;
}

TEST(CairoDraw, FillsWithEvenOddRuleInWorldCoordinatesYUp) {
  CairoDraw img(100, 100, Color{1, 1, 1, 1});
  ASSERT_TRUE(img.status().is_ok());
  Bounds box;
  box.add({0, 0});
  box.add({10, 10});
  img.set_view(ViewTransform::fit(box, Viewport{0, 0, 100, 100}, 0));
  const Color blue{0, 0, 1, 1};
  // A 10x10 square with a 4x4 hole in the middle.
  img.solid_polygon(std::vector<Ring>{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{3, 3}, {7, 3}, {7, 7}, {3, 7}}},
                    blue);
  EXPECT_TRUE(near(img.pixel(10, 10), blue));
  EXPECT_TRUE(near(img.pixel(50, 50), Color{1, 1, 1, 1}));  // the hole
  // A red dot at world (1, 9): near the TOP-left of the image (y up).
  img.point({1, 9}, 6, Color{1, 0, 0, 1});
  EXPECT_TRUE(near(img.pixel(10, 10), Color{1, 0, 0, 1}));
  EXPECT_TRUE(near(img.pixel(10, 90), blue));
}

TEST(CairoDraw, ClipKeepsDrawingInsideItsPanel) {
  CairoDraw img(100, 50, Color{1, 1, 1, 1});
  const Viewport left{0, 0, 50, 50};
  img.set_clip(&left);
  img.solid_polygon(std::vector<Ring>{{{-1000, -1000}, {1000, -1000}, {1000, 1000}, {-1000, 1000}}},
                    Color{0, 0, 1, 1});
  EXPECT_TRUE(near(img.pixel(25, 25), Color{0, 0, 1, 1}));
  EXPECT_TRUE(near(img.pixel(75, 25), Color{1, 1, 1, 1}));  // outside the clip: untouched
  img.set_clip(nullptr);
  img.point(img.view().to_world({75, 25}), 6, Color{1, 0, 0, 1});
  EXPECT_TRUE(near(img.pixel(75, 25), Color{1, 0, 0, 1}));
}

TEST(CairoDraw, RgbaReadsBackStraightColoursRowByRowFromTheTop) {
  CairoDraw img(3, 2, Color{1, 1, 1, 1});
  img.set_view(ViewTransform::fit(Bounds{{0, 0}, {3, 2}}, Viewport{0, 0, 3, 2}, 0));
  img.solid_polygon(std::vector<Ring>{{{0, 1}, {1, 1}, {1, 2}, {0, 2}}},
                    Color{1, 0, 0, 1});  // top-left pixel
  const std::vector<unsigned char> px = img.rgba();
  ASSERT_EQ(px.size(), 3u * 2u * 4u);
  EXPECT_EQ(px[0], 255);  // top-left: red
  EXPECT_EQ(px[1], 0);
  EXPECT_EQ(px[2], 0);
  EXPECT_EQ(px[3], 255);
  EXPECT_EQ(px[4 * 4 + 1], 255);  // bottom row, middle: white
}

TEST(CairoDraw, EncodesPngAndReportsBadSizesAndPaths) {
  CairoDraw img(8, 4, Color{0, 0, 0, 0});
  std::vector<unsigned char> png;
  ASSERT_TRUE(img.encode_png(&png).is_ok());
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  EXPECT_EQ(png[2], 'N');
  EXPECT_EQ(png[3], 'G');

  CairoDraw bad(0, 10, Color{});
  EXPECT_EQ(bad.status().code, StatusCode::invalid_input);
  EXPECT_NE(bad.status().message.find("0x10"), std::string::npos);
  bad.segment({0, 0}, {1, 1}, Color{}, 1);  // harmless on a failed surface
  EXPECT_FALSE(bad.write_png("/tmp/never.png").is_ok());

  const Status s = img.write_png("/nonexistent-dir/x.png");
  EXPECT_FALSE(s.is_ok());
  EXPECT_NE(s.message.find("/nonexistent-dir/x.png"), std::string::npos);
}

TEST(CairoDraw, DrawsAWorldWithTheSharedFunctions) {
  NavWorld world;
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("box", {{2, 2}, {8, 2}, {8, 8}, {2, 8}})).is_ok());
  std::shared_ptr<const Roadmap> roadmap;
  ASSERT_TRUE(world.roadmap(RoadmapOptions{GraphSpec{}, 1.0}, &roadmap).is_ok());
  DrawStyle style;
  CairoDraw img(120, 120, style.background);
  Bounds box;
  box.add({0, 0});
  box.add({10, 10});
  img.set_view(ViewTransform::fit(box, Viewport{0, 0, 120, 120}, 10));
  draw_inflated(img, *roadmap, style);
  draw_obstacles(img, world, style);
  draw_roadmap(img, *roadmap, style);
  EXPECT_TRUE(near(img.pixel(60, 60), style.obstacle_fill));
  // Between the obstacle and its inflation (world x = 1.5, y = 5): the translucent inflated fill.
  const Vec2 p = img.view().to_pixels({1.5, 5});
  const Color c = img.pixel(static_cast<int>(p.x), static_cast<int>(p.y));
  EXPECT_FALSE(near(c, style.background));
  EXPECT_FALSE(near(c, style.obstacle_fill));
  // Far outside: background.
  EXPECT_TRUE(near(img.pixel(2, 2), style.background));
}

}  // namespace

namespace {

TEST(CairoDraw, InflatedFillCoversOutsideABoundaryAndObstaclesInside) {
  using namespace navcore;
  NavWorld world;
  ASSERT_TRUE(world.set_boundary({{0, 0}, {10, 0}, {10, 10}, {0, 10}}).is_ok());
  ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("box", {{4, 4}, {6, 4}, {6, 6}, {4, 6}})).is_ok());
  std::shared_ptr<const Roadmap> roadmap;
  ASSERT_TRUE(world.roadmap(RoadmapOptions{GraphSpec{}, 1.0}, &roadmap).is_ok());
  DrawStyle style;
  style.inflated_fill = Color{1, 0, 0, 1};
  CairoDraw img(100, 100, Color{1, 1, 1, 1});
  Bounds box;
  box.add({-1, -1});
  box.add({11, 11});
  img.set_view(ViewTransform::fit(box, Viewport{0, 0, 100, 100}, 0));
  draw_inflated(img, *roadmap, style);
  auto at = [&](Vec2 w) {
    const Vec2 p = img.view().to_pixels(w);
    return img.pixel(static_cast<int>(p.x), static_cast<int>(p.y));
  };
  EXPECT_TRUE(near(at({-0.5, 5}), style.inflated_fill));  // outside the boundary: blocked
  EXPECT_TRUE(near(at({0.5, 5}), style.inflated_fill));   // within the radius of the boundary
  EXPECT_TRUE(near(at({2.0, 2.0}), Color{1, 1, 1, 1}));   // free
  EXPECT_TRUE(near(at({5, 5}), style.inflated_fill));     // the inflated box
}

}  // namespace
