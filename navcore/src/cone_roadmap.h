// cone_roadmap.h (internal): constrained Θ_m and Yao_m roadmaps over the free
// space (Clarkson 1987; Bose & Keil's constrained Θ-graph).
//
// The vertices are the visibility graph's nodes (the convex locations). Node
// v competes in node u's cones when the pair is *cone-visible*:
//   * the open segment uv is clear (FreeSpace::segment_interior_clear), and
//   * it leaves u, and arrives at v, outside the node's hull (the sector of
//     its wedges, under 180°; the hull's own boundary rays count as outside).
// The second condition makes every bend of a spanner path valid under
// CONTRACT.md §3: at a bend the incoming and outgoing pieces both lie outside
// the hull, so all the blocked wedges there are on one side of the path. (The
// visibility graph's tangency is stronger and would break the spanner proof,
// which needs the closest competitor in each cone, tangent or not.)
//
// In each cone (the convention of cone_exact.h and CONTRACT.md §6) u keeps the
// competitor with the smallest projection onto the bisector (Θ) or the
// Euclidean nearest (Yao), with the point-set builders' exact tie-breaks. The
// roadmap is the undirected union of these choices. For M >= 7 every pair of
// mutually visible points is joined by a path at most 1 / (1 - 2 sin(π/M))
// times as long as the shortest path, by induction on the geodesic distance:
// the shortest path only bends at nodes, and each of its straight pieces is a
// cone-visible pair.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cone_exact.h"
#include "expansion.h"
#include "free_space.h"
#include "navcore/cone_spanner.h"
#include "navcore/world.h"
#include "visibility.h"

namespace navcore::detail {

/// True when direction d (from L's point) does not point strictly into L's
/// hull: a piece of path leaving L that way keeps all of L's wedges on one side.
bool outside_hull(const Location& L, IPoint d);

/// Is the roadmap node pair (u, v), given by location indices, cone-visible?
/// Uses the naive segment test: the tests' reference.
bool cone_visible_naive(const FreeSpace& fs, std::uint32_t u, std::uint32_t v);

/// Exact choice inside cone `cone` of `apex`: is candidate a preferred to b?
bool cone_prefers(const ConeFrame& frame, GraphKind kind, int cone, IPoint apex, IPoint a, IPoint b);

// A monotone stand-in for the angle of (dx, dy), in [0, 4).
inline double pseudo_angle(double dx, double dy) {
  const double t = dy / (std::fabs(dx) + std::fabs(dy));
  if (dx >= 0) return dy >= 0 ? t : 4.0 + t;
  return 2.0 - t;
}

/// The cone choices of one apex (a roadmap node, or a query point), filled
/// from the locations it sees; reusable from apex to apex.
class ConeChooser {
 public:
  ConeChooser(const FreeSpace& fs, std::span<const std::int32_t> location_node, const ConeFrame& frame,
              GraphKind kind)
      : fs_(fs), location_node_(location_node), frame_(frame), kind_(kind) {
    const int m = frame.cones();
    best_.assign(static_cast<std::size_t>(m), kNoConeNeighbor);
    key_.assign(static_cast<std::size_t>(m), 0.0);
    mode_.assign(static_cast<std::size_t>(m), kSearched);
    const double half_cone = std::numbers::pi / m;
    // Θ keys are projections onto the bisector, at least |d|·cos(π/M) in the cone.
    key_per_distance_ = kind == GraphKind::theta ? std::cos(half_cone) : 1.0;
    for (int i = 0; i < m; ++i) {
      const double a = 2.0 * std::numbers::pi * i / m;
      boundary_angle_.push_back(i == 0 ? 0.0 : pseudo_angle(std::cos(a), std::sin(a)));
    }
  }

  /// Starts over for the node at `apex_location`.
  void reset(std::uint32_t apex_location) {
    apex_ = apex_location;
    q_ = fs_.locations()[apex_location].p;
    std::fill(best_.begin(), best_.end(), kNoConeNeighbor);
    std::fill(mode_.begin(), mode_.end(), kSearched);
    arcs_.clear();
  }

  /// Fixes cone i's outcome to location v (kNoConeNeighbor: the cone is
  /// empty), as the incremental update carries it over: known to stand
  /// against every competitor, or with `open_to_arcs` against every one
  /// outside the arcs of directions given by add_arc. The expansion then
  /// skips the windows that only this cone would want, or that only it
  /// would want and that miss every arc.
  void keep(int i, std::uint32_t v, bool open_to_arcs) {
    const auto s = static_cast<std::size_t>(i);
    mode_[s] = open_to_arcs ? kKeptOpenToArcs : kKept;
    best_[s] = v;
    if (v != kNoConeNeighbor) key_[s] = key_of(i, sub(fs_.locations()[v].p, q_));
  }
  /// Adds the closed arc of directions from `right` counter-clockwise to
  /// `left` (under 180 degrees) through which kept cones may still change.
  void add_arc(IPoint right, IPoint left) { arcs_.push_back({right, left}); }

  /// Offers location v as a competitor (ignored unless it is a node that is
  /// cone-visible by the hull conditions; the caller guarantees the segment).
  void offer(std::uint32_t v) {
    if (v == apex_ || location_node_[v] < 0) return;
    const auto locs = fs_.locations();
    const IPoint d = sub(locs[v].p, q_);
    const bool leaves = outside_hull(locs[apex_], d);
    if (!leaves || !outside_hull(locs[v], IPoint{-d.x, -d.y})) return;
    const int i = exact_cone(d);
    auto& slot = best_[static_cast<std::size_t>(i)];
    if (slot != kNoConeNeighbor && !cone_prefers(frame_, kind_, i, q_, locs[v].p, locs[slot].p)) return;
    slot = v;
    key_[static_cast<std::size_t>(i)] = key_of(i, d);
  }

  /// May anything at distance >= lower in the directions strictly between
  /// right and left (counter-clockwise, under 180°) still beat a choice?
  bool wanted(IPoint right, IPoint left, double lower) const {
    const int m = frame_.cones();
    // Anything beyond has a key of at least this; the margin covers the
    // rounding of the stored keys, so a skipped window never held a winner
    // (nor a tie: the comparison is strict).
    const double threshold = lower * key_per_distance_ * (1.0 - 1e-9);
    // The cones the open window meets: from the cone of its right ray
    // (directions just after a ray on a boundary are in the cone that
    // boundary starts) to the cone of its left ray (inclusive, which is
    // conservative when that ray starts a cone). Exact: a widened range
    // would keep the cones inside the apex's own hull, which never get a
    // competitor, and with them every window grazing the apex's walls.
    const int first = exact_cone(right), last = exact_cone(left);
    const int span = ((last - first) % m + m) % m + 1;
    int meets_arc = -1;  // the window's closed range meets an arc: unknown yet
    for (int k = 0; k < span; ++k) {
      const int i = (first + k) % m;
      const std::size_t s = static_cast<std::size_t>(i);
      if (mode_[s] == kKept) continue;
      if (mode_[s] == kKeptOpenToArcs) {
        if (meets_arc < 0) meets_arc = window_meets_arcs(right, left) ? 1 : 0;
        if (meets_arc == 0) continue;
      }
      if (best_[s] == kNoConeNeighbor || !(key_[s] < threshold)) return true;
    }
    return false;
  }

  /// The cone of the non-zero direction d (exact).
  int cone_index(IPoint d) const { return exact_cone(d); }

  /// The chosen location per cone (kNoConeNeighbor for an empty cone).
  std::span<const std::uint32_t> chosen_locations() const { return best_; }

  /// Writes the choices as node indices.
  void store(std::uint32_t* row) const {
    for (std::size_t i = 0; i < best_.size(); ++i)
      row[i] = best_[i] == kNoConeNeighbor ? kNoConeNeighbor
                                           : static_cast<std::uint32_t>(location_node_[best_[i]]);
  }

 private:
  double key_of(int i, IPoint d) const {
    const double dx = static_cast<double>(d.x), dy = static_cast<double>(d.y);
    if (kind_ == GraphKind::theta) {
      const ConeDirection& b = frame_.bisector(i);
      return dx * b.c + dy * b.s;
    }
    return std::sqrt(dx * dx + dy * dy);
  }
  // d in the closed arc from a counter-clockwise to b (under 180 degrees).
  static bool in_closed_arc(IPoint d, IPoint a, IPoint b) {
    const int sa = cross_sign(a, d), sb = cross_sign(d, b);
    return (sa > 0 || (sa == 0 && dot(a.x, a.y, d.x, d.y) > 0)) &&
           (sb > 0 || (sb == 0 && dot(d.x, d.y, b.x, b.y) > 0));
  }
  // Closed arcs meet iff one starts inside the other.
  bool window_meets_arcs(IPoint right, IPoint left) const {
    for (const Arc& a : arcs_) {
      if (in_closed_arc(right, a.right, a.left) || in_closed_arc(a.right, right, left)) return true;
    }
    return false;
  }
  // The cone of the non-zero direction d: a guess by a monotone
  // pseudo-angle (off by at most one cone), confirmed exactly.
  int exact_cone(IPoint d) const {
    const double a = pseudo_angle(static_cast<double>(d.x), static_cast<double>(d.y));
    const auto it = std::upper_bound(boundary_angle_.begin(), boundary_angle_.end(), a);
    const int m = frame_.cones();
    const int guess = std::max(0, static_cast<int>(it - boundary_angle_.begin()) - 1);
    // The pseudo-angle is monotone in the angle, and a and the boundaries'
    // pseudo-angles are within about 1e-15 of the true values: a direction
    // farther than 1e-9 from both boundaries of the guessed cone is inside it
    // (the exact tests below decide the ones near a boundary).
    const double lo = boundary_angle_[static_cast<std::size_t>(guess)];
    const double hi = guess + 1 < m ? boundary_angle_[static_cast<std::size_t>(guess) + 1] : 4.0;
    if (a - lo > 1e-9 && hi - a > 1e-9) return guess;
    for (int delta : {0, -1, 1}) {
      const int i = (guess + delta + m) % m;
      if (frame_.in_cone(i, d.x, d.y)) return i;
    }
    return frame_.cone_of(d.x, d.y);
  }

  const FreeSpace& fs_;
  std::span<const std::int32_t> location_node_;
  const ConeFrame& frame_;
  GraphKind kind_;
  double key_per_distance_ = 1.0;
  std::uint32_t apex_ = 0;  // the node's location
  IPoint q_;
  std::vector<double> boundary_angle_;  // pseudo-angle of each cone's clockwise boundary, increasing
  std::vector<std::uint32_t> best_;     // location index per cone
  std::vector<double> key_;             // the choice's projection (Θ) or distance (Yao), fixed-point units
  enum : std::uint8_t { kSearched, kKept, kKeptOpenToArcs };
  struct Arc {
    IPoint right, left;
  };
  std::vector<std::uint8_t> mode_;  // per cone: searched, or kept (keep)
  std::vector<Arc> arcs_;           // where kKeptOpenToArcs cones still look
};

/// Offers every competitor of the node at location `apex` to `chooser`
/// (reset to it), searched as `method` says (see build_cone_choices).
void offer_node_competitors(const FreeSpace& fs, std::span<const std::uint32_t> node_location,
                            BuildMethod method, std::uint32_t apex, ConeChooser& chooser,
                            VisibilityMesh::Scratch& mesh_scratch, SweepScratch& sweep_scratch,
                            std::vector<std::uint32_t>& seen);

/// Per node u (index into `node_location`) and cone i, the chosen node index
/// at out[u * cones + i], or kNoConeNeighbor for an empty cone.
///  - BuildMethod::expansion: a best-first triangular expansion from each node
///    that stops looking through a window once every cone it spans already has
///    a choice nearer than anything beyond it (cost of the nearby visible
///    region per node, not of all of it);
///  - BuildMethod::sweep: the rotational sweep's full visible set per node;
///  - BuildMethod::naive: every pair against every edge (the tests' reference).
void build_cone_choices(const FreeSpace& fs, std::span<const std::uint32_t> node_location,
                        std::span<const std::int32_t> location_node, int cones, GraphKind kind,
                        BuildMethod method, unsigned threads, std::vector<std::uint32_t>* out);

}  // namespace navcore::detail
