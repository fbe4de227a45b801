// pictures.h: the headless simulation's pictures, drawn through navcore's
// debug draw: PNG through navcore::draw_cairo when it is built, SVG otherwise.
#pragma once

#include <string>

#include "gif.h"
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

/// One animation frame: agents, their remaining paths, pending searches, a
/// status line. Written to `path` unless it is empty, and appended to `gif`
/// when given (an open GifWriter of frame_size(); PNG builds only).
Status write_frame_picture(const Simulation& sim, const std::string& path, int width,
                           GifWriter* gif = nullptr);

/// The pixel height of write_frame_picture's and write_trails_picture's pictures.
int picture_height(const Simulation& sim, int width);

/// True when animation frames can go into a GIF (the cairo backend is built).
bool can_write_gif();

}  // namespace navcore::sim
