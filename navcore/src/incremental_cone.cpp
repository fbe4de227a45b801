// incremental_cone.cpp: carrying a Θ / Yao roadmap over to a changed free
// space without rebuilding it (incremental.h).
//
// Why a cone choice can be kept. Node u's choice in cone c is, among the
// candidates (the nodes w with w - u in cone c that are cone-visible from u:
// the open segment uw clear, leaving u and arriving at w outside the
// hulls), the one with the smallest key (Θ: the projection of w - u onto
// the cone's bisector; Yao: |w - u|), ties by the builders' exact secondary
// order (cone_prefers). Whether w is a candidate depends only on the hulls
// of u and w and on the boundary items that touch the closed segment uw
// (FreeSpace::segment_interior_clear, fact 1 of free_space.h), so, as for
// the visibility roadmap (incremental.h), a pair of unchanged nodes whose
// segment misses every change box is a candidate in both spaces or in
// neither.
//
// Let w be u's old choice in c, and R(u, c) the closed region of the points
// x with x - u in the closed cone, not strictly inside u's hull (no
// candidate leaves u that way), and not strictly beaten by w: Θ
// bisector·(x - w) <= 0, Yao |x - u| <= |w - u|. For an empty cone R is
// the whole closed cone minus u's open hull. R is star-shaped from u (a
// cone, cut by a half-plane or a disc about u), so the segment from u to a
// point of R lies in R. If u is unchanged and no change box meets R:
//  * every location in R is unchanged (a changed location lies in its own
//    box), so R holds the same nodes in both spaces;
//  * for each of them, x, the segment ux lies in R and misses every box:
//    x is a candidate in both spaces or in neither;
//  * every candidate outside R, old or new, is strictly beaten by w, which
//    is still a candidate (it is in R).
// So w is still u's choice in c, and an empty cone stays empty. Ties at an
// equal key are inside R (it is closed and holds every point w does not
// strictly beat), and the tie-break compares the same points as before.
//
// The test "a box meets R" is conservative, by three necessary conditions,
// each decided exactly (integers, or the certified signs of cone_exact.h):
//  (a) the box meets the closed cone minus u's open hull (angular arcs);
//  (b) dist(u, box)² · p <= |w - u|² · q, with p / q <= cos²(π/M) for Θ (a
//      point x of R has |x - u| cos(π/M) <= bisector·(x - u) <=
//      bisector·(w - u) <= |w - u|) and p = q = 1 for Yao;
//  (c) Θ only: a box corner b with bisector·(b - w) <= 0 (a linear
//      function is least over a box at a corner).
// A node with a cone whose region a box meets expands again, keeping its
// other cones' choices (ConeChooser::keep), so the best-first expansion
// looks only through the windows the met cones still want. A met cone whose
// old choice w stays a candidate (w unchanged, segment uw missing the
// boxes) or that was empty is only looked at towards the boxes: a candidate
// x whose segment ux misses every box was a candidate before (x is
// unchanged, being outside the boxes), so it does not beat w or was not
// there; any other candidate that beats w (or fills the empty cone) lies in
// R and has its segment, hence its direction, meet a box that meets R. The
// arcs of directions towards those boxes are the only ones the cone opens
// (ConeChooser::add_arc); every other met cone is searched whole. The
// expansion never cuts a window, it skips those nobody wants, so a skipped
// window hides nothing a cone could still take.
//
// The roadmap is the undirected union of the choices (build_roadmap). A row
// changes only where a choice enters or leaves it: rows of new nodes, and
// both ends of every choice that differs or belonged to a removed node. The
// other rows are copied (renumbered; their order depends only on points and
// hulls, which are the same).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

#include "array_pool.h"
#include "cone_roadmap.h"
#include "incremental.h"
#include "parallel.h"

namespace navcore::detail {

namespace {

// atan2 within 2.1e-4 radians (an odd polynomial on [0, 1] after folding
// into the first octant; checked against std::atan2 on 2e7 directions), a
// fifth of the time. Only the cone guess below uses it, and that widens by
// a whole cone (at least 2 pi / kMaxCones, 1.5e-3 radians) on each side.
double approximate_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double big = std::max(ax, ay), small = std::min(ax, ay);
  if (big == 0.0) return 0.0;
  const double a = small / big, s = a * a;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
  if (ay > ax) r = 0.5 * std::numbers::pi - r;
  if (x < 0) r = std::numbers::pi - r;
  return y < 0 ? -r : r;
}

/// One change box as seen from an apex.
struct ApexView {
  bool holds_apex = false;  // the closed box contains the apex: it meets every region
  IPoint right, left;       // otherwise: the extreme directions from the apex to the box
  u128 dist2 = 0;           // squared distance from the apex to the box
};

ApexView view_from(IPoint q, const ChangeBox& box) {
  ApexView v;
  const i64 dx = std::max({box.x0 - q.x, i64{0}, q.x - box.x1});
  const i64 dy = std::max({box.y0 - q.y, i64{0}, q.y - box.y1});
  v.dist2 = static_cast<u128>(static_cast<i128>(dx) * dx) + static_cast<u128>(static_cast<i128>(dy) * dy);
  v.holds_apex = box.contains(q);
  if (v.holds_apex) return v;
  // From outside the box its directions span less than 180 degrees, from
  // the corner every other corner lies counter-clockwise of to the one
  // every other lies clockwise of.
  const IPoint corners[4] = {sub({box.x0, box.y0}, q), sub({box.x1, box.y0}, q), sub({box.x1, box.y1}, q),
                             sub({box.x0, box.y1}, q)};
  v.right = v.left = corners[0];
  for (const IPoint& c : corners) {
    if (cross_sign(v.right, c) < 0) v.right = c;
    if (cross_sign(c, v.left) < 0) v.left = c;
  }
  return v;
}

/// The region tests of one cone roadmap (see the file comment).
class RegionTest {
 public:
  RegionTest(const ConeFrame& frame, GraphKind kind) : frame_(frame), theta_(kind == GraphKind::theta) {
    if (theta_) {
      // p / q below cos²(π/M): the rounding of c·c is far under one unit of 2^-16.
      const double c = std::cos(std::numbers::pi / frame.cones());
      const double scaled = std::floor(c * c * 65536.0) - 1.0;
      disc_p_ = scaled > 0 ? static_cast<u128>(scaled) : 0;
      disc_q_ = 65536;
    }
  }

  /// (a): does the box meet the closed cone c of the node L, minus L's open hull?
  bool meets_cone(const Location& L, int c, const ApexView& v) const {
    if (v.holds_apex) return true;
    const int m = frame_.cones();
    const ConeDirection& n0 = frame_.boundary_normal(c);
    const ConeDirection& n1 = frame_.boundary_normal((c + 1) % m);
    const ConeDirection& b0 = frame_.boundary(c);
    const ConeDirection& b1 = frame_.boundary((c + 1) % m);
    // d in the closed cone: not clockwise of its clockwise boundary, not
    // counter-clockwise of the other (for M = 2 both say the same).
    auto in_closed_cone = [&](IPoint d) {
      return sign_dot(n0, d.x, d.y) >= 0 && sign_dot(n1, d.x, d.y) <= 0;
    };
    // Two closed arcs meet iff one starts inside the other.
    const bool right_in = in_closed_cone(v.right);
    const bool b0_in = sign_dot(b0, -v.right.y, v.right.x) >= 0 &&  // cross(right, b0) >= 0
                       sign_dot(b0, v.left.y, -v.left.x) >= 0;      // cross(b0, left) >= 0
    if (!right_in && !b0_in) return false;
    // Their common arc (one piece: both arcs span at most 180 degrees, the
    // box's less) runs from the later start to the earlier end. It holds a
    // direction outside L's open hull unless both its ends lie strictly
    // inside the hull: an arc under 180 degrees whose ends are in a sector
    // under 180 degrees lies in that sector.
    const bool start_in_hull = right_in ? in_open_hull(L, v.right) : ray_in_open_hull(L, b0);
    const bool end_in_hull = in_closed_cone(v.left) ? in_open_hull(L, v.left) : ray_in_open_hull(L, b1);
    return !(start_in_hull && end_in_hull);
  }

  /// Does every direction of the half-open cone c lie strictly inside L's
  /// open hull? Then no candidate ever leaves L in c (while L is unchanged):
  /// the cone stays empty whatever changes. So it is when both boundary rays
  /// lie strictly inside (a cone under 180 degrees whose ends are in a
  /// sector under 180 degrees lies in it), and also when the
  /// counter-clockwise ray, which the cone does not hold, runs along the
  /// hull's end (a rectangle's corner whose walls run along two cone
  /// boundaries).
  bool cone_without_candidates(const Location& L, int c) const {
    if (!ray_in_open_hull(L, frame_.boundary(c))) return false;
    const ConeDirection& b1 = frame_.boundary((c + 1) % frame_.cones());
    const IPoint he = L.hull_end;
    // (Only a ray at a multiple of 45° can run along an integer direction:
    // any other has an irrational slope, and a sign of 0 from it would be
    // the uncertain case of cone_exact.h, not a tie.)
    return ray_in_open_hull(L, b1) ||
           (b1.exact && sign_dot(b1, he.y, -he.x) == 0 && sign_dot(b1, he.x, he.y) > 0);
  }

  /// Does the box lie behind L's hull (every direction to it strictly
  /// inside the hull), where no cone has a candidate? The same argument as
  /// in meets_cone, for the box's own arc.
  static bool behind_hull(const Location& L, const ApexView& v) {
    return !v.holds_apex && in_open_hull(L, v.right) && in_open_hull(L, v.left);
  }

  /// Direction d, or the cone boundary ray b, strictly inside L's open hull.
  static bool in_open_hull(const Location& L, IPoint d) {
    return cross_sign(L.hull_start, d) > 0 && cross_sign(d, L.hull_end) > 0;
  }
  static bool ray_in_open_hull(const Location& L, const ConeDirection& b) {
    const IPoint hs = L.hull_start, he = L.hull_end;
    return sign_dot(b, -hs.y, hs.x) > 0 && sign_dot(b, he.y, -he.x) > 0;
  }

  /// (b) and (c) for the choice at offset dw = w - u in cone c (q = u's point).
  bool may_beat(int c, IPoint q, IPoint w, const ChangeBox& box, const ApexView& v) const {
    const IPoint dw = sub(w, q);
    const u128 d2w =
        static_cast<u128>(static_cast<i128>(dw.x) * dw.x) + static_cast<u128>(static_cast<i128>(dw.y) * dw.y);
    // Coordinates are below 2^53 (the triangulation exists): the squares are
    // below 2^109 and the products below 2^125.
    if (v.dist2 * disc_p_ > d2w * disc_q_) return false;
    if (!theta_) return true;
    const ConeDirection& bis = frame_.bisector(c);
    const IPoint corners[4] = {{box.x0, box.y0}, {box.x1, box.y0}, {box.x1, box.y1}, {box.x0, box.y1}};
    for (const IPoint& b : corners) {
      if (sign_dot(bis, b.x - w.x, b.y - w.y) <= 0) return true;
    }
    return false;
  }

 private:
  const ConeFrame& frame_;
  bool theta_;
  u128 disc_p_ = 1, disc_q_ = 1;
};

// Squared-distance bounds in doubles, widened far past their rounding
// (relative 1e-12 on values below 2^126): 1 / cos^2(theta / 2), enlarged.
double reach_factor(std::size_t m) {
  const double half_cone = std::numbers::pi / static_cast<double>(m);
  return (1.0 + 1e-9) / (std::cos(half_cone) * std::cos(half_cone));
}

double distance2(IPoint a, IPoint b) {
  const double dx = static_cast<double>(b.x - a.x), dy = static_cast<double>(b.y - a.y);
  return dx * dx + dy * dy;
}

// Roadmap::Impl::cone_reach2 of the node at L with choices `row` (node
// indices into node_point). Every cone's region truncated at its choice w
// lies within |uw| / cos(theta / 2) of u (a Θ region: projection at most
// w's; a Yao one: distance at most |uw|); an empty cone's region is
// unbounded, but one that no candidate can leave u in stays empty whatever
// a box does (RegionTest::cone_without_candidates; u's hull is unchanged
// unless u is in a box, at distance 0).
double node_reach2(const RegionTest& region, const Location& L, const std::uint32_t* row, std::size_t m,
                   std::span<const IPoint> node_point, double factor) {
  // Two cones are half-planes: a Θ region is a strip, unbounded.
  if (m <= 2) return std::numeric_limits<double>::infinity();
  double reach2 = 0.0;
  for (std::size_t c = 0; c < m; ++c) {
    if (row[c] != kNoConeNeighbor) {
      reach2 = std::max(reach2, distance2(L.p, node_point[row[c]]) * factor);
    } else if (!region.cone_without_candidates(L, static_cast<int>(c))) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return reach2;
}

// A change box as any_cone_towards_box reads it: its centre and half its
// diagonal, found once per box (not once per node).
struct BoxShape {
  double centre_x, centre_y, half_diagonal;
  explicit BoxShape(const ChangeBox& box)
      : centre_x(0.5 * (static_cast<double>(box.x0) + static_cast<double>(box.x1))),
        centre_y(0.5 * (static_cast<double>(box.y0) + static_cast<double>(box.y1))) {
    const double wx = static_cast<double>(box.x1 - box.x0), wy = static_cast<double>(box.y1 - box.y0);
    half_diagonal = 0.5 * std::sqrt(wx * wx + wy * wy);
  }
};

// Whether matters(c) holds for one of the cones c around q that the box's
// directions may meet, or q is near or around the box. Only those cones
// count (the exact tests decide within them): found in doubles from the
// box's centre angle and an upper bound of its angular half-width
// (asin x <= x·π/2), widened by a whole cone on each side, so that
// rounding cannot drop one.
template <class Matters>
bool any_cone_towards_box(IPoint q, const BoxShape& box, std::size_t m, Matters&& matters) {
  const double cx = box.centre_x - static_cast<double>(q.x);
  const double cy = box.centre_y - static_cast<double>(q.y);
  const double centre = std::sqrt(cx * cx + cy * cy);
  if (!(centre > 2.0 * box.half_diagonal)) return true;  // near or around the box: the exact tests decide
  const double cones_per_radian = static_cast<double>(m) / (2.0 * std::numbers::pi);
  const double half_width = 0.5 * std::numbers::pi * box.half_diagonal / centre;  // under π/4
  double angle = approximate_atan2(cy, cx);
  if (angle < 0.0) angle += 2.0 * std::numbers::pi;
  const auto from = static_cast<long>(std::floor((angle - half_width) * cones_per_radian)) - 1;
  const auto to = static_cast<long>(std::floor((angle + half_width) * cones_per_radian)) + 1;
  const long mm = static_cast<long>(m);
  // With the angle in [0, 2π) and the half-width under π/4, from >=
  // floor(-M/8) - 1 and to <= floor(9M/8) + 1, so c lies in [-M, 2M) for
  // M >= 2: one wrap at most (no division).
  for (long c = from; c <= to && c - from < mm; ++c) {
    const long i = c < 0 ? c + mm : c >= mm ? c - mm : c;
    if (matters(static_cast<std::size_t>(i))) return true;
  }
  return false;
}

}  // namespace

void compute_cone_reach(const FreeSpace& fs, Roadmap::Impl& impl) {
  const std::size_t n = impl.node_location.size(), m = static_cast<std::size_t>(impl.cones);
  impl.cone_reach2.assign(n, 0.0);
  if (!impl.cone_frame || m == 0) return;
  const RegionTest region(*impl.cone_frame, impl.options.graph.kind);
  const double factor = reach_factor(m);
  const auto locs = fs.locations();
  for (std::size_t u = 0; u < n; ++u)
    impl.cone_reach2[u] = node_reach2(region, locs[impl.node_location[u]], impl.cone_choice.data() + u * m, m,
                                      impl.node_point, factor);
}

namespace {

// An old choice that is no node any more.
constexpr std::uint32_t kGone = kNoConeNeighbor - 1;

// Carries a row of cone choices through carry_table (cone count M, or m
// when M is 0; a fixed count lets the loop unroll). False if a choice is gone.
template <std::size_t M>
bool carry_row(const std::uint32_t* old_row, const std::uint32_t* carry, std::uint32_t* row, std::size_t m) {
  const std::size_t count = M != 0 ? M : m;
  std::uint32_t gone = 0;
  for (std::size_t c = 0; c < count; ++c) {
    const std::uint32_t w1 = carry[old_row[c] + 1];
    row[c] = w1;
    gone |= w1 == kGone ? 1u : 0u;
  }
  return gone == 0;
}

}  // namespace

Status update_cone_roadmap(const Roadmap::Impl& old, std::shared_ptr<const FreeSpace> space,
                           std::uint64_t world_version, unsigned threads, std::unique_ptr<Roadmap::Impl>* out,
                           IncrementalReport* report, const SpaceGrowth& growth) {
  const GraphKind kind = old.options.graph.kind;
  if ((kind != GraphKind::theta && kind != GraphKind::yao) || !old.cone_frame ||
      !can_update_incrementally(old, *space))
    return Status::invalid("incremental update: needs a theta or yao roadmap over triangulated free spaces");
  const auto t0 = std::chrono::steady_clock::now();
  const FreeSpace& fs1 = *space;
  const auto locs1 = fs1.locations();

  // 1. The changed items, boxed; the new nodes and the old ones they were.
  const FreeSpaceDiff diff = diff_free_spaces(*old.space, fs1);
  const std::vector<ChangeBox>& boxes = diff.boxes;
  IncrementalReport rep;
  rep.changed_items = diff.changed_items;
  rep.boxes = boxes.size();
  auto impl = std::make_unique<Roadmap::Impl>();
  std::vector<std::int32_t> new_node_of_old, old_node_of_new;
  carry_nodes(old, fs1, diff, world_version, impl.get(), &new_node_of_old, &old_node_of_new);
  impl->taut_pruning = false;
  impl->cones = old.cones;
  impl->cone_frame = old.cone_frame;
  const ConeFrame& frame = *old.cone_frame;
  const std::size_t n = impl->node_location.size(), m = static_cast<std::size_t>(old.cones);
  const auto t_matched = std::chrono::steady_clock::now();
  rep.match_ms = std::chrono::duration<double, std::milli>(t_matched - t0).count();

  // 2. Per node, in parallel: its choices carried over, or expanded again
  // (a new node: every cone; an unchanged one: the cones a box may reach).
  enum : std::uint8_t { kCarried = 0, kExpanded = 1, kNew = 2 };
  // Per cone of an unchanged node: no box meets its region; a box does,
  // but the old choice (or emptiness) can only lose to what is seen
  // towards the boxes; or the cone is searched whole.
  enum : std::uint8_t { kUntouched = 0, kTowardsBoxes = 1, kSearch = 2 };
  std::vector<std::uint32_t>& choice = impl->cone_choice;
  // Every row is written below (carried, searched or new), so the array
  // comes from the pool unfilled (an old roadmap's choices, given back).
  resize_from_pool(choice, n * m);
  std::vector<std::uint8_t> how(n, kCarried);
  const RegionTest region(frame, kind);
  // After additions only, visibility is only lost and unchanged locations
  // keep their hulls: a node's old choice in a cone beat every old node it
  // sees now, so while it is still seen, only the new nodes (few) can beat
  // it, and an empty cone can only be filled by one. A node whose old
  // choices are all still nodes and still seen then just offers the new
  // nodes it sees, without a look around.
  std::vector<std::uint32_t> new_locations;
  for (std::size_t u = 0; u < n; ++u) {
    if (old_node_of_new[u] < 0) new_locations.push_back(impl->node_location[u]);
  }
  const bool offer_new_only = growth.known && growth.boxes.empty() && new_locations.size() <= 64;
  constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  const double factor = reach_factor(m);
  // A lower bound on the squared distance from p to the closed box.
  auto box_distance2 = [](IPoint p, const ChangeBox& box) {
    const double dx = p.x < box.x0   ? static_cast<double>(box.x0 - p.x)
                      : p.x > box.x1 ? static_cast<double>(p.x - box.x1)
                                     : 0.0;
    const double dy = p.y < box.y0   ? static_cast<double>(box.y0 - p.y)
                      : p.y > box.y1 ? static_cast<double>(p.y - box.y1)
                                     : 0.0;
    return (dx * dx + dy * dy) * (1.0 - 1e-9);
  };
  // The old nodes' reaches (Roadmap::Impl::cone_reach2; can_update_incrementally
  // asks that the old roadmap has them).
  const std::span<const double> old_reach = old.cone_reach2;
  // A node seeing a box in neither space has no competitor, old or new,
  // whose segment touches it: the box changes none of its choices. The
  // search is cut short where it would reach far (open maps, where the
  // region tests below are cheaper).
  const BoxSight sight(*old.space, fs1, boxes, box_sight_budget(old.box_sight_misses, n));
  impl->box_sight_misses = sight.gave_up() ? old.box_sight_misses + 1 : 0;
  // Per new row, its reach (a carried row keeps the old one).
  impl->cone_reach2.resize(n);
  auto reach_of_row = [&](std::size_t u) {
    impl->cone_reach2[u] = node_reach2(region, locs1[impl->node_location[u]], choice.data() + u * m, m,
                                       impl->node_point, factor);
  };
  // A carried choice w0 becomes carry_table[w0 + 1]: entry 0 serves an
  // empty cone (kNoConeNeighbor + 1 wraps to 0), a gone node is kGone.
  std::vector<std::uint32_t> carry_table(new_node_of_old.size() + 1);
  carry_table[0] = kNoConeNeighbor;
  for (std::size_t w = 0; w < new_node_of_old.size(); ++w)
    carry_table[w + 1] = new_node_of_old[w] < 0 ? kGone : static_cast<std::uint32_t>(new_node_of_old[w]);
  std::vector<BoxShape> box_shapes;
  for (const ChangeBox& box : boxes) box_shapes.emplace_back(box);
  auto work = [&](unsigned t, unsigned stride) {
    ConeChooser chooser(fs1, impl->location_node, frame, kind);
    VisibilityMesh::Scratch mesh_scratch;
    SweepScratch sweep_scratch;
    std::vector<std::uint32_t> seen;
    std::vector<std::uint8_t> mode(m);
    std::vector<ApexView> arcs;
    std::vector<double> cone_reach2(m);  // per cone of the node: the squared reach bound above
    auto towards_cones_within_reach = [&](const Location& L, const BoxShape& box, double box_d2) {
      return any_cone_towards_box(L.p, box, m, [&](std::size_t cone) {
        if (box_d2 > cone_reach2[cone]) return false;
        // An empty cone no candidate can leave L in has no region beyond it.
        return !(cone_reach2[cone] == kUnbounded &&
                 region.cone_without_candidates(L, static_cast<int>(cone)));
      });
    };
    // (Local copies: the loop's stores through `row` would otherwise make the
    // compiler reload the vectors' data pointers at every cone.)
    const std::uint32_t* const carry = carry_table.data();
    for (std::size_t u = t; u < n; u += stride) {
      const std::uint32_t loc = impl->node_location[u];
      const std::int32_t u0 = old_node_of_new[u];
      std::uint32_t* row = choice.data() + u * m;
      if (u0 < 0) {
        how[u] = kNew;
        chooser.reset(loc);
        offer_node_competitors(fs1, impl->node_location, old.options.method, loc, chooser, mesh_scratch,
                               sweep_scratch, seen);
        chooser.store(row);
        reach_of_row(u);
        continue;
      }
      const Location& L = locs1[loc];
      const std::uint32_t* old_row = old.cone_choice.data() + static_cast<std::size_t>(u0) * m;
      const std::uint32_t old_loc = old.node_location[static_cast<std::size_t>(u0)];
      // A node that sees no box within its reach keeps every choice (most
      // nodes: checked first, before any per-cone work; with an unbounded
      // reach, the box must lie towards a cone that is open to the outside or
      // within its choice's reach). Its choices are all still nodes (a gone
      // one was in a box u saw); should one not be, it is searched below.
      bool sees_a_box = false;
      const double reach0 = old_reach[static_cast<std::size_t>(u0)];
      for (std::size_t b = 0; b < boxes.size() && !sees_a_box; ++b) {
        if (!sight.may_see(b, loc, old_loc)) continue;
        const double box_d2 = box_distance2(L.p, boxes[b]);
        if (box_d2 > reach0) continue;
        sees_a_box = reach0 != kUnbounded || box_d2 == 0.0 ||
                     any_cone_towards_box(L.p, box_shapes[b], m, [&](std::size_t c) {
                       const std::uint32_t w0 = old_row[c];
                       if (w0 != kNoConeNeighbor)
                         return box_d2 <= distance2(L.p, old.node_point[w0]) * factor;
                       return !region.cone_without_candidates(L, static_cast<int>(c));
                     });
      }
      if (!sees_a_box) {
        // One table load per cone, no branch (carry_table); the row is
        // rewritten below if a choice is gone.
        const bool all_kept = m == 12   ? carry_row<12>(old_row, carry, row, m)
                              : m == 8  ? carry_row<8>(old_row, carry, row, m)
                              : m == 16 ? carry_row<16>(old_row, carry, row, m)
                                        : carry_row<0>(old_row, carry, row, m);
        if (all_kept) {
          impl->cone_reach2[u] = reach0;  // the old choices
          continue;
        }
      }
      arcs.clear();
      bool any = false;
      for (std::size_t c = 0; c < m; ++c) {
        // A chosen node that is gone was in a box that meets R: searched.
        // (The loop below finds that box too; this keeps the carry-over safe.)
        const bool gone = old_row[c] != kNoConeNeighbor && new_node_of_old[old_row[c]] < 0;
        mode[c] = gone ? kSearch : kUntouched;
        any = any || gone;
      }
      // Every cone's region truncated at its choice w lies within |uw| /
      // cos(theta / 2) of u (a Θ region: projection at most w's; a Yao one:
      // distance at most |uw|); an empty cone's region is unbounded, unless
      // no candidate can leave u in it (RegionTest::cone_without_candidates;
      // a box holding u passes the bounds below whatever they are). A box
      // farther than all of them, or than those of the cones towards it,
      // changes no choice of u. (Whether an empty cone can fill is asked only
      // of the cones towards a box.)
      double reach2 = 0.0;
      for (std::size_t c = 0; c < m; ++c) {
        cone_reach2[c] =
            old_row[c] != kNoConeNeighbor ? distance2(L.p, old.node_point[old_row[c]]) * factor : kUnbounded;
        reach2 = std::max(reach2, cone_reach2[c]);
      }
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        // (A node in the box sees it: its free triangles meet the box.)
        if (!sight.may_see(b, loc, old_loc)) continue;
        const ChangeBox& box = boxes[b];
        const double box_d2 = box_distance2(L.p, box);
        if (box_d2 > reach2) continue;
        if (box_d2 > 0.0 && !towards_cones_within_reach(L, box_shapes[b], box_d2)) continue;
        const ApexView view = view_from(L.p, box);
        if (view.holds_apex) {
          std::fill(mode.begin(), mode.end(), kSearch);
          any = true;
          break;
        }
        if (RegionTest::behind_hull(L, view)) continue;
        // The cones the box's closed arc of directions may meet: from the
        // one before its right ray's (which it may touch on the boundary) to
        // its left ray's.
        const int first = (chooser.cone_index(view.right) + static_cast<int>(m) - 1) % static_cast<int>(m);
        const int last = chooser.cone_index(view.left);
        const int span =
            ((last - first) % static_cast<int>(m) + static_cast<int>(m)) % static_cast<int>(m) + 1;
        bool arc_added = false;
        for (int k = 0; k < span; ++k) {
          const int cone = (first + k) % static_cast<int>(m);
          const auto c = static_cast<std::size_t>(cone);
          if (mode[c] == kSearch || !region.meets_cone(L, cone, view)) continue;
          const std::uint32_t w0 = old_row[c];
          if (w0 != kNoConeNeighbor) {
            const IPoint w = old.node_point[w0];
            if (!region.may_beat(cone, L.p, w, box, view)) continue;
            // The box meets R: if it touches the segment to w too (or w is
            // gone), w may have stopped being a candidate, and anything in
            // the cone may take over; otherwise only what is seen through it.
            if (segment_touches_box(L.p, w, box)) {
              mode[c] = kSearch;
              any = true;
              continue;
            }
          }
          mode[c] = kTowardsBoxes;
          any = true;
          if (!arc_added) arcs.push_back(view);
          arc_added = true;
        }
      }
      if (!any) {
        for (std::size_t c = 0; c < m; ++c)
          row[c] = old_row[c] == kNoConeNeighbor ? kNoConeNeighbor
                                                 : static_cast<std::uint32_t>(new_node_of_old[old_row[c]]);
        impl->cone_reach2[u] = reach0;
        continue;
      }
      how[u] = kExpanded;
      chooser.reset(loc);
      if (offer_new_only) {
        bool still = true;
        for (std::size_t c = 0; c < m && still; ++c) {
          const std::uint32_t w0 = old_row[c];
          if (w0 == kNoConeNeighbor) {
            chooser.keep(static_cast<int>(c), kNoConeNeighbor, false);
            continue;
          }
          const std::int32_t w1 = new_node_of_old[w0];
          if (w1 < 0) {
            still = false;  // gone: the next best old node may take over
            break;
          }
          const std::uint32_t wl = impl->node_location[static_cast<std::size_t>(w1)];
          // (A box that meets no segment to w cannot block it.)
          if (mode[c] == kSearch && !fs1.segment_interior_clear(L.p, locs1[wl].p)) still = false;
          chooser.keep(static_cast<int>(c), wl, false);
        }
        if (still) {
          for (std::uint32_t v : new_locations) {
            if (v != loc && fs1.segment_interior_clear(L.p, locs1[v].p)) chooser.offer(v);
          }
          chooser.store(row);
          reach_of_row(u);
          continue;
        }
        chooser.reset(loc);
      }
      for (std::size_t c = 0; c < m; ++c) {
        if (mode[c] == kSearch) continue;
        const std::uint32_t w0 = old_row[c];
        chooser.keep(static_cast<int>(c),
                     w0 == kNoConeNeighbor
                         ? kNoConeNeighbor
                         : impl->node_location[static_cast<std::size_t>(new_node_of_old[w0])],
                     mode[c] == kTowardsBoxes);
      }
      for (const ApexView& v : arcs) chooser.add_arc(v.right, v.left);
      offer_node_competitors(fs1, impl->node_location, old.options.method, loc, chooser, mesh_scratch,
                             sweep_scratch, seen);
      chooser.store(row);
      reach_of_row(u);
    }
  };
  const unsigned workers = worker_count(threads, n);
  run_on_threads(workers, [&](unsigned t) { work(t, workers); });
  const auto t_rows = std::chrono::steady_clock::now();
  rep.rows_ms = std::chrono::duration<double, std::milli>(t_rows - t_matched).count();

  // 3. The rows a choice enters or leaves.
  std::vector<std::uint8_t> dirty(n, 0);
  auto mark = [&](std::uint32_t v) {
    if (v != kNoConeNeighbor) dirty[v] = 1;
  };
  for (std::size_t u = 0; u < n; ++u) {
    const std::uint32_t* row = choice.data() + u * m;
    if (how[u] == kNew) {
      ++rep.changed_nodes;
      dirty[u] = 1;
      for (std::size_t c = 0; c < m; ++c) mark(row[c]);
    } else if (how[u] == kExpanded) {
      ++rep.looked_nodes;
      const std::uint32_t* old_row =
          old.cone_choice.data() + static_cast<std::size_t>(old_node_of_new[u]) * m;
      for (std::size_t c = 0; c < m; ++c) {
        const std::uint32_t w0 = old_row[c];
        const std::uint32_t was = w0 == kNoConeNeighbor     ? kNoConeNeighbor
                                  : new_node_of_old[w0] < 0 ? kGone
                                                            : static_cast<std::uint32_t>(new_node_of_old[w0]);
        if (was == row[c]) continue;
        dirty[u] = 1;
        if (was != kGone) mark(was);
        mark(row[c]);
      }
    }
  }
  for (std::size_t v0 = 0; v0 < new_node_of_old.size(); ++v0) {
    if (new_node_of_old[v0] >= 0) continue;  // a removed node: the rows of its choices lose it
    for (std::size_t c = 0; c < m; ++c) {
      const std::uint32_t w0 = old.cone_choice[v0 * m + c];
      if (w0 != kNoConeNeighbor && new_node_of_old[w0] >= 0)
        dirty[static_cast<std::size_t>(new_node_of_old[w0])] = 1;
    }
  }

  // 4. Compressed rows: a dirty row is its node's choices and the nodes that
  // chose it, ordered as build_roadmap orders rows; the others are copied.
  // Who chose a dirty row's node u: a carried node keeps its old choices,
  // so it chose u iff it chose u's old node, and then it is in that node's
  // old row (rows are the undirected union of the choices; a new u has no
  // carried chooser). The expanded and new nodes, few, are listed with the
  // dirty nodes they chose. No pass over every choice.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> looked_choices;  // (chosen u, chooser v)
  for (std::size_t v = 0; v < n; ++v) {
    if (how[v] == kCarried) continue;
    for (std::size_t c = 0; c < m; ++c) {
      const std::uint32_t w = choice[v * m + c];
      if (w != kNoConeNeighbor && dirty[w]) looked_choices.emplace_back(w, static_cast<std::uint32_t>(v));
    }
  }
  std::sort(looked_choices.begin(), looked_choices.end());
  auto chose = [&](std::uint32_t v, std::uint32_t u) {
    const std::uint32_t* r = choice.data() + static_cast<std::size_t>(v) * m;
    return std::find(r, r + m, u) != r + m;
  };
  // The dirty rows, flat, in node order (no vector per node).
  std::vector<std::uint32_t> dirty_entries, row;
  impl->offsets.assign(n + 1, 0);
  for (std::size_t u = 0; u < n; ++u) {
    std::size_t len;
    if (dirty[u]) {
      ++rep.rebuilt_rows;
      impl->rebuilt_rows.push_back(static_cast<std::uint32_t>(u));
      row.clear();
      for (std::size_t c = 0; c < m; ++c) {
        if (choice[u * m + c] != kNoConeNeighbor) row.push_back(choice[u * m + c]);
      }
      if (const std::int32_t u0 = old_node_of_new[u]; u0 >= 0) {
        for (std::uint32_t k = old.offsets[static_cast<std::size_t>(u0)];
             k < old.offsets[static_cast<std::size_t>(u0) + 1]; ++k) {
          const std::int32_t v = new_node_of_old[old.targets[k]];
          if (v >= 0 && how[static_cast<std::size_t>(v)] == kCarried &&
              chose(static_cast<std::uint32_t>(v), static_cast<std::uint32_t>(u)))
            row.push_back(static_cast<std::uint32_t>(v));
        }
      }
      auto it = std::lower_bound(looked_choices.begin(), looked_choices.end(),
                                 std::pair<std::uint32_t, std::uint32_t>{static_cast<std::uint32_t>(u), 0});
      for (; it != looked_choices.end() && it->first == u; ++it) row.push_back(it->second);
      std::sort(row.begin(), row.end());
      row.erase(std::unique(row.begin(), row.end()), row.end());
      order_adjacency_row(locs1[impl->node_location[u]], impl->node_point, row);
      len = row.size();
      dirty_entries.insert(dirty_entries.end(), row.begin(), row.end());
    } else {
      const auto u0 = static_cast<std::size_t>(old_node_of_new[u]);
      len = old.offsets[u0 + 1] - old.offsets[u0];
    }
    impl->offsets[u + 1] = impl->offsets[u] + static_cast<std::uint32_t>(len);
  }
  const std::size_t entries = impl->offsets[n];
  size_adjacency(impl.get(), entries, false);
  copy_kept_rows(old, new_node_of_old, old_node_of_new, dirty, false, impl.get());
  std::size_t at = 0;  // (rebuilt_rows lists the dirty rows in node order)
  for (const std::uint32_t u : impl->rebuilt_rows) {
    const std::uint32_t b = impl->offsets[u], len = impl->offsets[u + 1] - b;
    for (std::uint32_t k = 0; k < len; ++k) {
      const std::uint32_t v = dirty_entries[at + k];
      impl->targets[b + k] = v;
      impl->lengths[b + k] = world_distance(impl->node_point[u], impl->node_point[v]);
    }
    at += len;
  }
  finish_carried_roadmap(std::move(impl), std::move(space), t0, t_rows, rep, report, out);
  return Status::success();
}

}  // namespace navcore::detail
