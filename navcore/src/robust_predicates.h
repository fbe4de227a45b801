// robust_predicates.h (internal): exact geometric predicates on raw doubles.
//
// The fixed-point kernel (exact.h) snaps coordinates first; the point-set
// graphs (Delaunay, Voronoi, Gabriel, RNG) instead decide on the caller's
// doubles as given, so two distinct doubles are always two distinct points.
// Every function here returns the EXACT sign of a polynomial in its inputs,
// for any finite double inputs, using the adaptive-precision floating-point
// expansion arithmetic of
//
//   J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast
//   Robust Geometric Predicates", Discrete & Computational Geometry 18 (1997).
//
// Each predicate runs (1) a static filter: the determinant in plain doubles
// with an a-priori error bound, which settles almost every call; (2) when the
// filter fails, the determinant of the rounded differences as an exact
// expansion with a second bound, which is exact on its own when the
// coordinate differences were computed without rounding (integer grids);
// (3) the fully exact expansion computed from the coordinates' exact
// differences. The error analysis behind (1)-(3) assumes no overflow and no
// underflow; inputs outside a safe exponent range (|x| below 2^-200 or above
// 2^200, zero excepted) go to an arbitrary-precision integer evaluation
// instead, so the result is exact for every finite input.
//
// Non-finite inputs are a precondition violation: the result is 0.
#pragma once

#include "navcore/types.h"

namespace navcore::detail {

/// Sign of the orientation determinant | ax-cx ay-cy ; bx-cx by-cy |:
/// +1 when a, b, c turn counter-clockwise (c left of a->b), -1 clockwise,
/// 0 when collinear. Exact.
int orient2d(Vec2 a, Vec2 b, Vec2 c);

/// Sign of the in-circle determinant: +1 when d lies strictly inside the
/// circle through a, b, c given counter-clockwise (orient2d(a, b, c) > 0),
/// -1 strictly outside, 0 on it. For clockwise a, b, c the sign flips.
/// Exact.
int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Sign of (a - c) . (b - c): negative exactly when c lies strictly inside
/// the circle with diameter ab (the angle a c b is obtuse), zero when c is on
/// that circle, positive outside (Thales). Exact.
int diametral_sign(Vec2 a, Vec2 b, Vec2 c);

/// Sign of |a - b|^2 - |c - d|^2: compares two distances exactly.
int compare_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// The individual evaluation paths, exposed so that tests can check each one
/// against an independent exact reference on the same inputs (the public
/// predicates above choose among them).
namespace predicate_paths {
/// Stage 3 alone: the fully exact expansion (inputs in the safe range).
int orient2d_expansion(Vec2 a, Vec2 b, Vec2 c);
int incircle_expansion(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
int diametral_expansion(Vec2 a, Vec2 b, Vec2 c);
int compare_distance_expansion(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
/// The arbitrary-precision integer evaluation (any finite inputs).
int orient2d_bigint(Vec2 a, Vec2 b, Vec2 c);
int incircle_bigint(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
int diametral_bigint(Vec2 a, Vec2 b, Vec2 c);
int compare_distance_bigint(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
}  // namespace predicate_paths

}  // namespace navcore::detail
