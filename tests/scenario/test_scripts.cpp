// Scripted scenarios (assets/scripts/*.json, CONTRACT.md §5) played through
// the budgeted query service: every reported path is valid and exactly
// shortest in the world as it stands in its tick, no tick exceeds the
// expansion budget, and each script's story holds (a door closing cuts the
// way, a removed wall opens a shortcut, ...).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <span>

#include "navcore/io/script.h"
#include "test_data.h"

namespace {

using namespace navcore;

struct Expected {
  std::string status;
  double length = -1;  // < 0: not checked beyond optimality
};

// Every walked stretch of a path is valid (pieces taking an off-mesh link jump).
bool walks_valid(const Roadmap& rm, const PathResult& r) {
  std::size_t from = 0;
  for (std::size_t k = 0; k <= r.links.size(); ++k) {
    const std::size_t to = k < r.links.size() ? r.links[k].piece : r.path.size() - 1;
    if (!rm.path_valid(std::span<const Vec2>(r.path).subspan(from, to - from + 1))) return false;
    if (k < r.links.size()) from = to + 1;
  }
  return true;
}

// The stories: what each request must end with.
const std::map<std::string, std::map<std::string, Expected>>& stories() {
  static const std::map<std::string, std::map<std::string, Expected>> s = {
      {"door_closes.json", {{"before", {"found", 36}}, {"after", {"unreachable"}}}},
      {"wall_removed.json", {{"detour", {"found"}}, {"shortcut", {"found", 30}}}},
      {"crate_pushed.json",
       {{"clear", {"found", 24}}, {"blocked-line", {"found"}}, {"clear-again", {"found", 24}}}},
      {"merge_and_split.json",
       {{"through-gap", {"found", 26}}, {"around-merged", {"found"}}, {"gap-again", {"found", 26}}}},
      {"cancelled.json", {{"zigzag", {"found"}}, {"doomed", {"cancelled"}}}},
      {"door_link.json",
       {{"through", {"found", 36}}, {"locked", {"unreachable"}}, {"open-again", {"found", 36}}}},
  };
  return s;
}

TEST(Scripts, EveryBundledScriptPlaysItsStoryWithExactPaths) {
  int scripts = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::assets_dir() + "/scripts")) {
    const std::string file = entry.path().filename().string();
    ASSERT_TRUE(stories().count(file)) << file << " has no story in this test";
    ++scripts;
    io::Script script;
    const Status st = io::load_script_file(entry.path().string(), &script);
    ASSERT_TRUE(st.is_ok()) << st.message;
    std::map<std::string, std::string> outcome;
    const Status played = io::play_script(script, [&](const io::TickLine& line) {
      EXPECT_LE(line.report.expansions, script.budget.expansions) << file << " tick " << line.tick;
      for (const auto& d : line.done) {
        outcome[d.id] = to_string(d.result.status);
        if (d.result.status != StatusCode::ok) continue;
        std::shared_ptr<const Roadmap> rm;
        ASSERT_TRUE(line.world->roadmap(script.roadmap, &rm).is_ok());
        EXPECT_TRUE(walks_valid(*rm, d.result)) << file << " " << d.id << " at tick " << line.tick;
        const PathResult fresh =
            line.world->find_path({d.result.path.front(), d.result.path.back()}, script.roadmap);
        EXPECT_NEAR(d.result.length, fresh.length, 1e-9) << file << " " << d.id << " at tick " << line.tick;
        const Expected& want = stories().at(file).at(d.id);
        if (want.length >= 0) {
          EXPECT_NEAR(d.result.length, want.length, 1e-9) << file << " " << d.id;
        }
      }
    });
    ASSERT_TRUE(played.is_ok()) << played.message;
    for (const auto& [id, want] : stories().at(file)) {
      EXPECT_EQ(outcome[id], want.status) << file << " " << id;
    }
  }
  EXPECT_GE(scripts, 6);
}

TEST(Scripts, ErrorsNameTheEvent) {
  io::Script script;
  const std::string text = R"({"format": "navcore.script/1", "scene": {"format": "navcore.scene/1"},
    "events": [{"tick": 1, "remove": "ghost"}]})";
  ASSERT_TRUE(io::parse_script_json(text, "t.json", ".", &script).is_ok());
  const Status played = io::play_script(script, [](const io::TickLine&) {});
  EXPECT_EQ(played.code, StatusCode::invalid_input);
  EXPECT_NE(played.message.find("event 0 (tick 1)"), std::string::npos) << played.message;
  EXPECT_NE(played.message.find("ghost"), std::string::npos) << played.message;
  const Status bad =
      io::parse_script_json(R"({"format": "navcore.script/1", "scene": {"format": "navcore.scene/1"},
    "events": [{"tick": 0, "add": {"id": "x", "polygon": [[0,0],[1,1],[1,0],[0,1]]}}]})",
                            "t.json", ".", &script);
  EXPECT_EQ(bad.code, StatusCode::invalid_input);
  EXPECT_NE(bad.message.find("event 0"), std::string::npos) << bad.message;
  const Status bad_link = io::parse_script_json(
      R"({"format": "navcore.script/1", "scene": {"format": "navcore.scene/1"},
    "events": [{"tick": 0, "disable_link": 3}]})",
      "t.json", ".", &script);
  EXPECT_NE(bad_link.message.find("\"disable_link\" must be a link id"), std::string::npos)
      << bad_link.message;
  ASSERT_TRUE(io::parse_script_json(R"({"format": "navcore.script/1", "scene": {"format": "navcore.scene/1"},
    "events": [{"tick": 2, "enable_link": "trapdoor"}]})",
                                    "t.json", ".", &script)
                  .is_ok());
  const Status no_link = io::play_script(script, [](const io::TickLine&) {});
  EXPECT_NE(no_link.message.find("event 0 (tick 2): no link \"trapdoor\""), std::string::npos)
      << no_link.message;
  EXPECT_FALSE(io::parse_script_json("{\"format\": \"navcore.script/2\"}", "t.json", ".", &script).is_ok());
  EXPECT_FALSE(io::parse_script_json("[", "t.json", ".", &script).is_ok());
}

}  // namespace
