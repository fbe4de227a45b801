// navcore/delaunay.h: Delaunay triangulation, Voronoi diagram, Gabriel and
// relative neighbourhood graphs of a point set, and the constrained Delaunay
// triangulation of a polygonal domain.
//
// Exactness: every decision (orientation, in-circle, diametral circle, lune,
// point location) is an exact sign computed on the caller's doubles as given,
// by adaptive-precision expansion arithmetic (Shewchuk 1997), without
// snapping: two distinct doubles are two distinct points. Only the Voronoi
// vertex coordinates (circumcentres) and box-clipping points are rounded
// constructions; the Voronoi topology comes from the triangulation.
//
// The proximity graphs nest, RNG(P) ⊆ GG(P) ⊆ DT(P) (see docs/delaunay.md for
// the definitions, the degenerate cases and the benchmark table):
//   * DT: any Delaunay triangulation; with cocircular points the choice among
//     the valid ones is deterministic (fixed insertion order and seed);
//   * GG: ab such that no other point lies in the CLOSED disk with diameter ab,
//     so GG is a subgraph of every Delaunay triangulation;
//   * RNG: ab such that no other point r has max(|ra|, |rb|) < |ab| (the open
//     lune), so RNG ⊆ GG.
//
// Thread safety: all functions are pure (no shared state); distinct calls may
// run concurrently. Outputs are plain values the caller owns.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "navcore/status.h"
#include "navcore/types.h"

namespace navcore {

/// An undirected edge between two input points: (i, j) with i < j.
using PointIndexPair = std::pair<std::uint32_t, std::uint32_t>;

/// "No such element" in the index arrays below.
inline constexpr std::uint32_t kNoIndex = 0xffffffffu;

/// A triangulation of a point set in flat arrays.
///
/// Half-edge h (0 <= h < 3 * triangle_count()) belongs to triangle h / 3 and
/// runs from vertex `triangles[h]` to `triangles[next_half_edge(h)]`; the
/// triangle lies on its left (triangles are counter-clockwise). `twins[h]` is
/// the opposite half-edge of the neighbouring triangle, kNoIndex on the
/// boundary of the triangulated region (the convex hull).
///
/// When `triangles` is empty (fewer than 3 points, or all points collinear)
/// the Delaunay "triangulation" is the path through the points in their
/// order along the line, and `hull` lists them in that order.
struct Triangulation {
  std::vector<Vec2> points;              ///< the input points, copied
  std::vector<std::uint32_t> triangles;  ///< 3 vertex indices per triangle, counter-clockwise
  std::vector<std::uint32_t> twins;      ///< per half-edge, see above
  /// Convex hull vertices, counter-clockwise, points lying on hull edges
  /// included; or the collinear path described above.
  std::vector<std::uint32_t> hull;
  /// Constrained triangulations only (else empty): per half-edge, 1 when the
  /// edge is a constraint segment or a ring edge.
  std::vector<std::uint8_t> constrained;
  /// Constrained triangulations only (else empty): per triangle, 1 when it
  /// lies inside the rings by the even-odd rule.
  std::vector<std::uint8_t> inside;

  std::uint32_t triangle_count() const { return static_cast<std::uint32_t>(triangles.size() / 3); }
};

/// The half-edge after h in its triangle (counter-clockwise).
inline std::uint32_t next_half_edge(std::uint32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
/// The half-edge before h in its triangle.
inline std::uint32_t prev_half_edge(std::uint32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }

/// The Delaunay triangulation of `points`: randomized incremental insertion
/// in a biased randomized order (BRIO rounds, each sorted along a Hilbert
/// curve), point location by a visibility walk from the previous insertion,
/// Lawson flips. O(n log n) expected time, O(n) memory (64 bytes per
/// point). Deterministic: the same input gives the same output.
/// Errors (invalid_input, `*out` unchanged): a non-finite coordinate or one
/// with |value| > kMaxCoordinate (names the point), two equal points (names
/// both indices), more than 2^31 points, null `out`.
Status delaunay_triangulation(std::span<const Vec2> points, Triangulation* out);

/// All edges of a triangulation (or its collinear path): (i, j), i < j,
/// sorted, each once.
std::vector<PointIndexPair> triangulation_edges(const Triangulation& tri);

/// Edges of the Delaunay triangulation, in the CONTRACT.md §6 form (i < j,
/// sorted, unique). Errors as for delaunay_triangulation.
Status delaunay_edges(std::span<const Vec2> points, std::vector<PointIndexPair>* edges);

/// Edges of the Gabriel graph (§6 form). O(n log n): a Delaunay edge is
/// Gabriel iff neither apex of its (one or two) triangles lies in the closed
/// diametral disk (proof in delaunay.cpp). Errors as for delaunay_triangulation.
Status gabriel_edges(std::span<const Vec2> points, std::vector<PointIndexPair>* edges);

/// Edges of the relative neighbourhood graph (§6 form), filtered from the
/// Gabriel edges by an exact lune test over a bounded Delaunay search (see
/// delaunay.cpp for why the search finds every point of the lune).
Status rng_edges(std::span<const Vec2> points, std::vector<PointIndexPair>* edges);

/// Gabriel and RNG edges of an existing Delaunay triangulation (as returned
/// by delaunay_triangulation; not for constrained triangulations).
std::vector<PointIndexPair> gabriel_edges(const Triangulation& dt);
std::vector<PointIndexPair> rng_edges(const Triangulation& dt);

// ---------------------------------------------------------------------------
// Voronoi diagram

/// An axis-aligned box, min <= max per axis.
struct AxisBox {
  Vec2 min;
  Vec2 max;
};

struct VoronoiOptions {
  /// The clipping box. It must contain every site strictly inside. Unset:
  /// the sites' bounding box grown on each side by `margin` times its larger
  /// extent (by 1 unit when all sites coincide on one point).
  std::optional<AxisBox> box;
  double margin = 0.25;  ///< [Limit: > 0] used when `box` is unset
};

/// The Voronoi diagram of the sites clipped to a box, as a doubly connected
/// edge list. Faces 0 .. n-1 are the cells of sites 0 .. n-1 (cell i is the
/// part of the box closer to site i than to any other site); face n is the
/// outer face (everything outside the box). Every cell is a convex polygon
/// traversed counter-clockwise by its half-edges, the outer face clockwise
/// along the box. Cocircular sites give one vertex of degree > 3 (no
/// zero-length edges). With n >= 1 sites the DCEL is connected and Euler's
/// formula V - E + F = 2 holds with F = n + 1 (the cells plus the outer face),
/// E counting undirected edges (half_edges.size() / 2).
struct VoronoiDiagram {
  struct HalfEdge {
    std::uint32_t origin = kNoIndex;  ///< vertex index
    std::uint32_t twin = kNoIndex;
    std::uint32_t next = kNoIndex;  ///< next half-edge around the same face
    std::uint32_t prev = kNoIndex;
    std::uint32_t face = kNoIndex;  ///< site index, or outer_face
    bool on_box = false;            ///< part of the box boundary (else part of a bisector)
  };
  std::vector<Vec2> vertices;
  std::vector<HalfEdge> half_edges;
  std::vector<std::uint32_t> face_half_edge;  ///< per face (n + 1 of them): one of its half-edges
  std::uint32_t outer_face = 0;               ///< == number of sites
  AxisBox box;                                ///< the box actually used
};

/// Builds the clipped Voronoi diagram (dual of delaunay_triangulation).
/// O(n log n) expected. Errors (invalid_input): those of
/// delaunay_triangulation, a box that is not finite, inverted, or does not
/// contain every site strictly inside, a margin <= 0.
Status voronoi_diagram(std::span<const Vec2> sites, const VoronoiOptions& options, VoronoiDiagram* out);

// ---------------------------------------------------------------------------
// Constrained Delaunay triangulation and point location

/// Constrained Delaunay triangulation of a planar straight-line graph: the
/// points, the constraint `segments` (index pairs) and the edges of the
/// `rings` (closed cycles of point indices, the closing vertex not repeated)
/// all become edges; every other edge is constrained-Delaunay (its two
/// triangles' circumcircles hold no vertex visible from inside them). The
/// triangulated region is the convex hull; `inside` marks the triangles
/// inside the rings by the even-odd rule (all 0 without rings). Constraints
/// are inserted into the Delaunay triangulation by edge flips (Sloan 1993),
/// then Lawson flips restore the constrained-Delaunay property.
/// Errors (invalid_input, `*out` unchanged): those of delaunay_triangulation,
/// an index out of range or a segment with equal endpoints (names it), a ring
/// with fewer than 3 vertices, two constraints that cross or overlap, or a
/// point lying in the interior of a constraint (names both).
Status constrained_delaunay(std::span<const Vec2> points, std::span<const PointIndexPair> segments,
                            std::span<const std::vector<std::uint32_t>> rings, Triangulation* out);

/// The same for rings given by coordinates (e.g. free-space boundaries):
/// ring vertices equal in value are merged into one point; out->points holds
/// the merged points in order of first appearance (ring by ring).
Status constrained_delaunay(std::span<const Ring> rings, Triangulation* out);

/// Where a point lies in a triangulation.
struct TriangleLocation {
  enum class Kind : std::uint8_t {
    outside,   ///< outside the triangulated region (the convex hull), or no triangles
    inside,    ///< strictly inside `triangle`
    on_edge,   ///< in the relative interior of half-edge `edge` (of `triangle`)
    on_vertex  ///< equal to point `vertex` (a corner of `triangle`)
  };
  Kind kind = Kind::outside;
  std::uint32_t triangle = kNoIndex;
  std::uint32_t edge = kNoIndex;
  std::uint32_t vertex = kNoIndex;
};

/// Locates p by a remembering stochastic walk (Devillers, Pion & Teillaud
/// 2002) from `hint` (a triangle index; out of range means triangle 0):
/// terminates in any triangulation, Delaunay or not, expected O(sqrt n) steps
/// from an arbitrary start on uniform points, O(1) from a nearby hint. Exact.
TriangleLocation locate_point(const Triangulation& tri, Vec2 p, std::uint32_t hint = 0);

}  // namespace navcore
