// navcore/types.h: value types shared by the whole API.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace navcore {

/// A point or vector in the plane, world units (whatever the game uses;
/// Box2D's are metres). navcore is 2D throughout: there is no "up" axis.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend bool operator==(const Vec2&, const Vec2&) = default;
  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
};

inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double length(Vec2 a) { return std::hypot(a.x, a.y); }
inline double distance(Vec2 a, Vec2 b) { return length(a - b); }

/// The largest coordinate magnitude the library accepts (the contract: |value| <= 1e9).
/// Internally every coordinate is snapped to a fixed-point grid of step
/// 1 / kFixedPointScale (about 4.7e-10 units), on which all predicates are exact.
inline constexpr double kMaxCoordinate = 1e9;

/// A closed polygon ring: vertices in order, either orientation, the closing
/// vertex not repeated.
using Ring = std::vector<Vec2>;

}  // namespace navcore
