// pictures.h: the headless simulation's pictures, drawn through navcore's
// debug draw: PNG through navcore::draw_cairo when it is built, SVG otherwise.
#pragma once

#include <string>

#include "sim.h"

namespace navcore::sim {

/// ".png" with cairo, ".svg" without.
const char* picture_extension();

/// The level with its roadmaps side by side: the visibility graph and theta:12
/// for the agents' planning radius, each with one agent's path on it. When a
/// roadmap cannot be built its panel says why (`note` gets the message).
Status write_roadmap_picture(Simulation& sim, const std::string& path, int panel_width, std::string* note);

/// The level, every agent's trail, its start (dot) and goal (ring).
Status write_trails_picture(const Simulation& sim, const std::string& path, int width);

/// One animation frame: agents, their remaining paths, pending searches, a status line.
Status write_frame_picture(const Simulation& sim, const std::string& path, int width);

}  // namespace navcore::sim
