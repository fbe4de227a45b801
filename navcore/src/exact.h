// exact.h (internal): the fixed-point plane on which every predicate is exact.
//
// Coordinates are snapped to multiples of 1/kFixedPointScale (2^-31) and held
// as int64. With |coordinate| <= 1e9 a snapped value is below 2^61, so a
// difference of two fits in int64 (< 2^62) and a product of two differences
// in int128 (< 2^124): orientation, dot products and comparisons of squared
// lengths are computed without rounding. No epsilon decides anything.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "navcore/types.h"
#include "navcore/world.h"

namespace navcore::detail {

using i64 = std::int64_t;
// __int128 is a GCC/Clang extension (both compilers we support); __extension__ keeps -Wpedantic quiet.
__extension__ using i128 = __int128;

struct IPoint {
  i64 x = 0;
  i64 y = 0;
  friend bool operator==(const IPoint&, const IPoint&) = default;
  friend bool operator<(const IPoint& a, const IPoint& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }
};

/// Snaps a world coordinate (finite, |v| <= kMaxCoordinate + margin) to the fixed-point grid.
inline i64 to_fixed(double v) { return static_cast<i64>(std::llround(v * kFixedPointScale)); }
inline IPoint to_fixed(Vec2 p) { return {to_fixed(p.x), to_fixed(p.y)}; }
inline double to_world(i64 v) { return static_cast<double>(v) / kFixedPointScale; }
inline Vec2 to_world(IPoint p) { return {to_world(p.x), to_world(p.y)}; }

// Branch-free: -1 from the high word's sign bit, else whether any bit is set.
inline int sign(i128 v) {
  const auto high = static_cast<i64>(v >> 64);
  return static_cast<int>(high >> 63) | static_cast<int>(v != 0);
}

/// Cross product of the vectors a and b (exact).
inline i128 cross(i64 ax, i64 ay, i64 bx, i64 by) {
  return static_cast<i128>(ax) * by - static_cast<i128>(ay) * bx;
}

/// Sign of the turn a -> b -> c: +1 counter-clockwise (c left of a->b), -1 clockwise, 0 collinear.
inline int orient(IPoint a, IPoint b, IPoint c) {
  return sign(cross(b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y));
}

/// Sign of the cross product of the directions u and v (as vectors).
inline int cross_sign(IPoint u, IPoint v) { return sign(cross(u.x, u.y, v.x, v.y)); }

inline i128 dot(i64 ax, i64 ay, i64 bx, i64 by) {
  return static_cast<i128>(ax) * bx + static_cast<i128>(ay) * by;
}

inline IPoint sub(IPoint a, IPoint b) { return {a.x - b.x, a.y - b.y}; }

/// u and v point the same way (parallel, not opposite; exact).
inline bool same_direction(IPoint u, IPoint v) {
  return cross_sign(u, v) == 0 && dot(u.x, u.y, v.x, v.y) > 0;
}

/// Exact: the closed counter-clockwise triangle abc meets the closed box
/// [lo, hi] (no separating axis among the box's and the triangle's edge normals).
inline bool triangle_meets_box(IPoint a, IPoint b, IPoint c, IPoint lo, IPoint hi) {
  if (std::max({a.x, b.x, c.x}) < lo.x || std::min({a.x, b.x, c.x}) > hi.x ||
      std::max({a.y, b.y, c.y}) < lo.y || std::min({a.y, b.y, c.y}) > hi.y)
    return false;
  const IPoint corners[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  const IPoint t[3] = {a, b, c};
  for (int e = 0; e < 3; ++e) {
    bool all_outside = true;
    for (const IPoint& q : corners) all_outside = all_outside && orient(t[e], t[(e + 1) % 3], q) < 0;
    if (all_outside) return false;
  }
  return true;
}

/// splitmix64's finaliser: a good 64-bit mix, for content hashes.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
/// One step of an FNV-1a style hash over 64-bit words, each mixed first.
inline std::uint64_t hash_step(std::uint64_t h, std::int64_t word) {
  return (h ^ mix64(static_cast<std::uint64_t>(word))) * 1099511628211ull;
}

/// Both coordinates below 2^53 in magnitude: the integer is exact as a
/// double, and so is its world value (a division by 2^31), which is what the
/// triangulation's floating-point-filtered exact predicates need.
inline bool exact_as_double(IPoint q) {
  constexpr double kLimit = 9007199254740992.0;  // 2^53
  return std::abs(static_cast<double>(q.x)) < kLimit && std::abs(static_cast<double>(q.y)) < kLimit;
}

/// Squared length of b - a. Differences are below 2^62, so each square is below 2^124
/// and their sum below 2^125: exact in int128.
inline i128 dist2(IPoint a, IPoint b) {
  const i64 dx = b.x - a.x, dy = b.y - a.y;
  return static_cast<i128>(dx) * dx + static_cast<i128>(dy) * dy;
}

/// Euclidean distance in world units (rounded once per coordinate and once by sqrt).
inline double world_distance(IPoint a, IPoint b) {
  // Differences below 2^62 square to below 2^124: far inside double range, so
  // plain sqrt (much faster than hypot) loses nothing.
  const double dx = static_cast<double>(b.x - a.x), dy = static_cast<double>(b.y - a.y);
  return std::sqrt(dx * dx + dy * dy) / kFixedPointScale;
}

/// True when c lies strictly between a and b on the segment ab (assumes orient(a,b,c) == 0).
inline bool strictly_between(IPoint a, IPoint b, IPoint c) {
  return dot(c.x - a.x, c.y - a.y, b.x - a.x, b.y - a.y) > 0 &&
         dot(c.x - b.x, c.y - b.y, a.x - b.x, a.y - b.y) > 0;
}

/// True when c lies on the closed segment ab (exact).
inline bool on_segment(IPoint a, IPoint b, IPoint c) {
  if (orient(a, b, c) != 0) return false;
  return dot(c.x - a.x, c.y - a.y, b.x - a.x, b.y - a.y) >= 0 &&
         dot(c.x - b.x, c.y - b.y, a.x - b.x, a.y - b.y) >= 0;
}

/// True when the open segments ab and cd cross at a single interior point of both
/// (a proper, transversal crossing).
inline bool proper_crossing(IPoint a, IPoint b, IPoint c, IPoint d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d);
  if (o1 == 0 || o2 == 0 || o1 == o2) return false;
  const int o3 = orient(c, d, a), o4 = orient(c, d, b);
  return o3 != 0 && o4 != 0 && o3 != o4;
}

/// True when the closed segments ab and cd share at least one point.
inline bool segments_intersect(IPoint a, IPoint b, IPoint c, IPoint d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return on_segment(a, b, c) || on_segment(a, b, d) || on_segment(c, d, a) || on_segment(c, d, b);
}

/// Half of the plane a direction belongs to, for exact angular sorting:
/// 0 for angles in [0, pi), 1 for [pi, 2 pi).
inline int half_of(IPoint d) { return (d.y < 0 || (d.y == 0 && d.x < 0)) ? 1 : 0; }

/// Exact counter-clockwise angular order of non-zero directions, starting at
/// the positive x axis: true when u comes strictly before v.
inline bool angle_less(IPoint u, IPoint v) {
  const int hu = half_of(u), hv = half_of(v);
  if (hu != hv) return hu < hv;
  return cross_sign(u, v) > 0;
}

}  // namespace navcore::detail
