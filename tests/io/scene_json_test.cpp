// The navcore.scene/1 reader and writer (CONTRACT.md §1).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "navcore/io/scene_json.h"

namespace navcore::io {
namespace {

using test::IsOk;

constexpr const char* kContractExample = R"({
  "format": "navcore.scene/1",
  "boundary": [[0,0],[100,0],[100,60],[0,60]],
  "obstacles": [
    {"id": "crate-1", "polygon": [[10,10],[14,10],[14,13],[10,13]]},
    {"id": "pillar",  "circle": {"center": [40,30], "radius": 2.5}}
  ],
  "queries": [
    {"id": "q1", "start": [2,2], "goal": [95,55]}
  ]
})";

/// The message parse_scene_json gives for `text` as "level.json" (empty when it parses).
std::string error_of(const std::string& text) {
  Scene scene;
  const Status s = parse_scene_json(text, "level.json", &scene);
  if (!s.is_ok()) {
    EXPECT_EQ(s.code, StatusCode::invalid_input);
    EXPECT_EQ(s.message.find('\n'), std::string::npos) << "one line: " << s.message;
  }
  return s.message;
}

std::string scene_with_obstacle(const std::string& obstacle) {
  return R"({"format": "navcore.scene/1", "obstacles": [{"id": "a", "polygon": [[0,0],[1,0],[0,1]]}, )" +
         obstacle + "]}";
}

TEST(SceneJson, ParsesTheContractExample) {
  Scene scene;
  ASSERT_TRUE(IsOk(parse_scene_json(kContractExample, "example.json", &scene)));
  ASSERT_TRUE(scene.boundary.has_value());
  EXPECT_EQ(scene.boundary->size(), 4u);
  EXPECT_EQ((*scene.boundary)[2], (Vec2{100, 60}));
  ASSERT_EQ(scene.obstacles.size(), 2u);
  EXPECT_EQ(scene.obstacles[0].id, "crate-1");
  EXPECT_EQ(scene.obstacles[0].kind, ObstacleDef::Kind::polygon);
  EXPECT_EQ(scene.obstacles[0].polygon.size(), 4u);
  EXPECT_EQ(scene.obstacles[1].id, "pillar");
  EXPECT_EQ(scene.obstacles[1].kind, ObstacleDef::Kind::circle);
  EXPECT_EQ(scene.obstacles[1].center, (Vec2{40, 30}));
  EXPECT_EQ(scene.obstacles[1].radius, 2.5);
  ASSERT_EQ(scene.queries.size(), 1u);
  EXPECT_EQ(scene.queries[0].id, "q1");
  EXPECT_EQ(scene.queries[0].start, (Vec2{2, 2}));
  EXPECT_EQ(scene.queries[0].goal, (Vec2{95, 55}));
}

TEST(SceneJson, OptionalPartsMayBeMissing) {
  Scene scene;
  ASSERT_TRUE(IsOk(parse_scene_json(R"({"format": "navcore.scene/1"})", "s", &scene)));
  EXPECT_FALSE(scene.boundary.has_value());
  EXPECT_TRUE(scene.obstacles.empty());
  EXPECT_TRUE(scene.queries.empty());
  ASSERT_TRUE(IsOk(parse_scene_json(
      R"({"format": "navcore.scene/1", "obstacles": [{"polygon": [[0,0],[1,0],[0,1]]}],
          "queries": [{"start": [5, 5], "goal": [6, 6]}], "extension": {"anything": true}})",
      "s", &scene)));
  EXPECT_EQ(scene.obstacles[0].id, "");
  EXPECT_EQ(scene.queries[0].id, "");
}

TEST(SceneJson, Holes) {
  Scene scene;
  ASSERT_TRUE(
      IsOk(parse_scene_json(scene_with_obstacle(R"({"id": "ring", "polygon": [[0,0],[10,0],[10,10],[0,10]],
      "holes": [[[2,2],[8,2],[8,8],[2,8]]]})"),
                            "s", &scene)));
  ASSERT_EQ(scene.obstacles[1].holes.size(), 1u);
  EXPECT_EQ(scene.obstacles[1].holes[0][1], (Vec2{8, 2}));
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "ring", "polygon": [[0,0],[10,0],[10,10],[0,10]],
      "holes": [[[2,2],[18,2],[8,8]]]})")),
            "level.json: obstacle 1 (\"ring\"): hole 0: vertex 1 lies outside the polygon");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "ring", "polygon": [[0,0],[10,0],[10,10]], "holes": 3})")),
            "level.json: obstacle 1 (\"ring\"): \"holes\" must be an array of polygons");
  EXPECT_EQ(error_of(scene_with_obstacle(
                R"({"id": "ring", "polygon": [[0,0],[10,0],[10,10]], "holes": [[[1,1]]]})")),
            "level.json: obstacle 1 (\"ring\"): hole 0: polygon has 1 vertices, needs at least 3");
  EXPECT_EQ(
      error_of(scene_with_obstacle(R"({"id": "ring", "polygon": [[0,0],[10,0],[10,10]], "holes": [4]})")),
      "level.json: obstacle 1 (\"ring\"): \"holes\" 0 must be an array of [x, y] pairs");
  EXPECT_EQ(
      error_of(scene_with_obstacle(R"({"id": "c", "circle": {"center": [0,0], "radius": 1}, "holes": []})")),
      "level.json: obstacle 1 (\"c\"): \"holes\" are only allowed with a \"polygon\"");
}

TEST(SceneJson, SyntaxErrorsSayWhere) {
  EXPECT_EQ(error_of(""), "level.json: empty file (expected a navcore.scene/1 JSON object)");
  EXPECT_EQ(error_of(" \n\t "), "level.json: empty file (expected a navcore.scene/1 JSON object)");
  const std::string truncated = error_of(std::string(kContractExample).substr(0, 120));
  EXPECT_EQ(truncated.rfind("level.json: not valid JSON: line ", 0), 0u) << truncated;
  const std::string nan = error_of(R"({"format": "navcore.scene/1", "boundary": [[NaN, 0]]})");
  EXPECT_EQ(nan.rfind("level.json: not valid JSON: line 1, column ", 0), 0u) << nan;
  EXPECT_NE(error_of("\x01\xff garbage").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("{\"format\": \"navcore.scene/1\"} trailing").find("not valid JSON"), std::string::npos);
  // Numbers beyond double range do not parse.
  EXPECT_NE(error_of(R"({"format": "navcore.scene/1", "boundary": [[1e400, 0]]})").find("not valid JSON"),
            std::string::npos);
}

TEST(SceneJson, TopLevelAndFormat) {
  EXPECT_EQ(error_of("[]"), "level.json: the top level must be a JSON object");
  EXPECT_EQ(error_of("42"), "level.json: the top level must be a JSON object");
  EXPECT_EQ(error_of("{}"), "level.json: missing \"format\" (expected \"navcore.scene/1\")");
  EXPECT_EQ(error_of(R"({"format": 1})"), "level.json: \"format\" must be a string (\"navcore.scene/1\")");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/2"})"),
            "level.json: unknown format \"navcore.scene/2\" (expected \"navcore.scene/1\")");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "obstacles": {}})"),
            "level.json: \"obstacles\" must be an array");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "queries": 3})"),
            "level.json: \"queries\" must be an array");
}

TEST(SceneJson, BoundaryErrors) {
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "boundary": {}})"),
            "level.json: boundary: \"boundary\" must be an array of [x, y] pairs");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "boundary": [[0,0],[1,0],[1]]})"),
            "level.json: boundary: \"boundary\" vertex 2 must be [x, y] with two numbers");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "boundary": [[0,0],[1,0],[1,"1"]]})"),
            "level.json: boundary: \"boundary\" vertex 2 must be [x, y] with two numbers");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "boundary": [[0,0],[1,0],[1,1,1]]})"),
            "level.json: boundary: \"boundary\" vertex 2 must be [x, y] with two numbers");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "boundary": [[0,0],[1e300,0],[1,1]]})"),
            "level.json: boundary: vertex 1 coordinate is out of range (|value| > 1e9)");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "boundary": [[0,0],[2,2],[2,0],[0,2]]})"),
            "level.json: boundary: self-intersecting polygon (edges 0 and 2 cross)");
}

TEST(SceneJson, ObstacleErrors) {
  EXPECT_EQ(error_of(scene_with_obstacle("7")), "level.json: obstacle 1: must be a JSON object");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": 7, "polygon": []})")),
            "level.json: obstacle 1: \"id\" must be a string");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "door"})")),
            "level.json: obstacle 1 (\"door\"): needs a \"polygon\" or a \"circle\"");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "door", "polygon": [], "circle": {}})")),
            "level.json: obstacle 1 (\"door\"): has both \"polygon\" and \"circle\"");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "door", "polygon": "square"})")),
            "level.json: obstacle 1 (\"door\"): \"polygon\" must be an array of [x, y] pairs");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "door", "polygon": [[0,0],[1,0],null]})")),
            "level.json: obstacle 1 (\"door\"): \"polygon\" vertex 2 must be [x, y] with two numbers");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "door", "polygon": [[0,0],[1,0]]})")),
            "level.json: obstacle 1 (\"door\"): polygon has 2 vertices, needs at least 3");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "door", "polygon": [[0,0],[1,0],[2,0]]})")),
            "level.json: obstacle 1 (\"door\"): polygon has zero area (all vertices on one line)");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "door", "polygon": [[0,0],[2,2],[2,0],[0,2]]})")),
            "level.json: obstacle 1 (\"door\"): self-intersecting polygon (edges 0 and 2 cross)");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "door", "polygon": [[0,0],[1,0],[0,1],[0,0]]})")),
            "level.json: obstacle 1 (\"door\"): repeated closing vertex (vertex 3 equals vertex 0; the ring "
            "closes by itself)");
}

TEST(SceneJson, CircleErrors) {
  const std::string shape =
      "level.json: obstacle 1 (\"p\"): \"circle\" must be {\"center\": [x, y], \"radius\": r}";
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "p", "circle": [40, 30, 2]})")), shape);
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "p", "circle": {"center": [40, 30]}})")), shape);
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "p", "circle": {"radius": 1}})")), shape);
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "p", "circle": {"center": [40], "radius": 1}})")),
            "level.json: obstacle 1 (\"p\"): \"center\" must be [x, y] with two numbers");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "p", "circle": {"center": [40, 30], "radius": "big"}})")),
            "level.json: obstacle 1 (\"p\"): \"radius\" must be a number");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "p", "circle": {"center": [40, 30], "radius": -1}})")),
            "level.json: obstacle 1 (\"p\"): circle radius is negative");
  EXPECT_EQ(error_of(scene_with_obstacle(R"({"id": "p", "circle": {"center": [4e9, 30], "radius": 1}})")),
            "level.json: obstacle 1 (\"p\"): circle center coordinate is out of range (|value| > 1e9)");
}

TEST(SceneJson, QueryErrors) {
  const std::string head =
      R"({"format": "navcore.scene/1", "queries": [{"id": "q1", "start": [0,0], "goal": [1,1]}, )";
  EXPECT_EQ(error_of(head + "[]]}"), "level.json: query 1: must be a JSON object");
  EXPECT_EQ(error_of(head + R"({"id": 3}]})"), "level.json: query 1: \"id\" must be a string");
  EXPECT_EQ(error_of(head + R"({"id": "q3", "goal": [1,1]}]})"),
            "level.json: query 1 (\"q3\"): missing \"start\"");
  EXPECT_EQ(error_of(head + R"({"id": "q3", "start": [1,1]}]})"),
            "level.json: query 1 (\"q3\"): missing \"goal\"");
  EXPECT_EQ(error_of(head + R"({"id": "q3", "start": [1,1], "goal": {"x": 1}}]})"),
            "level.json: query 1 (\"q3\"): \"goal\" must be [x, y] with two numbers");
  EXPECT_EQ(error_of(head + R"({"id": "q3", "start": [-2e9,1], "goal": [1, 1]}]})"),
            "level.json: query 1 (\"q3\"): start coordinate is out of range (|value| > 1e9)");
}

TEST(SceneJson, OffMeshLinks) {
  Scene scene;
  ASSERT_TRUE(IsOk(parse_scene_json(R"({"format": "navcore.scene/1", "links": [
      {"id": "ladder", "a": [0,0], "b": [3,4]},
      {"a": [1,1], "b": [9,9], "cost": 0.5, "two_way": false, "enabled": false}]})",
                                    "s", &scene)));
  ASSERT_EQ(scene.links.size(), 2u);
  EXPECT_EQ(scene.links[0].id, "ladder");
  EXPECT_DOUBLE_EQ(scene.links[0].cost, 5.0);  // the default: the ends' distance
  EXPECT_TRUE(scene.links[0].two_way);
  EXPECT_TRUE(scene.links[0].enabled);
  EXPECT_DOUBLE_EQ(scene.links[1].cost, 0.5);
  EXPECT_FALSE(scene.links[1].two_way);
  EXPECT_FALSE(scene.links[1].enabled);
  Scene back;
  ASSERT_TRUE(IsOk(parse_scene_json(scene_to_json(scene), "written.json", &back)));
  EXPECT_EQ(scene_to_json(back), scene_to_json(scene));
  const std::string head = R"({"format": "navcore.scene/1", "links": [{"a": [0,0], "b": [1,1]}, )";
  EXPECT_EQ(error_of(head + R"({"id": "door", "a": [0,0]}]})"),
            "level.json: link 1 (\"door\"): missing \"b\"");
  EXPECT_EQ(error_of(head + R"({"a": [0,0], "b": [1,1], "cost": "x"}]})"),
            "level.json: link 1: \"cost\" must be a number");
  EXPECT_EQ(error_of(head + R"({"a": [0,0], "b": [1,1], "two_way": 1}]})"),
            "level.json: link 1: \"two_way\" must be true or false");
  EXPECT_EQ(error_of(head + R"({"a": [0,0], "b": [1,1], "cost": -1}]})"),
            "level.json: link 1: cost must be finite, >= 0 and <= 1e9");
  EXPECT_EQ(error_of(R"({"format": "navcore.scene/1", "links": {}})"),
            "level.json: \"links\" must be an array");
}

TEST(SceneJson, RoundTrip) {
  Scene scene;
  ASSERT_TRUE(IsOk(parse_scene_json(kContractExample, "example.json", &scene)));
  // Awkward values: shortest round-trip doubles, ids needing escapes, a hole.
  ObstacleDef holed =
      ObstacleDef::make_polygon("ring \"7\"\n\\", {{0.1, 0.2}, {1e9, -1e9}, {1e9, 1e9}, {-1e9, 1e9}});
  holed.holes.push_back({{1, 1}, {1.0 / 3.0, 2.0 / 3.0}, {5e-300, 2}});
  scene.obstacles.push_back(holed);
  scene.obstacles.push_back(ObstacleDef::make_circle("", {-0.5, 123456.789}, 0));
  scene.queries.push_back({"", {std::nextafter(1.0, 2.0), -7.25}, {0, 0}});
  const std::string text = scene_to_json(scene);
  Scene back;
  ASSERT_TRUE(IsOk(parse_scene_json(text, "written.json", &back))) << text;
  EXPECT_EQ(back.boundary, scene.boundary);
  ASSERT_EQ(back.obstacles.size(), scene.obstacles.size());
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const ObstacleDef& a = scene.obstacles[i];
    const ObstacleDef& b = back.obstacles[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.polygon, b.polygon);
    EXPECT_EQ(a.holes, b.holes);
    if (a.kind == ObstacleDef::Kind::circle) {
      EXPECT_EQ(a.center, b.center);
      EXPECT_EQ(a.radius, b.radius);
    }
  }
  ASSERT_EQ(back.queries.size(), scene.queries.size());
  for (std::size_t i = 0; i < scene.queries.size(); ++i) {
    EXPECT_EQ(back.queries[i].id, scene.queries[i].id);
    EXPECT_EQ(back.queries[i].start, scene.queries[i].start);
    EXPECT_EQ(back.queries[i].goal, scene.queries[i].goal);
  }
  // Writing again gives the same text.
  EXPECT_EQ(scene_to_json(back), text);
}

TEST(SceneJson, InvalidScenesStillWriteValidJson) {
  Scene scene;
  scene.obstacles.push_back(ObstacleDef::make_circle("nan", {std::nan(""), 0}, INFINITY));
  Scene back;
  EXPECT_EQ(parse_scene_json(scene_to_json(scene), "w.json", &back).message,
            "w.json: obstacle 0 (\"nan\"): \"center\" must be [x, y] with two numbers");
}

TEST(SceneJson, EmptySceneRoundTrips) {
  Scene back;
  ASSERT_TRUE(IsOk(parse_scene_json(scene_to_json(Scene{}), "empty.json", &back)));
  EXPECT_FALSE(back.boundary.has_value());
  EXPECT_TRUE(back.obstacles.empty());
}

TEST(SceneJson, LoadSceneFile) {
  Scene scene;
  const Status missing = load_scene_file("/nonexistent/level.json", &scene);
  EXPECT_EQ(missing.code, StatusCode::invalid_input);
  EXPECT_EQ(missing.message, "/nonexistent/level.json: cannot open (No such file or directory)");
  // A directory opens but cannot be read.
  const Status dir = load_scene_file(test::assets_dir(), &scene);
  EXPECT_EQ(dir.code, StatusCode::invalid_input);
  EXPECT_NE(dir.message.find(test::assets_dir() + ": cannot read"), std::string::npos) << dir.message;

  const std::filesystem::path path = std::filesystem::temp_directory_path() / "navcore_io_test_scene.json";
  { std::ofstream(path) << kContractExample; }
  EXPECT_TRUE(IsOk(load_scene_file(path.string(), &scene)));
  EXPECT_EQ(scene.obstacles.size(), 2u);
  {
    std::ofstream(path) << R"({"format": "navcore.scene/1", "obstacles": [{"id": "x", "polygon": [[0,0]]}]})";
  }
  EXPECT_EQ(load_scene_file(path.string(), &scene).message,
            path.string() + ": obstacle 0 (\"x\"): polygon has 1 vertices, needs at least 3");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace navcore::io
