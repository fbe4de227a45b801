// grid_path_check.h: an independent, exact check of a path against a grid,
// written from CONTRACT.md §3 without any of navcore's geometry: cells are
// closed unit squares, a path may run along cell sides and through lattice
// points, but never through a blocked cell's interior, never along a side with
// blocked cells on both sides, and never through (or bending at) a lattice
// point with blocked cells on both sides of the path there.
// Works for paths whose vertices are lattice points (the --lattice scenarios).
#pragma once

#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "navcore/grid.h"
#include "navcore/types.h"

namespace navcore::test {

struct LatticePoint {
  std::int64_t x, y;
};

// Which side of the directed line through p with direction d the centre of
// cell (cx, cy) lies on: +1 left, -1 right, 0 on the line. Centres are at
// half-integers, so compare doubled coordinates.
inline int centre_side(LatticePoint p, LatticePoint d, std::int64_t cx, std::int64_t cy) {
  const std::int64_t qx = 2 * cx + 1 - 2 * p.x, qy = 2 * cy + 1 - 2 * p.y;
  const std::int64_t c = d.x * qy - d.y * qx;
  return (c > 0) - (c < 0);
}

// The four cells around lattice point p.
inline void cells_around(LatticePoint p, std::int64_t out[4][2]) {
  const std::int64_t xs[4] = {p.x - 1, p.x, p.x - 1, p.x}, ys[4] = {p.y - 1, p.y - 1, p.y, p.y};
  for (int k = 0; k < 4; ++k) {
    out[k][0] = xs[k];
    out[k][1] = ys[k];
  }
}

/// Empty string when the path is valid; otherwise what is wrong.
inline std::string check_lattice_path(const GridMap& grid, const std::vector<Vec2>& path) {
  std::vector<LatticePoint> pts;
  for (const Vec2& v : path) {
    if (v.x != std::floor(v.x) || v.y != std::floor(v.y)) return "vertex not on the lattice";
    pts.push_back({static_cast<std::int64_t>(v.x), static_cast<std::int64_t>(v.y)});
  }
  auto blocked = [&](std::int64_t x, std::int64_t y) {
    return grid.is_blocked(static_cast<int>(x), static_cast<int>(y));
  };
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const LatticePoint a = pts[i], b = pts[i + 1];
    const LatticePoint d{b.x - a.x, b.y - a.y};
    const std::int64_t steps = std::gcd(std::llabs(d.x), std::llabs(d.y));
    if (steps == 0) continue;
    const LatticePoint unit{d.x / steps, d.y / steps};
    // Between consecutive lattice points on the segment, the open piece
    // crosses cells: parametrise by u in (0, 1) along one primitive step and
    // take the breakpoints where x or y is an integer.
    for (std::int64_t k = 0; k < steps; ++k) {
      const LatticePoint p{a.x + unit.x * k, a.y + unit.y * k};
      const std::int64_t ax = std::llabs(unit.x), ay = std::llabs(unit.y);
      // Breakpoints at u = i/ax and j/ay; denominators ax*ay; midpoints have denominator 2*ax*ay.
      const std::int64_t D = std::max<std::int64_t>(1, ax) * std::max<std::int64_t>(1, ay);
      std::vector<std::int64_t> bps{0, D};
      for (std::int64_t t = 1; t < ax; ++t) bps.push_back(t * D / ax);
      for (std::int64_t t = 1; t < ay; ++t) bps.push_back(t * D / ay);
      std::sort(bps.begin(), bps.end());
      bps.erase(std::unique(bps.begin(), bps.end()), bps.end());
      for (std::size_t m = 0; m + 1 < bps.size(); ++m) {
        const std::int64_t num = bps[m] + bps[m + 1];  // midpoint u = num / (2D)
        // x = p.x + unit.x * num / (2D): as a fraction over 2D.
        const std::int64_t X = 2 * D * p.x + unit.x * num, Y = 2 * D * p.y + unit.y * num;
        const std::int64_t den = 2 * D;
        auto floor_div = [](std::int64_t n, std::int64_t q) { return n >= 0 ? n / q : -((-n + q - 1) / q); };
        const bool on_x = X % den == 0, on_y = Y % den == 0;
        const std::int64_t cx = floor_div(X, den), cy = floor_div(Y, den);
        if (on_x && on_y) return "midpoint on a lattice point";  // cannot happen for a primitive step
        if (on_x) {
          if (blocked(cx - 1, cy) && blocked(cx, cy)) return "runs between two blocked cells";
        } else if (on_y) {
          if (blocked(cx, cy - 1) && blocked(cx, cy)) return "runs between two blocked cells";
        } else if (blocked(cx, cy)) {
          return "crosses a blocked cell's interior";
        }
      }
      // The lattice point after this step, if still inside the segment: blocked
      // cells must all lie on one side of the line.
      if (k + 1 < steps) {
        const LatticePoint q{p.x + unit.x, p.y + unit.y};
        std::int64_t cells[4][2];
        cells_around(q, cells);
        bool left = false, right = false;
        for (auto& c : cells) {
          if (!blocked(c[0], c[1])) continue;
          const int s = centre_side(q, d, c[0], c[1]);
          if (s >= 0) left = true;
          if (s <= 0) right = true;
        }
        if (left && right) return "passes a lattice point with blocked cells on both sides";
      }
    }
  }
  // Bends: the blocked cells around a bend must all be on one side of it.
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const LatticePoint p = pts[i];
    const LatticePoint in{pts[i - 1].x - p.x, pts[i - 1].y - p.y},
        out{pts[i + 1].x - p.x, pts[i + 1].y - p.y};
    std::int64_t cells[4][2];
    cells_around(p, cells);
    // Side A: counter-clockwise from out to in. A centre c is in A iff it is
    // strictly inside that angular sector.
    auto cross = [](LatticePoint u, std::int64_t vx, std::int64_t vy) { return u.x * vy - u.y * vx; };
    const std::int64_t turn = out.x * in.y - out.y * in.x;  // > 0: sector A under 180 degrees
    bool in_a = false, in_b = false;
    for (auto& c : cells) {
      if (!blocked(c[0], c[1])) continue;
      const std::int64_t qx = 2 * c[0] + 1 - 2 * p.x, qy = 2 * c[1] + 1 - 2 * p.y;
      const std::int64_t c1 = cross(out, qx, qy), c2 = cross(in, qx, qy);
      bool a;
      if (turn > 0)
        a = c1 > 0 && c2 < 0;
      else if (turn < 0)
        a = !(c1 <= 0 && c2 >= 0);
      else
        a = c1 > 0;  // straight or reversing: A is the left half-plane of out
      const bool on_ray = (c1 == 0 && out.x * qx + out.y * qy > 0) || (c2 == 0 && in.x * qx + in.y * qy > 0);
      if (on_ray) return "a bend ray runs through a blocked cell";
      if (a)
        in_a = true;
      else
        in_b = true;
    }
    if (in_a && in_b) return "bends at a lattice point with blocked cells on both sides";
  }
  return "";
}

}  // namespace navcore::test
