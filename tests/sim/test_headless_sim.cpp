// Scenario test: the headless simulation (demos/headless_sim) on every
// bundled level. Every agent must arrive within the frame limit, no agent
// may pass through a wall (its centre stays at least radius - slop from the
// ingested geometry, by brute force and by FCL), every planned path keeps the
// planning radius (FCL), and no tick exceeds its expansion budget (the
// query service's guarantee). Expansion budgets only: tests don't time.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sim.h"

namespace {

using namespace navcore;

// Box2D lets contacts overlap by about b2_linearSlop (0.005 m); pushes from
// neighbours add a little. A body through a wall would be off by ~radius.
constexpr double kContactSlop = 0.03;

sim::SimConfig config_for(const std::string& level) {
  sim::SimConfig c;
  c.level = std::string(NAVCORE_ASSETS_DIR) + "/levels/" + level;
  c.agents = 10;
  c.radius = 0.4;
  c.seed = 7;
  c.max_frames = 3600;
  c.budget = TickBudget{150, std::numeric_limits<double>::infinity()};
  c.fcl_every = 3;
  return c;
}

class HeadlessSim : public ::testing::TestWithParam<std::string> {};

TEST_P(HeadlessSim, EveryAgentArrivesWithoutPassingThroughWallsWithinBudget) {
  const sim::SimConfig config = config_for(GetParam());
  sim::Simulation simulation;
  const Status s = simulation.setup(config);
  ASSERT_TRUE(s.is_ok()) << s.message;
  simulation.run();
  const sim::SimSummary sum = simulation.summary();

  EXPECT_EQ(sum.arrived, config.agents)
      << GetParam() << ": " << sum.stuck << " agents stuck after " << sum.frames << " frames";
  EXPECT_LT(sum.frames, config.max_frames);
  for (const sim::Agent& a : simulation.agents()) {
    EXPECT_EQ(a.phase, sim::Agent::Phase::arrived);
    EXPECT_GE(a.min_clearance, -kContactSlop)
        << GetParam() << ": agent from (" << a.start.x << ", " << a.start.y << ") came within "
        << a.min_clearance + config.radius << " of a wall";
    EXPECT_GE(a.planned_length, a.straight_length - 1e-9);  // a path is never shorter than the straight line
  }
  if (sum.fcl) {
    EXPECT_GE(*sum.min_agent_fcl_clearance, -kContactSlop) << GetParam();
    // Paths are planned for radius + margin. The inflation's round joins are
    // polygons within WorldDef::arc_tolerance of the exact arcs, but with
    // their vertices outside and their chords' midpoints INSIDE the exact
    // Minkowski sum (a unit square inflated by 0.5: vertices at 0.501,
    // chord midpoints at 0.49896), so a path may come up to the tolerance
    // inside the planning radius (measured here: 4.7e-4, by FCL and by the
    // brute force alike). world.h calls the inflation conservative; it is
    // within the tolerance on both sides.
    EXPECT_GE(*sum.min_path_fcl_clearance, -simulation.nav().def().arc_tolerance) << GetParam();
  }
  ASSERT_EQ(simulation.ticks().size(), static_cast<std::size_t>(sum.frames));
  for (const TickReport& t : simulation.ticks()) ASSERT_LE(t.expansions, config.budget.expansions);
  EXPECT_LE(sum.tick_max_expansions, config.budget.expansions);
  EXPECT_GT(sum.tick_max_expansions, 0u);
}

INSTANTIATE_TEST_SUITE_P(Levels, HeadlessSim,
                         ::testing::Values("arena.json", "rooms.json", "maze.json", "movingai_arena.json"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return p.param.substr(0, p.param.find('.'));
                         });

TEST(HeadlessSimLevels, EveryBundledLevelIsCovered) {
  int levels = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(NAVCORE_ASSETS_DIR) + "/levels"))
    levels += e.path().extension() == ".json" ? 1 : 0;
  EXPECT_EQ(levels, 4) << "a new level in assets/levels needs a line in INSTANTIATE_TEST_SUITE_P";
}

TEST(HeadlessSimDeterminism, SameSeedAndExpansionBudgetGiveTheSameRun) {
  sim::SimConfig config = config_for("rooms.json");
  config.fcl_every = 0;
  sim::Simulation a, b;
  ASSERT_TRUE(a.setup(config).is_ok());
  ASSERT_TRUE(b.setup(config).is_ok());
  a.run();
  b.run();
  ASSERT_EQ(a.frame(), b.frame());
  for (std::size_t i = 0; i < a.agents().size(); ++i) {
    EXPECT_EQ(a.agents()[i].arrival_frame, b.agents()[i].arrival_frame);
    EXPECT_EQ(a.agents()[i].trail, b.agents()[i].trail);
  }
}

TEST(HeadlessSimSetup, BadLevelAndOptionsAreStatuses) {
  sim::SimConfig config = config_for("no-such-level.json");
  sim::Simulation s;
  const Status missing = s.setup(config);
  EXPECT_FALSE(missing.is_ok());
  EXPECT_NE(missing.message.find("no-such-level.json"), std::string::npos);
  config = config_for("arena.json");
  config.agents = 0;
  sim::Simulation t;
  EXPECT_EQ(t.setup(config).code, StatusCode::invalid_input);
}

}  // namespace
