// navcore/grid.h: blocked-cell grids (Moving AI maps, tile maps) as a static
// obstacle layer of a NavWorld.
#pragma once

#include <cstdint>
#include <vector>

#include "navcore/types.h"

namespace navcore {

/// A grid of square cells. Cell (x, y) is the square [x, x+1] x [y, y+1] in
/// grid units (scaled by `cell_size` and shifted by `origin` into the world).
/// Row y = 0 is the first row of the file; with Moving AI maps y grows
/// downwards, which navcore does not care about (it never assumes an "up").
struct GridMap {
  int width = 0;
  int height = 0;
  /// width * height flags, row-major: blocked[y * width + x] != 0 means blocked.
  std::vector<std::uint8_t> blocked;
  Vec2 origin{0.0, 0.0};
  double cell_size = 1.0;

  bool is_blocked(int x, int y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) return true;
    return blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(x)] != 0;
  }
};

/// The boundary rings of the blocked cells, merged (one ring per boundary
/// curve, not one square per cell), each oriented with the blocked side on its
/// left, collinear vertices removed. Outside the grid counts as blocked, so the
/// rectangle's own outline is among the rings where free cells touch it.
/// Two blocked cells that touch diagonally give two ring corners at the same
/// point: the pinch is kept (it is not a doorway, CONTRACT.md §3).
std::vector<Ring> trace_grid_boundary(const GridMap& grid);

}  // namespace navcore
