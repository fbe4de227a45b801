// navcore/cone_spanner.h: Θ- and Yao-graphs of a bare point set (no obstacles).
//
// Cone convention (CONTRACT.md §6, the one of CGAL's Cone_spanners_2): around
// an apex p, cone i (0 <= i < M) holds the points q whose direction q - p has
// an angle in [2πi/M, 2π(i+1)/M), counter-clockwise from the positive x axis;
// a direction exactly on a boundary belongs to the cone whose clockwise
// boundary it is. In each non-empty cone of each point:
//   * Θ_M keeps the point with the smallest projection onto the cone's
//     bisector; among equal projections the one farther counter-clockwise
//     (the smaller projection onto the bisector turned 90° clockwise), which is
//     CGAL's tie-break (Less_by_direction_2 with the direction cw90(bisector)).
//   * Yao_M keeps the Euclidean nearest point; among equal distances the first
//     in CGAL's order of the clockwise boundary (smaller cross(u, q), then
//     smaller dot(u, q), u the boundary ray), which is the element
//     std::min_element returns in CGAL's Construct_yao_graph_2.
// Exact ties need a cone boundary or bisector at a multiple of 45°; with any
// other direction two distinct points never tie.
//
// Exactness: coordinates are snapped to the library's fixed-point grid (steps
// of 2^-31) and every decision is an exact sign on that grid; directions at
// multiples of 45° by integer arithmetic, the others by a certified filter with
// a 256-bit fallback (docs/cone-spanners.md states the guarantee).
//
// Construction: one sweep per cone (Narasimhan & Smid, Geometric Spanner
// Networks, ch. 4), O(n·M·log n) time and O(n) memory per cone besides the
// output. Yao adds, per point and cone, a k-d tree search bounded by the Θ
// neighbour's distance (exact, output-sensitive; near O(log n) per search on
// spread-out inputs, see docs/cone-spanners.md).
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "navcore/status.h"
#include "navcore/types.h"
#include "navcore/world.h"

namespace navcore {

/// "No neighbour in this cone" in cone_neighbors() output.
inline constexpr std::uint32_t kNoConeNeighbor = 0xffffffffu;

/// The largest number of cones accepted.
inline constexpr int kMaxCones = 4096;

/// Per point and cone, the chosen neighbour: `(*out)[p * cones + i]` is the
/// index of p's Θ- or Yao-neighbour in cone i, or kNoConeNeighbor for an
/// empty cone. `kind` is GraphKind::theta or GraphKind::yao.
/// Errors (invalid_input, `*out` unchanged): cones outside [2, kMaxCones], a
/// non-finite coordinate or one with |value| > kMaxCoordinate (the message
/// names the point's index), two points equal after snapping (names both),
/// more than 2^32 - 2 points, a visibility kind or a null `out`.
Status cone_neighbors(std::span<const Vec2> points, int cones, GraphKind kind,
                      std::vector<std::uint32_t>* out);

/// The undirected Θ_M graph: edges (i, j) with i < j, sorted, each once
/// (CONTRACT.md §6). Errors as for cone_neighbors; `*edges` unchanged on error.
Status theta_graph_edges(std::span<const Vec2> points, int cones,
                         std::vector<std::pair<std::uint32_t, std::uint32_t>>* edges);

/// The undirected Yao_M graph, same output form as theta_graph_edges.
Status yao_graph_edges(std::span<const Vec2> points, int cones,
                       std::vector<std::pair<std::uint32_t, std::uint32_t>>* edges);

/// The cone of `q` around `apex` by the convention above (both snapped to the
/// fixed-point grid first), in [0, cones); -1 when they snap to the same point
/// or cones is outside [2, kMaxCones] or a coordinate is not finite or exceeds kMaxCoordinate.
int cone_of(Vec2 apex, Vec2 q, int cones);

/// The classical stretch bound of Θ_m and Yao_m, 1 / (1 - 2 sin(π/m)), valid for
/// m >= 7 (cone angle θ = 2π/m below π/3): every pair of points is joined by a
/// path at most this many times their distance. For m <= 6 the formula gives no
/// bound (2 sin(π/m) >= 1) and +infinity is returned; other results cover some
/// of those graphs (Θ_6 is a 2-spanner, Bonichon et al. 2010), while Yao_2, Yao_3
/// and Θ_2 are not spanners at all.
double spanner_stretch_bound(int cones);

}  // namespace navcore
