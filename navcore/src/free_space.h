// free_space.h (internal): the free region of one agent radius as exact
// fixed-point geometry, with the local structure that visibility needs.
//
// The blocked region's boundary is a set of rings whose edges all have the
// blocked side on their LEFT. Vertices at the same point are merged into one
// *location*; around a location the blocked region is a set of closed
// *wedges* (one per ring corner there), with disjoint interiors.
//
// Two facts carry the whole visibility graph:
//  1. A straight piece of path may pass through a location only if every
//     wedge there lies in one closed half-plane of the piece's line
//     (CONTRACT.md §3: one side of the path must be free near every point;
//     two cells touching diagonally put blocked area on both sides, so the
//     pinch is closed).
//  2. A shortest path bends only at a location whose wedges fit together in a
//     sector of less than 180 degrees (their angular *hull*), wrapping around
//     that hull: a path bending anywhere else, or the other way round, can be
//     shortened by a small push into free space. Reflex corners (a wedge over
//     180 degrees, the free space's convex corners) and pinch points therefore
//     never appear as bends: only "convex" locations are roadmap nodes, and an
//     edge leaving a node must be tangent to its hull (fact 1 at its ends).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "exact.h"
#include "navcore/delaunay.h"  // kNoIndex

namespace navcore::detail {

class VisibilityMesh;

/// Removes repeated points, straight-through vertices and zero-width spikes
/// (a ring left with fewer than 3 vertices is cleared).
void simplify_ring(std::vector<IPoint>& ring);

/// Appends the convex hull of `points` to `out`: counter-clockwise from the
/// leftmost point (the lowest of those), strictly convex corners only (fewer than three
/// points when they are all in line). Sorts `points` (Andrew's monotone chain,
/// exact orientation tests).
void append_convex_hull(std::vector<IPoint>& points, std::vector<IPoint>& out);
/// A hash of a ring's vertex sequence.
std::uint64_t ring_hash(std::span<const IPoint> ring);

/// A blocked wedge at a location: directions from r1 counter-clockwise to r2
/// (both non-zero direction vectors, closed). Its angle lies in (0, 360).
struct Wedge {
  IPoint r1;
  IPoint r2;
};

enum class HullKind : std::uint8_t {
  none,    ///< the wedges do not fit in a closed half-plane: no path passes through
  flat,    ///< they fit in exactly a half-plane: only the bounding line passes
  convex,  ///< they fit in a sector < 180 degrees: a roadmap node
};

struct Location {
  IPoint p;
  HullKind hull = HullKind::none;
  IPoint hull_start;  ///< direction where the hull begins (counter-clockwise order)
  IPoint hull_end;    ///< direction where it ends
  std::uint32_t first_wedge = 0;
  std::uint32_t wedge_count = 0;
};

/// A closed axis-aligned box [lo, hi].
struct PointBox {
  IPoint lo, hi;
  bool within(IPoint box_lo, IPoint box_hi) const {
    return lo.x >= box_lo.x && lo.y >= box_lo.y && hi.x <= box_hi.x && hi.y <= box_hi.y;
  }
};

/// A boundary edge between two locations; the blocked side is on the left of a -> b.
struct BoundaryEdge {
  std::uint32_t a;
  std::uint32_t b;
};

/// Uniform grid over the boundary edges: a cell lists every edge that may meet
/// it. Cell membership is conservative (padded), so the candidate sets it
/// returns are supersets; the exact predicates decide.
class EdgeGrid {
 public:
  void build(std::span<const IPoint> points, std::span<const BoundaryEdge> edges);
  /// The grid of `edges` made from `old` (the grid of an earlier edge list)
  /// with its cell layout: old edge i is edge new_of_old[i] now (kNoIndex:
  /// gone), and `fresh` lists the edges that are new. False (nothing done)
  /// when a fresh edge leaves the old grid's extent.
  bool patch(const EdgeGrid& old, std::span<const Location> locations, std::span<const BoundaryEdge> edges,
             std::span<const std::uint32_t> new_of_old, std::span<const std::uint32_t> fresh);

  /// Calls f(edge_index) for every edge registered in a cell the segment ab may
  /// touch (an edge can be reported more than once). f returns false to stop;
  /// the function then returns false.
  template <class F>
  bool for_each_near_segment(IPoint a, IPoint b, F&& f) const;

  /// Calls f(edge_index) for every edge in the cells of p's row from p's column
  /// to the right end (duplicates possible).
  template <class F>
  void for_each_right_of(IPoint p, F&& f) const;

  /// Calls f(edge_index) for the edges in p's cell (and the padded neighbours).
  template <class F>
  void for_each_near_point(IPoint p, F&& f) const;

  std::size_t memory_bytes() const { return offsets_.capacity() * 4 + items_.capacity() * 4; }
  bool empty() const { return nx_ == 0; }

 private:
  template <class F>
  void for_cells_of_segment(double ax, double ay, double bx, double by, F&& f) const;
  int col_of(double x) const;
  int row_of(double y) const;

  i64 origin_x_ = 0, origin_y_ = 0;
  double cell_ = 1.0;
  double pad_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> offsets_;  // nx * ny + 1
  std::vector<std::uint32_t> items_;
};

/// Where a query point lies.
struct PointContext {
  enum class Kind : std::uint8_t { free, blocked, on_location, on_edge } kind = Kind::free;
  std::uint32_t index = 0;  ///< location or edge index
  IPoint p;
  /// A triangle of the free space's mesh that holds p (free or blocked), when
  /// classify found one: a later point location at p starts there and ends
  /// at once. kNoIndex: not known. Only a hint: any triangle is a correct start.
  std::uint32_t mesh_triangle = kNoIndex;
};

/// What a free space patched from a previous one changed (FreeSpace::build
/// with `previous`): valid only when it did patch.
struct SpaceChange {
  bool valid = false;
  std::vector<std::uint32_t> new_of_old;  ///< per old location, its index now (kNoIndex: gone)
  std::vector<std::uint32_t> old_of_new;  ///< per location now, its old index (kNoIndex: new)
  std::vector<std::uint32_t> changed;     ///< locations now that are new or whose incident edges may differ
  std::vector<std::uint32_t> removed;     ///< old locations that are gone
};

/// Where the rings given to FreeSpace::build_reusing come from, when their
/// maker numbers its outputs (PolygonUnion): this output's serial, the
/// serial of the one before, and per ring its position in that one when it
/// is the same ring there (kNoIndex: new).
struct RingOrigins {
  std::uint64_t serial = 0, previous_serial = 0;
  std::span<const std::uint32_t> previous_position;
};

class FreeSpace {
 public:
  /// Builds from rings whose edges have the blocked side on the left.
  /// `bounded`: the region outside every ring's reach is blocked (an outer
  /// boundary exists); otherwise the plane is open at infinity.
  void build(std::vector<std::vector<IPoint>> rings, bool bounded);
  /// The same result, made from `previous` (a free space built from other
  /// rings) when only a few rings differ: the rings both have are matched by
  /// content, and only the locations and edges near the rings that differ
  /// are computed again (free_space_patch.cpp); everything else is copied.
  /// Every array equals what build() gives, except the edge grid's cell
  /// layout (kept from `previous`). Falls back to build() when the change is
  /// not local. `previous` may be null.
  /// `change` (optional) says what changed when it patched (SpaceChange).
  void build(std::vector<std::vector<IPoint>> rings, bool bounded, const FreeSpace* previous,
             SpaceChange* change = nullptr);
  /// The same from rings the caller keeps: they are simplified in place and
  /// left to it (their storage can serve the next call), unless a build from
  /// scratch takes them over.
  /// With `origins`, a ring that `previous` was made from too (its maker
  /// says so, and `previous` came from the output before) is taken as the
  /// ring it was there, without being simplified or compared again.
  void build_reusing(std::vector<std::vector<IPoint>>& rings, bool bounded, const FreeSpace* previous,
                     SpaceChange* change = nullptr, const RingOrigins* origins = nullptr);

  bool bounded() const { return bounded_; }
  /// Whether the last build patched a previous space (else it built from scratch).
  bool patched() const { return patched_; }
  /// A number no other free space of this process has (0: none yet).
  std::uint64_t serial() const { return serial_; }
  /// After a patch: the serial of the space it was patched from (else 0),
  /// and what SpaceChange says of it: per location its old index (kNoIndex:
  /// new), the locations new or whose incident edges may differ, and the old
  /// locations that are gone.
  std::uint64_t patched_from() const { return patched_from_; }
  std::span<const std::uint32_t> patch_old_of_new() const { return patch_old_of_new_; }
  std::span<const std::uint32_t> patch_changed() const { return patch_changed_; }
  std::span<const std::uint32_t> patch_removed() const { return patch_removed_; }
  std::span<const Location> locations() const { return locations_; }
  std::span<const Wedge> wedges() const { return wedges_; }
  std::span<const BoundaryEdge> edges() const { return edges_; }
  std::span<const std::uint32_t> incident_edges(std::uint32_t loc) const {
    return {incident_.data() + incident_offsets_[loc], incident_.data() + incident_offsets_[loc + 1]};
  }
  /// The split rings (for drawing and tests), made from the edges: ring r's
  /// vertex i is where edge ring_edge_offsets_[r] + i starts.
  std::vector<std::vector<IPoint>> rings() const;
  std::size_t ring_count() const { return ring_edge_offsets_.empty() ? 0 : ring_edge_offsets_.size() - 1; }
  /// The bounding boxes of the boundary rings through location `loc`, the
  /// first out.size() of them into `out` (one per incident edge, repeats
  /// kept); returns how many incident edges there are (path smoothing's
  /// test of which shortcuts can pass an island).
  std::size_t ring_boxes_at(std::uint32_t loc, std::span<PointBox> out) const;
  /// The ring boundary edge e belongs to (edges are laid out ring by ring).
  std::uint32_t ring_of_edge(std::uint32_t e) const {
    return static_cast<std::uint32_t>(
               std::upper_bound(ring_edge_offsets_.begin(), ring_edge_offsets_.end(), e) -
               ring_edge_offsets_.begin()) -
           1;
  }
  /// Ring r's edges, [first, end): edge first + i leaves the ring's vertex i.
  std::pair<std::uint32_t, std::uint32_t> ring_edge_range(std::uint32_t r) const {
    return {ring_edge_offsets_[r], ring_edge_offsets_[r + 1]};
  }
  /// The convex hull of ring r's vertices, counter-clockwise, strictly convex
  /// corners only (no three in line): what a path passing the ring on one
  /// side can do no better than wrap, whatever else is in the way.
  std::span<const IPoint> ring_hull(std::uint32_t r) const {
    return {ring_hull_points_.data() + ring_hull_offsets_[r],
            ring_hull_points_.data() + ring_hull_offsets_[r + 1]};
  }
  IPoint edge_from(std::uint32_t e) const { return locations_[edges_[e].a].p; }
  IPoint edge_to(std::uint32_t e) const { return locations_[edges_[e].b].p; }

  /// 1 when u -> v is a boundary edge, -1 when v -> u is, else 0.
  int edge_direction(std::uint32_t u, std::uint32_t v) const;

  /// The location at exactly p, or -1.
  std::int64_t find_location(IPoint p) const;
  PointContext classify(IPoint p) const;

  /// Fact 1: may a straight piece of direction d (either sense) pass through `loc`?
  /// For a node this is also the tangency test of an edge leaving it.
  bool passes_through(std::uint32_t loc, IPoint d) const;
  /// May a path leave (or arrive at) the point in direction d without entering
  /// the blocked interior? (d not strictly inside any wedge there.)
  bool direction_free(const PointContext& at, IPoint d) const;

  /// True when the open segment ab meets no blocked interior and passes every
  /// location on it (fact 1). The ends' own conditions are the caller's.
  bool segment_interior_clear(IPoint a, IPoint b) const;
  /// The same by scanning every edge: the tests' reference.
  bool segment_interior_clear_naive(IPoint a, IPoint b) const;
  /// The same over the listed edges only: none of them blocks the open
  /// segment ab. (segment_interior_clear is this over every edge, so an edge
  /// set that a segment was clear of elsewhere needs only its new edges asked.)
  bool segment_clear_of_edges(IPoint a, IPoint b, std::span<const std::uint32_t> edges) const;
  /// Full validity of a path piece between two arbitrary points (ends included).
  bool segment_valid(IPoint a, IPoint b) const;
  /// The same, with both ends already classified (ca.p, cb.p are the ends).
  bool segment_valid(const PointContext& ca, const PointContext& cb) const;

  std::size_t memory_bytes() const;

  /// The constrained triangulation used for fast visibility (expansion.h),
  /// when it could be built; null otherwise.
  const VisibilityMesh* mesh() const { return mesh_.get(); }
  void set_mesh(std::shared_ptr<const VisibilityMesh> mesh) { mesh_ = std::move(mesh); }

  /// Whether p (on no location or boundary edge) is blocked, by ray-crossing
  /// parity over the edge grid: classify's answer without a mesh, and the
  /// brute-force twin of the mesh's answer in the tests.
  bool point_blocked_by_parity(IPoint p) const;
  /// Tests: whether the kept per-ring boxes are the rings' bounding boxes.
  bool ring_boxes_are_fresh() const;
  /// Tests: whether the kept per-ring hulls are the rings' convex hulls.
  bool ring_hulls_are_fresh() const;

 private:
  bool edge_blocks_segment(std::uint32_t e, IPoint a, IPoint b) const;
  // Steps shared by build and patch.
  void set_hull(Location& L) const;       // from L's wedges
  void index_incidence();                 // incident_offsets_ / incident_ from edges_
  void append_wedges(std::uint32_t loc);  // loc's wedges and hull, from its incident edges
  void set_ring_boxes();                  // ring_boxes_ from the edges
  void set_ring_hulls();                  // ring_hull_* from the edges
  FreeSpace rings_only() const;           // a copy of the locations, edges and rings only (the fresh tests)
  bool patch(const FreeSpace& previous, std::vector<std::vector<IPoint>>& rings, SpaceChange* change,
             const RingOrigins* origins);

  static std::uint64_t next_serial();

  bool bounded_ = false;
  bool patched_ = false;
  std::uint64_t serial_ = 0, patched_from_ = 0;
  std::vector<std::uint32_t> patch_old_of_new_, patch_changed_, patch_removed_;
  std::vector<Location> locations_;  // sorted by point
  std::vector<Wedge> wedges_;
  std::vector<BoundaryEdge> edges_;
  std::vector<std::uint32_t> incident_offsets_;
  std::vector<std::uint32_t> incident_;
  // Bookkeeping that lets a later space be patched from this one: the
  // rings by the hash of their simplified form (before splitting); edges are laid out
  // ring by ring, edge ring_edge_offsets_[r] + i leaving vertex i of split
  // ring r; per edge, whether its start vertex was inserted by the split.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> ring_hash_index_;  // (hash, ring), in hash order
  std::vector<std::uint32_t> ring_edge_offsets_;
  std::vector<std::uint8_t> edge_starts_inserted_;
  // Per ring, its bounding box (a patch tells far rings without reading
  // their vertices).
  struct RingBox {
    i64 x0, y0, x1, y1;
  };
  std::vector<RingBox> ring_boxes_;
  // Per ring, its convex hull (ring_hull): points ring_hull_offsets_[r] up to
  // ring_hull_offsets_[r + 1] of ring_hull_points_. A patch keeps a kept
  // ring's hull (the split only inserts points on its edges).
  std::vector<std::uint32_t> ring_hull_offsets_;
  std::vector<IPoint> ring_hull_points_;
  // The rings' maker's output this space was made from (RingOrigins::serial;
  // 0: unknown), and per ring of that output its ring here (kNoIndex: it
  // simplified to nothing).
  std::uint64_t input_serial_ = 0;
  std::vector<std::uint32_t> ring_of_input_;
  EdgeGrid grid_;
  std::shared_ptr<const VisibilityMesh> mesh_;
};

/// For a convex location and a line of direction d through it that is tangent
/// to its hull: +1 when the hull lies to the left of d, -1 to the right.
inline int hull_side(const Location& L, IPoint d) {
  const int c = cross_sign(d, L.hull_start);
  return c != 0 ? c : cross_sign(d, L.hull_end);
}

/// Angular order relative to a base direction: the counter-clockwise angle from
/// `base` to u is smaller than to v (angles in [0, 360)).
inline bool angle_less_from(IPoint base, IPoint u, IPoint v) {
  // Half of the turn from `base` each direction lies in: 0 for [0, 180), 1 for [180, 360).
  auto half = [&](IPoint d) {
    const int c = cross_sign(base, d);
    if (c != 0) return c > 0 ? 0 : 1;
    return dot(base.x, base.y, d.x, d.y) > 0 ? 0 : 1;
  };
  const int hu = half(u), hv = half(v);
  if (hu != hv) return hu < hv;
  return cross_sign(u, v) > 0;
}
/// d strictly inside the wedge from r1 counter-clockwise to r2.
bool strictly_inside_wedge(IPoint d, IPoint r1, IPoint r2);

/// The two sides of a path through a boundary point `at` (a location or a
/// point on a boundary edge), arriving from direction `back` (pointing back
/// to where it came from) and leaving along `ahead`: whether the open sector
/// counter-clockwise from back to ahead (the path's right) and the one from
/// ahead to back (its left) are free of the blocked region there. A bend is
/// valid (CONTRACT.md §3) when at least one side is; a free point has both.
struct BendSides {
  bool right_free = true;
  bool left_free = true;
};
BendSides free_sides_of_bend(const FreeSpace& fs, const PointContext& at, IPoint back, IPoint ahead);

// ---- template implementations ----

inline int EdgeGrid::col_of(double x) const {
  const double c = x / cell_;
  if (c < 0) return -1;
  if (c >= nx_) return nx_;
  return static_cast<int>(c);
}
inline int EdgeGrid::row_of(double y) const {
  const double r = y / cell_;
  if (r < 0) return -1;
  if (r >= ny_) return ny_;
  return static_cast<int>(r);
}

template <class F>
void EdgeGrid::for_cells_of_segment(double ax, double ay, double bx, double by, F&& f) const {
  // Walk the columns the segment spans; in each, the rows its y-range covers
  // over that column's x-interval, everything padded by pad_ so that rounding
  // can only add cells, never lose one.
  if (ax > bx) {
    std::swap(ax, bx);
    std::swap(ay, by);
  }
  const double total_w = cell_ * nx_, total_h = cell_ * ny_;
  if (bx < -pad_ || ax > total_w + pad_ || std::max(ay, by) < -pad_ || std::min(ay, by) > total_h + pad_)
    return;
  int c0 = std::max(0, col_of(ax - pad_));
  int c1 = std::min(nx_ - 1, col_of(bx + pad_));
  const double dx = bx - ax;
  for (int c = c0; c <= c1; ++c) {
    double x_lo = std::max(ax, c * cell_ - pad_);
    double x_hi = std::min(bx, (c + 1) * cell_ + pad_);
    double y_lo, y_hi;
    if (dx <= 0.0) {
      y_lo = std::min(ay, by);
      y_hi = std::max(ay, by);
    } else {
      const double t_lo = (x_lo - ax) / dx, t_hi = (x_hi - ax) / dx;
      const double y1 = ay + (by - ay) * std::clamp(t_lo, 0.0, 1.0);
      const double y2 = ay + (by - ay) * std::clamp(t_hi, 0.0, 1.0);
      y_lo = std::min(y1, y2);
      y_hi = std::max(y1, y2);
    }
    int r0 = std::max(0, row_of(y_lo - pad_));
    int r1 = std::min(ny_ - 1, row_of(y_hi + pad_));
    for (int r = r0; r <= r1; ++r) {
      if (!f(static_cast<std::size_t>(r) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(c)))
        return;
    }
  }
}

template <class F>
bool EdgeGrid::for_each_near_segment(IPoint a, IPoint b, F&& f) const {
  if (nx_ == 0) return true;
  bool keep_going = true;
  for_cells_of_segment(static_cast<double>(a.x - origin_x_), static_cast<double>(a.y - origin_y_),
                       static_cast<double>(b.x - origin_x_), static_cast<double>(b.y - origin_y_),
                       [&](std::size_t cell) {
                         for (std::uint32_t k = offsets_[cell]; k < offsets_[cell + 1]; ++k) {
                           if (!f(items_[k])) {
                             keep_going = false;
                             return false;
                           }
                         }
                         return true;
                       });
  return keep_going;
}

template <class F>
void EdgeGrid::for_each_right_of(IPoint p, F&& f) const {
  if (nx_ == 0) return;
  const double px = static_cast<double>(p.x - origin_x_), py = static_cast<double>(p.y - origin_y_);
  const int r0 = std::max(0, row_of(py - pad_)), r1 = std::min(ny_ - 1, row_of(py + pad_));
  const int c0 = std::max(0, col_of(px - pad_));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c < nx_; ++c) {
      const std::size_t cell =
          static_cast<std::size_t>(r) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(c);
      for (std::uint32_t k = offsets_[cell]; k < offsets_[cell + 1]; ++k) f(items_[k]);
    }
  }
}

template <class F>
void EdgeGrid::for_each_near_point(IPoint p, F&& f) const {
  if (nx_ == 0) return;
  const double px = static_cast<double>(p.x - origin_x_), py = static_cast<double>(p.y - origin_y_);
  const int r0 = std::max(0, row_of(py - pad_)), r1 = std::min(ny_ - 1, row_of(py + pad_));
  const int c0 = std::max(0, col_of(px - pad_)), c1 = std::min(nx_ - 1, col_of(px + pad_));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const std::size_t cell =
          static_cast<std::size_t>(r) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(c);
      for (std::uint32_t k = offsets_[cell]; k < offsets_[cell + 1]; ++k) f(items_[k]);
    }
  }
}

}  // namespace navcore::detail
