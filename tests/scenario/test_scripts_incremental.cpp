// Scripted scenarios (assets/scripts/*.json) follow their edits through the
// incremental roadmap path: in every tick whose edits changed the world, the
// roadmap the query service searches was carried over from the previous one
// (Roadmap::Stats::incremental) and equals a rebuild of the same obstacles.
// Each script plays with its own graph and again as a Θ_12 and a Yao_8
// roadmap (incremental_cone.cpp).
#include <gtest/gtest.h>

#include <filesystem>

#include "navcore/io/script.h"
#include "test_data.h"

namespace {

using namespace navcore;

TEST(ScriptsIncremental, EditsReachTheRoadmapIncrementallyAndEqualARebuild) {
  int changed_ticks = 0;
  int cone_changed_ticks = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::assets_dir() + "/scripts")) {
    for (const char* graph : {"", "theta:12", "yao:8"}) {
      const std::string file = entry.path().filename().string() + (*graph ? std::string(" as ") + graph : "");
      io::Script script;
      ASSERT_TRUE(io::load_script_file(entry.path().string(), &script).is_ok()) << file;
      if (*graph) {
        ASSERT_TRUE(parse_graph_spec(graph, &script.roadmap.graph).is_ok());
      }
      bool first = true;
      std::uint64_t last_version = 0;
      const Status played = io::play_script(script, [&](const io::TickLine& line) {
        std::shared_ptr<const Roadmap> rm;
        ASSERT_TRUE(line.world->roadmap(script.roadmap, &rm).is_ok()) << file;
        // Off-mesh link toggles change the tick's output but not the geometry
        // (no roadmap change at all): only geometry edits count here.
        const bool geometry_changed = line.world->version() != last_version;
        last_version = line.world->version();
        if (line.world_changed && geometry_changed && !first) {
          ++changed_ticks;
          if (*graph) ++cone_changed_ticks;
          EXPECT_TRUE(rm->stats().incremental) << file << " tick " << line.tick;
        }
        first = false;
        NavWorld fresh(line.world->def());
        if (line.world->boundary()) {
          ASSERT_TRUE(fresh.set_boundary(*line.world->boundary()).is_ok());
        }
        for (ObstacleId id : line.world->obstacle_ids())
          ASSERT_TRUE(fresh.add_obstacle(*line.world->obstacle(id)).is_ok());
        std::shared_ptr<const Roadmap> ref;
        ASSERT_TRUE(fresh.roadmap(script.roadmap, &ref).is_ok());
        ASSERT_EQ(rm->node_count(), ref->node_count()) << file << " tick " << line.tick;
        for (std::uint32_t u = 0; u < rm->node_count(); ++u)
          ASSERT_EQ(rm->node_position(u), ref->node_position(u)) << file << " tick " << line.tick;
        EXPECT_EQ(rm->edge_list(), ref->edge_list()) << file << " tick " << line.tick;
      });
      ASSERT_TRUE(played.is_ok()) << file << ": " << played.message;
    }
  }
  EXPECT_GE(changed_ticks, 15);
  EXPECT_GE(cone_changed_ticks, 10);
}

}  // namespace
