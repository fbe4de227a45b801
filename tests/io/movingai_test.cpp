// Moving AI .map / .scen parsing (CONTRACT.md §2), on inline text and on every
// shared benchmark file.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "navcore/io/movingai.h"

namespace navcore::io {
namespace {

using test::IsOk;

std::string map_error(const std::string& text) {
  GridMap grid;
  const Status s = parse_movingai_map(text, "m.map", &grid);
  EXPECT_EQ(s.message.find('\n'), std::string::npos) << s.message;
  return s.message;
}

std::string scen_error(const std::string& text) {
  std::vector<Scenario> out;
  const Status s = parse_movingai_scen(text, "s.scen", &out);
  EXPECT_EQ(s.message.find('\n'), std::string::npos) << s.message;
  return s.message;
}

TEST(MovingAiMap, ParsesCellsAndPassability) {
  GridMap g;
  ASSERT_TRUE(IsOk(parse_movingai_map("type octile\nheight 2\nwidth 4\nmap\n.GS@\nTW.O\n", "m.map", &g)));
  EXPECT_EQ(g.width, 4);
  EXPECT_EQ(g.height, 2);
  ASSERT_EQ(g.blocked.size(), 8u);
  const std::vector<std::uint8_t> expected = {0, 0, 0, 1, 1, 1, 0, 1};
  EXPECT_EQ(g.blocked, expected);
  EXPECT_FALSE(g.is_blocked(0, 0));
  EXPECT_TRUE(g.is_blocked(3, 0));
  EXPECT_TRUE(g.is_blocked(0, 1));
  EXPECT_FALSE(g.is_blocked(2, 1));
  EXPECT_TRUE(g.is_blocked(4, 0));  // outside
}

TEST(MovingAiMap, ToleratesCrlfTrailingSpaceAndTabs) {
  GridMap g;
  ASSERT_TRUE(IsOk(
      parse_movingai_map("type octile\r\nheight\t2 \r\nwidth  3\r\nmap\r\n...\r\n@@. \r\n\r\n", "m", &g)));
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.blocked, (std::vector<std::uint8_t>{0, 0, 0, 1, 1, 0}));
  // No final newline, width before height.
  ASSERT_TRUE(IsOk(parse_movingai_map("type octile\nwidth 1\nheight 1\nmap\n@", "m", &g)));
  EXPECT_EQ(g.blocked, (std::vector<std::uint8_t>{1}));
}

TEST(MovingAiMap, Errors) {
  EXPECT_EQ(map_error(""), "m.map: empty file (expected a Moving AI map header)");
  EXPECT_EQ(map_error("type octile\nheight 2\n"), "m.map: truncated header: no \"map\" line");
  EXPECT_EQ(map_error("type tile\nheight 2\nwidth 2\nmap\n..\n..\n"),
            "m.map:1: unsupported map type \"type tile\" (expected \"type octile\")");
  EXPECT_EQ(map_error("type octile\nheight two\nwidth 2\nmap\n"),
            "m.map:2: height must be one whole number, got \"height two\"");
  EXPECT_EQ(map_error("type octile\nheight 2.5\nwidth 2\nmap\n"),
            "m.map:2: height must be one whole number, got \"height 2.5\"");
  EXPECT_EQ(map_error("type octile\nheight 0\nwidth 2\nmap\n"),
            "m.map:2: height 0 is out of range (1..65536)");
  EXPECT_EQ(map_error("type octile\nheight 2\nwidth 65537\nmap\n"),
            "m.map:3: width 65537 is out of range (1..65536)");
  EXPECT_EQ(map_error("type octile\nheight 2\nwidth 99999999999\nmap\n"),
            "m.map:3: width must be one whole number, got \"width 99999999999\"");
  EXPECT_EQ(map_error("type octile\nheight 2\nmap\n..\n"), "m.map:3: missing \"width\" line before \"map\"");
  EXPECT_EQ(map_error("type octile\nwidth 2\nmap\n..\n"), "m.map:3: missing \"height\" line before \"map\"");
  EXPECT_EQ(map_error("type octile\nheight 2\nwidth 2\nsize 4\nmap\n"),
            "m.map:4: unexpected header line \"size 4\" (expected type, height, width or map)");
  EXPECT_EQ(map_error("type octile\nheight 65536\nwidth 65536\nmap\n"),
            "m.map: map 65536x65536 has more than 2^28 cells");
  // A header that claims more cells than the file holds allocates nothing.
  EXPECT_EQ(map_error("type octile\nheight 16384\nwidth 16384\nmap\n...\n"),
            "m.map: truncated: the header says 16384x16384 but the file holds fewer cells");
  EXPECT_EQ(map_error("type octile\nheight 3\nwidth 2\nmap\n..\n..\n"), "m.map: truncated: 2 of 3 map rows");
  EXPECT_EQ(map_error("type octile\nheight 2\nwidth 3\nmap\n...\n..\n.\n"),
            "m.map:6: map row 1 has 2 cells, expected 3");
  EXPECT_EQ(map_error("type octile\nheight 2\nwidth 2\nmap\n..\n...\n"),
            "m.map:6: map row 1 has 3 cells, expected 2");
  EXPECT_EQ(map_error("type octile\nheight 1\nwidth 2\nmap\n..\n..\n"),
            "m.map:6: unexpected text after the last map row (the header says 1 rows)");
}

TEST(MovingAiScen, ParsesTabsAndSpaces) {
  std::vector<Scenario> s;
  ASSERT_TRUE(IsOk(parse_movingai_scen(
      "version 1\n0\tmaps/dao/arena.map\t49\t49\t1\t11\t1\t12\t1\n3\tarena.map\t49\t49\t2\t3\t40\t41\t50.5\n",
      "s", &s)));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].bucket, 0);
  EXPECT_EQ(s[0].map, "maps/dao/arena.map");
  EXPECT_EQ(s[0].map_width, 49);
  EXPECT_EQ(s[0].map_height, 49);
  EXPECT_EQ(s[0].start_x, 1);
  EXPECT_EQ(s[0].start_y, 11);
  EXPECT_EQ(s[0].goal_x, 1);
  EXPECT_EQ(s[0].goal_y, 12);
  EXPECT_EQ(s[0].optimal_length, 1.0);
  EXPECT_EQ(s[1].bucket, 3);
  EXPECT_EQ(s[1].map, "arena.map");
  EXPECT_EQ(s[1].optimal_length, 50.5);

  ASSERT_TRUE(
      IsOk(parse_movingai_scen("version 1.0\r\n61 maps/bgmaps/AR0011SR.map 512 512 210 395 87 201 244.95 \r\n"
                               "\r\n\r\n",
                               "s", &s)));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].map_width, 512);
  EXPECT_EQ(s[0].goal_y, 201);
  EXPECT_DOUBLE_EQ(s[0].optimal_length, 244.95);

  // A tab-separated map column may hold spaces.
  ASSERT_TRUE(
      IsOk(parse_movingai_scen("version 1\n0\tmy maps/a b.map\t4\t4\t0\t0\t3\t3\t4.24264\n", "s", &s)));
  EXPECT_EQ(s[0].map, "my maps/a b.map");

  ASSERT_TRUE(IsOk(parse_movingai_scen("version 1\n", "s", &s)));
  EXPECT_TRUE(s.empty());
}

TEST(MovingAiScen, StartAndGoalPoints) {
  Scenario s;
  s.start_x = 3;
  s.start_y = 4;
  s.goal_x = 10;
  s.goal_y = 0;
  EXPECT_EQ(scenario_start(s, false), (Vec2{3.5, 4.5}));
  EXPECT_EQ(scenario_goal(s, false), (Vec2{10.5, 0.5}));
  EXPECT_EQ(scenario_start(s, true), (Vec2{3, 4}));
  EXPECT_EQ(scenario_goal(s, true), (Vec2{10, 0}));
}

TEST(MovingAiScen, Errors) {
  const std::string v = "version 1\n";
  EXPECT_EQ(scen_error(""), "s.scen: empty file (expected \"version 1\")");
  EXPECT_EQ(scen_error("\n  \n"), "s.scen: empty file (expected \"version 1\")");
  EXPECT_EQ(scen_error("0\ta.map\t4\t4\t0\t0\t1\t1\t1\n"),
            "s.scen:1: expected \"version 1\", got \"0?a.map?4?4?0?0?1?1?1\"");
  EXPECT_EQ(scen_error("version 2\n"), "s.scen:1: unsupported scenario version \"2\" (expected 1)");
  EXPECT_EQ(scen_error("version\n"), "s.scen:1: expected \"version 1\", got \"version\"");
  EXPECT_EQ(
      scen_error(v + "0\ta.map\t4\t4\t0\t0\t1\t1\n"),
      "s.scen:2: expected 9 columns (bucket, map, width, height, start x, start y, goal x, goal y, optimal "
      "length), found 8");
  EXPECT_EQ(scen_error(v + "x\ta.map\t4\t4\t0\t0\t1\t1\t1\n"),
            "s.scen:2: bucket must be a whole number, got \"x\"");
  EXPECT_EQ(scen_error(v + "0\ta.map\t4\t4\t0\t0.5\t1\t1\t1\n"),
            "s.scen:2: start y must be a whole number, got \"0.5\"");
  EXPECT_EQ(scen_error(v + "0\ta.map\t4\t4\t0\t0\t1\t1\tnan\n"),
            "s.scen:2: optimal length must be a finite number >= 0, got \"nan\"");
  EXPECT_EQ(scen_error(v + "0\ta.map\t4\t4\t0\t0\t1\t1\t-1\n"),
            "s.scen:2: optimal length must be a finite number >= 0, got \"-1\"");
  EXPECT_EQ(scen_error(v + "-1\ta.map\t4\t4\t0\t0\t1\t1\t1\n"), "s.scen:2: bucket must be >= 0");
  EXPECT_EQ(scen_error(v + "0\ta.map\t0\t4\t0\t0\t1\t1\t1\n"),
            "s.scen:2: map size 0x4 is out of range (1..65536)");
  EXPECT_EQ(scen_error(v + "\n0\ta.map\t4\t4\t4\t0\t1\t1\t1\n"),
            "s.scen:3: start (4, 0) lies outside the 4x4 map");
  EXPECT_EQ(scen_error(v + "0\ta.map\t4\t4\t0\t0\t1\t-1\t1\n"),
            "s.scen:2: goal (1, -1) lies outside the 4x4 map");
  EXPECT_EQ(scen_error(v + "0\t\t4\t4\t0\t0\t1\t1\t1\n"), "s.scen:2: empty map name");
}

TEST(MovingAiFiles, LoadErrorsNameThePath) {
  GridMap g;
  std::vector<Scenario> s;
  EXPECT_EQ(load_movingai_map("/nonexistent/x.map", &g).message,
            "/nonexistent/x.map: cannot open (No such file or directory)");
  EXPECT_EQ(load_movingai_scen("/nonexistent/x.scen", &s).message,
            "/nonexistent/x.scen: cannot open (No such file or directory)");
}

struct SharedBenchmark {
  const char* scen;  ///< relative to the Moving AI folder; the map is the name without ".scen"
  int width;
  int height;
  std::size_t scenarios;
};

// Sizes from the maps' headers; scenario counts are the non-blank lines after
// "version" (arena2 and den520d end in blank lines), the same as the number of
// rows in reference/polyanya-lengths/*.csv.
constexpr SharedBenchmark kShared[] = {
    {"bgmaps/AR0011SR.map.scen", 512, 512, 1280},
    {"dao/arena.map.scen", 49, 49, 160},
    {"dao/arena2.map.scen", 281, 209, 929},
    {"dao/brc202d.map.scen", 530, 481, 2519},
    {"dao/den520d.map.scen", 256, 257, 888},
    {"dao/hrt201n.map.scen", 294, 305, 1210},
    {"dao/lak303d.map.scen", 194, 194, 1060},
    {"dao/orz100d.map.scen", 412, 395, 2419},
    {"gppc-maze/maze-400-4.map.scen", 400, 400, 6900},
    {"rooms/32room_000.map.scen", 512, 512, 1900},
    {"sc1/Aurora.map.scen", 1024, 768, 2990},
    {"sc1/Caldera.map.scen", 512, 512, 1690},
};

TEST(MovingAiFiles, EverySharedBenchmarkParses) {
  namespace fs = std::filesystem;
  const fs::path root = test::movingai_dir();
  if (!fs::is_directory(root)) GTEST_SKIP() << "no Moving AI folder at " << root;
  std::size_t checked = 0;
  for (const SharedBenchmark& b : kShared) {
    const fs::path scen_path = root / b.scen;
    const fs::path map_path = scen_path.parent_path() / scen_path.stem();  // drops ".scen"
    SCOPED_TRACE(scen_path.string());
    GridMap g;
    ASSERT_TRUE(IsOk(load_movingai_map(map_path.string(), &g)));
    EXPECT_EQ(g.width, b.width);
    EXPECT_EQ(g.height, b.height);
    EXPECT_EQ(g.blocked.size(), static_cast<std::size_t>(b.width) * static_cast<std::size_t>(b.height));
    std::vector<Scenario> s;
    ASSERT_TRUE(IsOk(load_movingai_scen(scen_path.string(), &s)));
    EXPECT_EQ(s.size(), b.scenarios);
    for (const Scenario& sc : s) {
      ASSERT_EQ(sc.map_width, g.width);
      ASSERT_EQ(sc.map_height, g.height);
      // Benchmark endpoints are passable cells.
      ASSERT_FALSE(g.is_blocked(sc.start_x, sc.start_y)) << sc.start_x << "," << sc.start_y;
      ASSERT_FALSE(g.is_blocked(sc.goal_x, sc.goal_y));
      ASSERT_EQ(fs::path(sc.map).filename(), map_path.filename());
    }
    ++checked;
  }
  EXPECT_EQ(checked, std::size(kShared));

  // Every .map / .scen in the folder is one of the above (nothing unchecked).
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".map" || ext == ".scen") ++files;
  }
  EXPECT_EQ(files, 2 * std::size(kShared));
}

TEST(MovingAiFiles, ArenaDetails) {
  namespace fs = std::filesystem;
  const fs::path root = test::movingai_dir();
  if (!fs::is_directory(root)) GTEST_SKIP() << "no Moving AI folder at " << root;
  GridMap g;
  ASSERT_TRUE(IsOk(load_movingai_map((root / "dao/arena.map").string(), &g)));
  std::size_t blocked = 0;
  for (const std::uint8_t b : g.blocked) blocked += b;
  EXPECT_EQ(blocked, 347u);  // 'T' cells; the other 2054 are '.'
  std::vector<Scenario> s;
  ASSERT_TRUE(IsOk(load_movingai_scen((root / "dao/arena.map.scen").string(), &s)));
  ASSERT_EQ(s.size(), 160u);
  // First and last lines of the file.
  EXPECT_EQ(s[0].map, "maps/dao/arena.map");
  EXPECT_EQ(s[0].start_x, 1);
  EXPECT_EQ(s[0].start_y, 11);
  EXPECT_EQ(s[0].goal_x, 1);
  EXPECT_EQ(s[0].goal_y, 12);
  EXPECT_EQ(s[0].optimal_length, 1.0);
  EXPECT_EQ(s[159].bucket, 15);
  EXPECT_EQ(s[159].goal_y, 46);
}

}  // namespace
}  // namespace navcore::io
