// cone_exact.h (internal): exact cone geometry for Θ- and Yao-graphs.
//
// Shared by the bare point-set builders (cone_spanner.cpp) and the constrained
// roadmaps, so both use one convention (CONTRACT.md §6, the one of CGAL's
// Cone_spanners_2):
//   cone i of an apex p holds the points q whose direction d = q - p has an angle
//   in [2πi/M, 2π(i+1)/M), counter-clockwise from +x; a direction exactly on a
//   boundary ray belongs to the cone whose clockwise boundary it is.
//
// Every direction used here has an angle that is a rational multiple of π,
// written π·k/(2M) with an integer k in [0, 4M): cone boundaries (k = 4i), their
// normals (k = 4i + M), bisectors (k = 4i + 2) and the bisectors' clockwise
// normals (k = 4i + 2 - M). The one predicate is the sign of the dot product
// of such a direction E with an integer vector d (fixed-point units):
//
//   * E at a multiple of 45°: E is (±1, 0), (0, ±1) or (±1, ±1) up to a positive
//     factor, and the sign is an exact int128 computation.
//   * Any other E has an irrational slope (tan of a rational multiple of π is
//     rational only at multiples of 45°, Niven), so the dot product with a
//     non-zero integer vector is never zero. The sign is decided by a double
//     filter with a certified error bound; when the filter is uncertain, by a
//     256-bit fixed-point evaluation against cos/sin constants computed to
//     within 2^-236 (see precise_sign_dot). That evaluation is certified unless
//     |E·d| < (|dx| + |dy|)·2^-236 <= 2^-172 for |d| < 2^64: an integer vector
//     closer to an irrational direction than Dirichlet's bound (about 1/|d|,
//     here 2^-63) by a factor of 2^109. None is known for any direction of this
//     family; if one occurred, the sign is reported as 0 ("on the line"), which
//     every caller resolves by a fixed secondary order, so results stay
//     deterministic and the fast and brute-force builders still agree.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // exact.h spells __int128 without __extension__
#include "exact.h"
#pragma GCC diagnostic pop

namespace navcore::detail {

__extension__ typedef unsigned __int128 u128;

/// A direction at angle π·k/(2M), with everything needed for exact signs.
struct ConeDirection {
  /// Multiple of 45°: the direction is (ex, ey) up to a positive factor, ex, ey in {-1, 0, 1}.
  bool exact = false;
  int ex = 0;
  int ey = 0;
  /// cos and sin rounded to double, within 2^-52 of the true values.
  double c = 0.0;
  double s = 0.0;
  /// |cos| and |sin| as 256-bit fractions (little-endian 64-bit limbs, value
  /// = sum limb[j]·2^(64j-256)), within 2^-236 of the true values, and their signs.
  std::uint64_t cmag[4] = {};
  std::uint64_t smag[4] = {};
  int csign = 0;
  int ssign = 0;
};

/// The direction at angle π·k/(2·cones) (k taken modulo 4·cones).
ConeDirection make_cone_direction(int cones, long k);

/// Slow path of sign_dot: 256-bit evaluation (see the header comment).
int precise_sign_dot(const ConeDirection& e, i64 dx, i64 dy);

/// Sign of dot(E, d) = dx·cos + dy·sin. Requires |dx|, |dy| < 2^63.
inline int sign_dot(const ConeDirection& e, i64 dx, i64 dy) {
  if (e.exact) return sign(static_cast<i128>(e.ex) * dx + static_cast<i128>(e.ey) * dy);
  // Filter: converting dx, dy, rounding c and s, the two products and the sum
  // each err by at most 2^-53 relative (2^-52 for c, s), so the computed value
  // is within 5·2^-53·(|dx| + |dy|) of the true one; 2^-50 leaves a margin
  // that also covers the rounding of the bound itself.
  const double fx = static_cast<double>(dx), fy = static_cast<double>(dy);
  const double v = fx * e.c + fy * e.s;
  const double bound = (std::fabs(fx) + std::fabs(fy)) * 0x1p-50;
  if (v > bound) return 1;
  if (v < -bound) return -1;
  return precise_sign_dot(e, dx, dy);
}

/// The M cones around an apex: boundary rays, their normals, bisectors.
/// Directions are indexed by k in [0, 4M) (angle π·k/(2M)).
class ConeFrame {
 public:
  /// Requires cones >= 2.
  explicit ConeFrame(int cones);

  int cones() const { return cones_; }
  /// The clockwise boundary ray of cone i (angle 2πi/M).
  const ConeDirection& boundary(int i) const { return dir_[idx(4L * i)]; }
  /// The boundary rotated 90° counter-clockwise: sign_dot with it is the sign of cross(boundary, d).
  const ConeDirection& boundary_normal(int i) const { return dir_[idx(4L * i + cones_)]; }
  /// The bisector of cone i (angle π(2i+1)/M): Θ's key is the projection onto it.
  const ConeDirection& bisector(int i) const { return dir_[idx(4L * i + 2)]; }
  /// The bisector rotated 90° clockwise: Θ's tie-break (CGAL's Less_by_direction_2).
  const ConeDirection& bisector_cw(int i) const { return dir_[idx(4L * i + 2 - cones_)]; }

  /// True when the non-zero direction d lies in cone i (boundary convention above).
  bool in_cone(int i, i64 dx, i64 dy) const;
  /// The cone of the direction d, or -1 for d = 0.
  int cone_of(i64 dx, i64 dy) const;

 private:
  std::size_t idx(long k) const {
    // The accessors ask within one period of [0, 4M) (cone indices in
    // [0, M)): a subtraction or an addition, not two divisions.
    const long period = 4L * cones_;
    if (k >= period) k -= period;
    if (k < 0) k += period;
    if (k >= 0 && k < period) return static_cast<std::size_t>(k);
    return static_cast<std::size_t>(((k % period) + period) % period);
  }
  int cones_;
  std::vector<ConeDirection> dir_;
};

/// Order "by a direction" of CGAL's Less_by_direction_2 (Cone_spanners_2), as
/// functionals: a < b when dot(E1, a - b) < 0, ties (only possible when E1 is a
/// multiple of 45°) by dot(E2, a - b) < 0, where E2 is E1 turned 90° clockwise.
/// Returns -1, 0 (a == b) or +1.
inline int compare_by(const ConeDirection& e1, const ConeDirection& e2, IPoint a, IPoint b) {
  const i64 dx = a.x - b.x, dy = a.y - b.y;
  const int s1 = sign_dot(e1, dx, dy);
  if (s1 != 0) return s1;
  return sign_dot(e2, dx, dy);
}

}  // namespace navcore::detail
