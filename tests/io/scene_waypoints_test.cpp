// The scene format's optional "waypoints" list (docs/scene-format-extensions.md).
#include <string>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "navcore/io/scene_json.h"

namespace navcore::io {
namespace {

using test::IsOk;

std::string error_of(const std::string& waypoints) {
  Scene scene;
  const std::string text =
      R"({"format": "navcore.scene/1", "obstacles": [], "waypoints": )" + waypoints + "}";
  const Status s = parse_scene_json(text, "level.json", &scene);
  return s.message;
}

TEST(SceneWaypoints, ParseAndRoundTrip) {
  Scene scene;
  ASSERT_TRUE(IsOk(parse_scene_json(
      R"({"format": "navcore.scene/1", "obstacles": [], "waypoints": [[1, 2], [3.5, -4], [1e-3, 7]]})",
      "w.json", &scene)));
  ASSERT_EQ(scene.waypoints.size(), 3u);
  EXPECT_EQ(scene.waypoints[1], (Vec2{3.5, -4}));
  Scene again;
  ASSERT_TRUE(IsOk(parse_scene_json(scene_to_json(scene), "again.json", &again)));
  EXPECT_EQ(again.waypoints, scene.waypoints);
  // Optional: absent means none, and the writer leaves it out then.
  Scene none;
  ASSERT_TRUE(IsOk(parse_scene_json(R"({"format": "navcore.scene/1", "obstacles": []})", "n.json", &none)));
  EXPECT_TRUE(none.waypoints.empty());
  EXPECT_EQ(scene_to_json(none).find("waypoints"), std::string::npos);
}

TEST(SceneWaypoints, ErrorsNameTheWaypoint) {
  EXPECT_EQ(error_of("{}"), "level.json: \"waypoints\" must be an array of [x, y] pairs");
  EXPECT_EQ(error_of("[[0, 0], [1]]"), "level.json: waypoint 1: must be [x, y] with two numbers");
  EXPECT_EQ(error_of("[[0, 0], [2e9, 1]]"),
            "level.json: waypoint 1: its coordinate is out of range (|value| > 1e9)");
  EXPECT_EQ(error_of("[[0, 0], [1, 1], [0, 0]]"), "level.json: waypoints 0 and 2 are the same point");
}

TEST(SceneWaypoints, TheSampleLevelHasThem) {
  Scene scene;
  ASSERT_TRUE(IsOk(load_scene_file(test::assets_dir() + "/samples/sample_level.json", &scene)));
  EXPECT_EQ(scene.waypoints.size(), 25u);
}

}  // namespace
}  // namespace navcore::io
