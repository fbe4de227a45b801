// navcore/io/movingai.h: Moving AI grid benchmarks (CONTRACT.md §2): `.map`
// and `.scen` files.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "navcore/grid.h"
#include "navcore/status.h"
#include "navcore/types.h"

namespace navcore::io {

/// Parses a `.map` file ("type octile", "height H", "width W", "map", then H
/// rows of W characters). '.', 'G' and 'S' are passable, every other
/// character blocked. Tolerates "\r\n". Errors name the source and line.
/// [Limit: width, height in 1..65536 and width*height <= 2^28]
Status parse_movingai_map(std::string_view text, std::string_view source, GridMap* out);
Status load_movingai_map(const std::string& path, GridMap* out);

/// One scenario line of a `.scen` file.
struct Scenario {
  int bucket = 0;
  std::string map;
  int map_width = 0;
  int map_height = 0;
  int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;
  double optimal_length = 0.0;  ///< the file's octile optimum
};

/// Parses a `.scen` file ("version 1" or "version 1.0", tab- or
/// space-separated columns). Errors name the source and line.
Status parse_movingai_scen(std::string_view text, std::string_view source, std::vector<Scenario>* out);
Status load_movingai_scen(const std::string& path, std::vector<Scenario>* out);

/// The scenario's start and goal in grid coordinates: cell centres (x + 0.5,
/// y + 0.5) by default, the lattice points (x, y) with `lattice` (the any-angle
/// literature's convention, used by the reference lengths).
Vec2 scenario_start(const Scenario& s, bool lattice);
Vec2 scenario_goal(const Scenario& s, bool lattice);

}  // namespace navcore::io
