// Scripted scenario tests over the bundled scenes: every query of every
// assets/scenes/*.json file against the hand-derived answers in
// assets/scenes/expected.json (status, and length where found), with every
// returned path checked valid, and the roadmap held equal to the brute-force
// builder's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "navcore/io/scene_json.h"
#include "navcore/world.h"
#include "test_data.h"

namespace {

using namespace navcore;

nlohmann::json load_expected() {
  std::ifstream in(test::assets_dir() + "/scenes/expected.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

TEST(Scenes, EveryBundledSceneMatchesItsHandDerivedAnswers) {
  const nlohmann::json expected = load_expected();
  int scenes = 0, checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::assets_dir() + "/scenes")) {
    const std::string file = entry.path().filename().string();
    if (entry.path().extension() != ".json" || file == "expected.json") continue;
    ++scenes;
    ASSERT_TRUE(expected.contains(file)) << file << " has no expected answers";
    Scene scene;
    const Status st = io::load_scene_file(entry.path().string(), &scene);
    ASSERT_TRUE(st.is_ok()) << st.message;
    NavWorld world;
    ASSERT_TRUE(world.load_scene(scene).is_ok());
    std::shared_ptr<const Roadmap> rm, naive;
    ASSERT_TRUE(world.roadmap({}, &rm).is_ok());
    RoadmapOptions reference;
    reference.method = BuildMethod::naive;
    ASSERT_TRUE(world.roadmap(reference, &naive).is_ok());
    EXPECT_EQ(rm->edge_list(), naive->edge_list()) << file;
    SearchWorkspace ws;
    for (const QueryDef& q : scene.queries) {
      ASSERT_TRUE(expected[file].contains(q.id)) << file << ": query " << q.id << " has no expected answer";
      const auto& want = expected[file][q.id];
      const PathResult r = find_path(*rm, ws, {q.start, q.goal});
      EXPECT_EQ(std::string(to_string(r.status)), want["status"].get<std::string>()) << file << " " << q.id;
      if (r.status == StatusCode::ok && want.contains("length")) {
        // Exact answers to 1e-9; circles (approximated by circumscribed
        // polygons) state their own tolerance, and are never shorter.
        const double tol = want.value("tolerance", 1e-9);
        EXPECT_NEAR(r.length, want["length"].get<double>(), tol)
            << file << " " << q.id << ": " << want.value("why", "");
        if (want.contains("tolerance")) {
          EXPECT_GE(r.length, want["length"].get<double>() - 1e-9);
        }
        EXPECT_TRUE(rm->path_valid(r.path)) << file << " " << q.id;
      }
      ++checked;
    }
  }
  EXPECT_GE(scenes, 5);
  EXPECT_GE(checked, 10);
}

}  // namespace
