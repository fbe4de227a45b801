// grid.cpp: tracing the boundary of a blocked-cell grid into merged rings.
#include <cstdint>
#include <vector>

#include "grid_trace.h"
#include "navcore/grid.h"

namespace navcore {
namespace detail {

std::vector<std::vector<IPoint>> trace_grid_rings(const GridMap& grid, bool outside_blocked, i64 unit,
                                                  IPoint origin) {
  const int W = grid.width, H = grid.height;
  auto blocked = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= W || y >= H) return outside_blocked;
    return grid.blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(W) +
                        static_cast<std::size_t>(x)] != 0;
  };
  // Lattice vertices (x, y), 0 <= x <= W, 0 <= y <= H. Each unit edge between a
  // blocked and a free cell is directed so that the blocked cell is on its
  // left (the left of direction (dx, dy) is (-dy, dx)):
  //   (x,y)->(x+1,y) when cell (x,y) is blocked and (x,y-1) free; reversed otherwise;
  //   (x,y)->(x,y+1) when cell (x-1,y) is blocked and (x,y) free; reversed otherwise.
  // A vertex has one outgoing edge, or two at a pinch (two cells touching
  // diagonally); each vertex stores up to two outgoing directions.
  const std::size_t VW = static_cast<std::size_t>(W) + 1, VH = static_cast<std::size_t>(H) + 1;
  enum : std::uint8_t { E = 1, N = 2, Wd = 4, S = 8 };  // +x, +y, -x, -y
  std::vector<std::uint8_t> out(VW * VH, 0);
  auto vid = [&](int x, int y) { return static_cast<std::size_t>(y) * VW + static_cast<std::size_t>(x); };
  for (int y = 0; y <= H; ++y) {
    for (int x = 0; x < W; ++x) {
      const bool up = blocked(x, y), down = blocked(x, y - 1);
      if (up && !down) out[vid(x, y)] |= E;
      if (down && !up) out[vid(x + 1, y)] |= Wd;
    }
  }
  for (int x = 0; x <= W; ++x) {
    for (int y = 0; y < H; ++y) {
      const bool left = blocked(x - 1, y), right = blocked(x, y);
      if (left && !right) out[vid(x, y)] |= N;
      if (right && !left) out[vid(x, y + 1)] |= S;
    }
  }
  auto step = [](std::uint8_t dir, int& x, int& y) {
    if (dir == E)
      ++x;
    else if (dir == N)
      ++y;
    else if (dir == Wd)
      --x;
    else
      --y;
  };
  // Preference at a vertex with two ways out: turn left first, so the ring
  // keeps hugging the same blocked cell and rings only touch at pinches.
  auto left_of = [](std::uint8_t d) -> std::uint8_t { return d == E ? N : d == N ? Wd : d == Wd ? S : E; };
  auto right_of = [](std::uint8_t d) -> std::uint8_t { return d == E ? S : d == S ? Wd : d == Wd ? N : E; };

  // Each incoming edge continues with the left-most outgoing edge of its
  // vertex (left turn, else straight, else right): a fixed pairing, so every
  // edge lies on exactly one ring, and at a pinch each ring turns around its
  // own cell (the rings touch there without crossing).
  std::vector<std::uint8_t> visited(VW * VH, 0);
  std::vector<std::vector<IPoint>> rings;
  for (int y0 = 0; y0 <= H; ++y0) {
    for (int x0 = 0; x0 <= W; ++x0) {
      for (std::uint8_t d0 : {E, N, Wd, S}) {
        if (!(out[vid(x0, y0)] & d0) || (visited[vid(x0, y0)] & d0)) continue;
        std::vector<IPoint> ring;
        int x = x0, y = y0;
        std::uint8_t dir = d0, prev = 0;
        while (true) {
          if (dir != prev) ring.push_back({origin.x + unit * x, origin.y + unit * y});
          visited[vid(x, y)] |= dir;
          step(dir, x, y);
          prev = dir;
          const std::uint8_t o = out[vid(x, y)];
          const std::uint8_t l = left_of(prev), r = right_of(prev);
          const std::uint8_t next = (o & l) ? l : (o & prev) ? prev : r;
          if (x == x0 && y == y0 && next == d0) {
            if (next == prev) ring.erase(ring.begin());  // the start was not a corner
            break;
          }
          dir = next;
        }
        if (ring.size() >= 3) rings.push_back(std::move(ring));
      }
    }
  }
  return rings;
}

}  // namespace detail

std::vector<Ring> trace_grid_boundary(const GridMap& grid) {
  std::vector<Ring> out;
  const detail::i64 unit = 1;
  for (const auto& r : detail::trace_grid_rings(grid, true, unit, {0, 0})) {
    Ring ring;
    ring.reserve(r.size());
    for (const auto& p : r) {
      ring.push_back({grid.origin.x + grid.cell_size * static_cast<double>(p.x),
                      grid.origin.y + grid.cell_size * static_cast<double>(p.y)});
    }
    out.push_back(std::move(ring));
  }
  return out;
}

}  // namespace navcore
