// The bundled scenes (assets/scenes) parse, and assets/scenes/expected.json
// describes exactly their queries.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io_test_util.h"
#include "navcore/io/scene_json.h"

namespace navcore::io {
namespace {

namespace fs = std::filesystem;
using test::IsOk;

TEST(Assets, EveryBundledSceneParsesAndRoundTrips) {
  const fs::path dir = fs::path(test::assets_dir()) / "scenes";
  std::size_t scenes = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "expected.json") continue;
    SCOPED_TRACE(entry.path().string());
    Scene scene;
    ASSERT_TRUE(IsOk(load_scene_file(entry.path().string(), &scene)));
    EXPECT_FALSE(scene.queries.empty());
    Scene back;
    ASSERT_TRUE(IsOk(parse_scene_json(scene_to_json(scene), "rewritten", &back)));
    EXPECT_EQ(scene_to_json(back), scene_to_json(scene));
    ++scenes;
  }
  EXPECT_GE(scenes, 5u);
}

TEST(Assets, ExpectedResultsCoverEveryQuery) {
  const fs::path dir = fs::path(test::assets_dir()) / "scenes";
  std::ifstream in(dir / "expected.json");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json expected = nlohmann::json::parse(text.str(), nullptr, false);
  ASSERT_TRUE(expected.is_object());
  const std::set<std::string> statuses = {"found", "unreachable", "start_blocked", "goal_blocked"};
  for (const auto& [file, queries] : expected.items()) {
    SCOPED_TRACE(file);
    Scene scene;
    ASSERT_TRUE(IsOk(load_scene_file((dir / file).string(), &scene)));
    ASSERT_TRUE(queries.is_object());
    ASSERT_EQ(queries.size(), scene.queries.size());
    for (const QueryDef& q : scene.queries) {
      ASSERT_TRUE(queries.contains(q.id)) << q.id;
      const nlohmann::json& e = queries[q.id];
      ASSERT_TRUE(e.contains("status") && e["status"].is_string());
      EXPECT_TRUE(statuses.count(e["status"].get<std::string>())) << e["status"];
      EXPECT_TRUE(e.contains("why") && e["why"].is_string()) << q.id;
      if (e["status"] == "found") {
        EXPECT_TRUE(e.contains("length") && e["length"].is_number()) << q.id;
      }
    }
  }
  // Every scene has its expectations.
  std::size_t scenes = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".json" && entry.path().filename() != "expected.json") {
      EXPECT_TRUE(expected.contains(entry.path().filename().string())) << entry.path();
      ++scenes;
    }
  }
  EXPECT_EQ(scenes, expected.size());
}

}  // namespace
}  // namespace navcore::io
