// sim.h: the headless agent simulation behind demos/headless_sim and the
// scenario test (tests/sim).
//
// A Box2D world is loaded from a R.U.B.E. level (navcore/rube.h); its static
// bodies are ingested into a NavWorld by Box2DWorldAdapter (the fixture named
// "boundary", a loop chain, becomes the walkable outline). N dynamic circle
// bodies (the agents) get random starts and goals in the free space. Every
// frame of a fixed-timestep loop:
//   1. QueryService::tick(budget) advances the pending path requests;
//   2. finished requests hand their paths to the agents (an unreachable goal
//      is replaced by a new random one and requested again);
//   3. each agent's path follower steers: seek the next waypoint, slow down
//      for the last one (arrival), push away from close neighbours
//      (separation); an agent that makes no progress for a while asks for a
//      new path from where it stands;
//   4. b2World::Step; contacts keep agents out of walls and apart.
// An agent that reaches its goal leaves the level (its body is disabled), as
// agents reaching an exit would.
//
// Measurements: navigation time and expansions per tick, planned path length
// against the straight line, every agent's least distance to the obstacles
// over the run (brute force over the ingested geometry, and FCL's
// ClearanceService when navcore::fcl is built), the FCL clearance of every
// planned path.
#pragma once

#include <box2d/box2d.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "navcore/box2d.h"
#include "navcore/debug_draw.h"
#include "navcore/query_service.h"
#include "navcore/rube.h"
#include "navcore/world.h"

namespace navcore::sim {

struct SimConfig {
  std::string level;    ///< R.U.B.E. JSON file
  int agents = 24;      ///< [Limit: 1..1000]
  double radius = 0.4;  ///< agent radius [Units: m] [Limit: > 0]
  /// Roadmap radius = radius + plan_margin: paths keep this much air from walls.
  double plan_margin = 0.1;
  GraphSpec graph{};
  /// Navigation budget per tick (expansions and/or microseconds).
  TickBudget budget{std::numeric_limits<std::uint64_t>::max(), 1000.0};
  std::uint32_t seed = 1;
  int max_frames = 3600;  ///< the run stops here (60 s at 60 Hz)
  double dt = 1.0 / 60.0;
  double max_speed = 3.0;   ///< [Units: m/s]
  double max_accel = 20.0;  ///< [Units: m/s^2]
  /// Starts and goals at least this far apart (as a fraction of the level's diagonal).
  double min_trip_fraction = 0.3;
  /// Distance to the goal that counts as arrived (as a fraction of the radius).
  double arrive_fraction = 0.5;
  /// Seconds without progress before an agent asks for a new path.
  double stuck_seconds = 2.0;
  /// Record each agent's position every this many frames (its trail).
  int trail_every = 3;
  /// Also measure clearance with FCL every this many frames (0: never).
  int fcl_every = 6;
};

struct Agent {
  enum class Phase : std::uint8_t { planning, moving, arrived };
  b2Body* body = nullptr;
  Vec2 start, goal;
  Phase phase = Phase::planning;
  RequestId request;
  std::vector<Vec2> path;
  std::size_t next = 1;          ///< the waypoint being sought
  double planned_length = 0.0;   ///< length of the first path found
  double straight_length = 0.0;  ///< |goal - start|
  int arrival_frame = -1;
  int replans = 0;              ///< extra requests (no progress, or a new goal)
  double best_remaining = 0.0;  ///< least remaining distance so far (progress)
  int progress_frame = 0;       ///< frame of the last progress
  double min_clearance =
      std::numeric_limits<double>::infinity();  ///< least centre distance to walls - radius
  double min_fcl_clearance = std::numeric_limits<double>::infinity();  ///< the same by FCL
  std::vector<Vec2> trail;
};

struct SimSummary {
  int agents = 0;
  int arrived = 0;
  int stuck = 0;  ///< not arrived when the run ended
  int frames = 0;
  int requests = 0;
  double mean_path_ratio = 0.0;  ///< mean planned length / straight-line distance
  double tick_p50_us = 0.0, tick_p99_us = 0.0, tick_max_us = 0.0;
  std::uint64_t tick_max_expansions = 0;
  int ticks_over_time_budget = 0;
  std::vector<std::pair<int, double>>
      first_overruns;                ///< (tick, microseconds) of the first few ticks over the time budget
  double min_agent_clearance = 0.0;  ///< least (centre distance to walls - radius) over agents and frames
  std::optional<double> min_agent_fcl_clearance;  ///< the same by FCL (when built)
  std::optional<double> min_path_fcl_clearance;   ///< least FCL clearance of a planned path - plan radius
  bool fcl = false;
  double roadmap_build_ms = 0.0;
};

class Simulation {
 public:
  Simulation();
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Loads the level, ingests it, builds the roadmap, places the agents and
  /// queues their requests. The message names the file or the problem.
  Status setup(const SimConfig& config);
  /// One frame; false once every agent arrived or the frame limit is reached.
  bool step();
  /// Runs step() until it returns false.
  void run(const std::function<void(const Simulation&)>& after_frame = {});

  const SimConfig& config() const;
  int frame() const;
  const std::vector<Agent>& agents() const;
  NavWorld& nav();
  const NavWorld& nav() const;
  const QueryService& service() const;
  const std::vector<TickReport>& ticks() const;
  /// The roadmap the agents plan on.
  std::shared_ptr<const Roadmap> roadmap() const;
  /// The level's bounding box.
  Bounds bounds() const;
  /// Distance from a point to the ingested obstacle geometry (brute force; 0 inside).
  double wall_distance(Vec2 p) const;
  SimSummary summary() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace navcore::sim
