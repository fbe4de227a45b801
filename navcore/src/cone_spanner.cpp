// cone_spanner.cpp: Θ- and Yao-graphs of a bare point set.
//
// Convention and tie-breaks: navcore/cone_spanner.h. They follow CGAL 5.5's
// Cone_spanners_2 package, read in CGAL/cgal: Construct_theta_graph_2.h (one
// sweep per cone: sort by the ccw boundary's order, insert into a tree keyed by
// the cw boundary's order, take minAbove by the order of cw90(bisector)),
// Construct_yao_graph_2.h (same sweep, std::min_element by Euclidean distance
// over the points above in the cw boundary's order, so ties go to the first of
// them) and Cone_spanners_2/Less_by_direction_2.h (the order of a direction D:
// signed distance to the line along D, ties by the line along cw90(D), which
// puts the cw boundary inside a cone and the ccw boundary outside).
//
// Sweep for cone i (Narasimhan & Smid, Geometric Spanner Networks, §4.1.2),
// with u = cone i's cw boundary, w = its ccw boundary, and the orders
//   A = order by u:  q after p  <=>  cross(u, q - p) > 0, or = 0 and dot(u, q - p) > 0
//   B = order by w:  q before p <=> cross(w, q - p) < 0, or = 0 and dot(w, q - p) < 0
// q lies in cone i of p exactly when q is after p in A and before p in B (for
// M >= 3 the only extra direction the B test lets in, -w, fails the A test;
// for M = 2, w = -u and both tests are the same half-plane). Visiting the
// points in B order, the points already visited are those before p in B, and
// p's Θ-neighbour is the one of them after p in A with the smallest rank in
// the Θ order. A and B are fixed orders of the whole set, so they are computed
// once as ranks (each boundary order serves two consecutive cones), and the
// query "minimum Θ rank among visited points with A rank above p's" is a
// prefix minimum in a Fenwick tree indexed by reversed A rank: O(log n) per
// point, integers only.
//
// Yao: the Yao-neighbour lies in the same cone as the Θ-neighbour, so an empty
// Θ cone is an empty Yao cone, and otherwise the Θ-neighbour's distance bounds
// the search. A k-d tree over the points is searched per (point, cone) within
// that bound; boxes are pruned by distance and by the cone's two half-planes
// with conservative double tests (they only skip boxes that certainly hold no
// candidate), and every candidate is decided exactly: cone membership by the
// A and B ranks, distance by int128 squared length, ties by A rank.
#include "navcore/cone_spanner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "cone_exact.h"

namespace navcore {
namespace {

using detail::compare_by;
using detail::ConeDirection;
using detail::ConeFrame;
using detail::i128;
using detail::i64;
using detail::IPoint;

constexpr std::uint32_t kNone = kNoConeNeighbor;

/// Snaps and validates the input. On success `pts` holds the points relative
/// to the centre of their bounding box (an exact integer translation, so
/// every direction and distance is unchanged), |coordinate| <= 2^61.
Status snap_points(std::span<const Vec2> points, std::vector<IPoint>* pts) {
  if (points.size() >= kNone) return Status::invalid("too many points: at most 4294967294 are accepted");
  pts->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return Status::invalid("point " + std::to_string(i) + ": coordinate is not finite");
    if (std::fabs(p.x) > kMaxCoordinate || std::fabs(p.y) > kMaxCoordinate)
      return Status::invalid("point " + std::to_string(i) + ": |coordinate| exceeds 1e9");
    (*pts)[i] = detail::to_fixed(p);
  }
  std::vector<std::uint32_t> by_xy(points.size());
  for (std::uint32_t i = 0; i < by_xy.size(); ++i) by_xy[i] = i;
  std::sort(by_xy.begin(), by_xy.end(), [&](std::uint32_t a, std::uint32_t b) {
    const IPoint &pa = (*pts)[a], &pb = (*pts)[b];
    return pa < pb || (pa == pb && a < b);
  });
  for (std::size_t r = 1; r < by_xy.size(); ++r) {
    if ((*pts)[by_xy[r - 1]] == (*pts)[by_xy[r]])
      return Status::invalid("points " + std::to_string(by_xy[r - 1]) + " and " + std::to_string(by_xy[r]) +
                             " coincide (after snapping to the 2^-31 grid)");
  }
  if (pts->empty()) return Status::success();
  i64 minx = (*pts)[0].x, maxx = minx, miny = (*pts)[0].y, maxy = miny;
  for (const IPoint& p : *pts) {
    minx = std::min(minx, p.x), maxx = std::max(maxx, p.x);
    miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
  }
  const i64 cx = minx + (maxx - minx) / 2, cy = miny + (maxy - miny) / 2;
  for (IPoint& p : *pts) p = {p.x - cx, p.y - cy};
  return Status::success();
}

Status check_cones(int cones) {
  if (cones < 2 || cones > kMaxCones)
    return Status::invalid("cones must be in [2, " + std::to_string(kMaxCones) + "] (got " +
                           std::to_string(cones) + ")");
  return Status::success();
}

/// Scratch buffers of the sorts, sized once per build.
struct SortScratch {
  struct Rec {
    std::uint64_t key;
    std::uint32_t idx;
  };
  static constexpr unsigned kDigitBits = 14;
  explicit SortScratch(std::size_t n)
      : a(n, Rec{0, 0}), b(n, Rec{0, 0}), approx(n, 0.0), count(std::size_t{1} << kDigitBits, 0) {}
  std::vector<Rec> a, b;             // ping-pong buffers of the radix sort
  std::vector<double> approx;        // double key of each point (irrational directions)
  std::vector<std::uint32_t> count;  // digit histogram
};

/// Stable LSD radix sort of scratch->a[0..n) by key, keys in [0, max_key];
/// only as many 14-bit digits as max_key needs. The result is in scratch->a.
void radix_sort(SortScratch* sc, std::size_t n, std::uint64_t max_key) {
  if (n < 512) {
    // Small inputs: clearing the 2^14-entry histogram would dominate.
    std::stable_sort(sc->a.begin(), sc->a.begin() + static_cast<std::ptrdiff_t>(n),
                     [](const SortScratch::Rec& x, const SortScratch::Rec& y) { return x.key < y.key; });
    return;
  }
  constexpr std::uint64_t mask = (std::uint64_t{1} << SortScratch::kDigitBits) - 1;
  SortScratch::Rec* src = sc->a.data();
  SortScratch::Rec* dst = sc->b.data();
  for (unsigned shift = 0; shift < 64 && (max_key >> shift) != 0; shift += SortScratch::kDigitBits) {
    std::fill(sc->count.begin(), sc->count.end(), 0u);
    for (std::size_t j = 0; j < n; ++j) ++sc->count[(src[j].key >> shift) & mask];
    std::uint32_t sum = 0;
    for (std::uint32_t& c : sc->count) {
      const std::uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (std::size_t j = 0; j < n; ++j) dst[sc->count[(src[j].key >> shift) & mask]++] = src[j];
    std::swap(src, dst);
  }
  if (src != sc->a.data()) std::copy(src, src + n, sc->a.data());
}

/// Radix keys of an exact integer form: v - min, so that only the digits the
/// spread needs are sorted.
void load_exact_keys(const ConeDirection& e, std::span<const IPoint> pts, SortScratch* sc,
                     std::uint64_t* max_key) {
  const std::size_t n = pts.size();
  i64 lo = 0, hi = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t q = sc->a[j].idx;
    // |x|, |y| <= 2^61, so the form stays below 2^62 in magnitude.
    const i64 v = e.ex * pts[q].x + e.ey * pts[q].y;
    lo = j == 0 ? v : std::min(lo, v), hi = j == 0 ? v : std::max(hi, v);
    sc->a[j].key = static_cast<std::uint64_t>(v);
  }
  for (std::size_t j = 0; j < n; ++j) sc->a[j].key -= static_cast<std::uint64_t>(lo);
  *max_key = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo);
}

/// Writes the points in the order compare_by(e1, e2) (a total order of
/// distinct points) into `order`.
///
/// e1 at a multiple of 45°: both keys are exact integer linear forms, sorted
/// by e2's then (stably) by e1's. Otherwise the key is k(q) = dot(e1, q) in
/// double, whose error is below 5·2^-53·(|qx| + |qy|) <= 2^-50.6·S (S = `extent`
/// = max |qx| + |qy|), so keys more than 2^-49.6·S apart are in the right
/// order. The radix key is floor((k + S)·2^53 / S), monotone in k, which
/// merges keys less than S·2^-53 apart; after sorting by it, consecutive
/// elements whose double keys are more than `tolerance` = 2^-48·S apart
/// (or out of order) are certainly ordered, and each maximal run of closer
/// neighbours is re-sorted exactly. (Across a run boundary two elements'
/// keys differ by more than tolerance - 2·S·2^-53 > 2^-49.6·S.)
void order_by(const ConeDirection& e1, const ConeDirection& e2, std::span<const IPoint> pts, double extent,
              SortScratch* sc, std::uint32_t* order) {
  const std::size_t n = pts.size();
  for (std::size_t j = 0; j < n; ++j) sc->a[j].idx = static_cast<std::uint32_t>(j);
  std::uint64_t max_key = 0;
  if (e1.exact) {
    load_exact_keys(e2, pts, sc, &max_key);
    radix_sort(sc, n, max_key);
    load_exact_keys(e1, pts, sc, &max_key);
    radix_sort(sc, n, max_key);
    for (std::size_t j = 0; j < n; ++j) order[j] = sc->a[j].idx;
    return;
  }
  const double scale = 0x1p53 / extent;
  for (std::size_t j = 0; j < n; ++j) {
    const double k = static_cast<double>(pts[j].x) * e1.c + static_cast<double>(pts[j].y) * e1.s;
    sc->approx[j] = k;
    // k + S lies in [0, 2S] up to rounding; clamp so the conversion is defined.
    const double r = std::clamp((k + extent) * scale, 0.0, 0x1p54);
    sc->a[j].key = static_cast<std::uint64_t>(r);
  }
  radix_sort(sc, n, std::uint64_t{1} << 54);
  const double tolerance = extent * 0x1p-48;
  const auto exact_less = [&](const SortScratch::Rec& a, const SortScratch::Rec& b) {
    return compare_by(e1, e2, pts[a.idx], pts[b.idx]) < 0;
  };
  SortScratch::Rec* v = sc->a.data();
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin + 1;
    while (end < n && sc->approx[v[end].idx] - sc->approx[v[end - 1].idx] <= tolerance) ++end;
    if (end - begin > 1) std::sort(v + begin, v + end, exact_less);
    begin = end;
  }
  for (std::size_t j = 0; j < n; ++j) order[j] = v[j].idx;
}

/// Fenwick tree of prefix minima over positions 0..n-1 (values only decrease).
class PrefixMin {
 public:
  explicit PrefixMin(std::size_t n) : tree_(n + 1, kNone) {}
  void reset() { std::fill(tree_.begin(), tree_.end(), kNone); }
  void lower(std::size_t pos, std::uint32_t value) {
    for (std::size_t j = pos + 1; j < tree_.size(); j += j & (~j + 1)) tree_[j] = std::min(tree_[j], value);
  }
  /// Minimum over positions [0, len).
  std::uint32_t query(std::size_t len) const {
    std::uint32_t r = kNone;
    for (std::size_t j = len; j > 0; j -= j & (~j + 1)) r = std::min(r, tree_[j]);
    return r;
  }

 private:
  std::vector<std::uint32_t> tree_;
};

/// A k-d tree over the (centred) points for the Yao searches: median splits,
/// leaves of at most kLeafSize points stored contiguously, parent links, and
/// per node its split cell (the closed region its ancestors' splits leave it:
/// every point outside the node's subtree lies outside the cell's interior).
class KdTree {
 public:
  static constexpr std::uint32_t kLeafSize = 8;
  struct Node {
    i64 minx, miny, maxx, maxy;  // bounding box of the node's points
    std::uint32_t begin, end;    // the node's points are positions [begin, end)
    std::uint32_t left, right;   // children, or kNone for a leaf
    std::uint32_t parent;        // kNone for the root
    bool split_x;                // children split by x (else by y)
  };
  /// A closed axis-parallel cell; a side without a bound is open to infinity.
  struct Cell {
    i64 lo[2] = {0, 0}, hi[2] = {0, 0};
    bool has_lo[2] = {false, false}, has_hi[2] = {false, false};
  };

  explicit KdTree(std::span<const IPoint> pts) {
    std::vector<std::uint32_t> ids(pts.size());
    for (std::uint32_t j = 0; j < ids.size(); ++j) ids[j] = j;
    nodes_.reserve(2 * (pts.size() / kLeafSize + 1) + 1);
    cells_.reserve(nodes_.capacity());
    leaf_of_.assign(pts.size(), kNone);
    if (!ids.empty()) build(pts, ids, 0, static_cast<std::uint32_t>(ids.size()), kNone, Cell{});
    x_.resize(ids.size()), y_.resize(ids.size()), id_ = ids;
    for (std::size_t j = 0; j < ids.size(); ++j) x_[j] = pts[ids[j]].x, y_[j] = pts[ids[j]].y;
  }

  /// Renumbers the points in leaf order (spatially coherent, which keeps the
  /// Yao searches' memory accesses local): returns the old index of each new
  /// one; afterwards a point's index is its position in the tree.
  std::vector<std::uint32_t> renumber() {
    std::vector<std::uint32_t> old = id_;
    for (std::uint32_t j = 0; j < id_.size(); ++j) id_[j] = j;
    return old;
  }

  const Node& node(std::uint32_t k) const { return nodes_[k]; }
  const Cell& cell(std::uint32_t k) const { return cells_[k]; }
  /// After renumber(): the leaf holding point j.
  std::uint32_t leaf_of(std::uint32_t j) const { return leaf_of_[j]; }
  i64 x(std::uint32_t j) const { return x_[j]; }
  i64 y(std::uint32_t j) const { return y_[j]; }

 private:
  // Recursion depth is the tree height, at most 32 (median splits).
  std::uint32_t build(std::span<const IPoint> pts, std::vector<std::uint32_t>& ids, std::uint32_t begin,
                      std::uint32_t end, std::uint32_t parent, const Cell& cell) {
    const std::uint32_t me = static_cast<std::uint32_t>(nodes_.size());
    const IPoint first = pts[ids[begin]];
    Node node{first.x, first.y, first.x, first.y, begin, end, kNone, kNone, parent, false};
    for (std::uint32_t j = begin; j < end; ++j) {
      const IPoint& p = pts[ids[j]];
      node.minx = std::min(node.minx, p.x), node.maxx = std::max(node.maxx, p.x);
      node.miny = std::min(node.miny, p.y), node.maxy = std::max(node.maxy, p.y);
    }
    nodes_.push_back(node);
    cells_.push_back(cell);
    if (end - begin <= kLeafSize) {
      for (std::uint32_t j = begin; j < end; ++j) leaf_of_[j] = me;
      return me;
    }
    const bool split_x = (node.maxx - node.minx) >= (node.maxy - node.miny);
    nodes_[me].split_x = split_x;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return split_x ? pts[a].x < pts[b].x : pts[a].y < pts[b].y;
                     });
    // Points before mid have coordinate <= s, points from mid on >= s.
    const int d = split_x ? 0 : 1;
    const i64 split = split_x ? pts[ids[mid]].x : pts[ids[mid]].y;
    Cell lower = cell, upper = cell;
    lower.hi[d] = split, lower.has_hi[d] = true;
    upper.lo[d] = split, upper.has_lo[d] = true;
    const std::uint32_t l = build(pts, ids, begin, mid, me, lower);
    const std::uint32_t r = build(pts, ids, mid, end, me, upper);
    nodes_[me].left = l;
    nodes_[me].right = r;
    return me;
  }

  std::vector<Node> nodes_;
  std::vector<Cell> cells_;
  std::vector<std::uint32_t> leaf_of_;
  std::vector<i64> x_, y_;
  std::vector<std::uint32_t> id_;
};

/// Everything one cone's Yao searches read.
struct YaoCone {
  const std::uint32_t* rank_a;  // rank in the order of the cw boundary u
  const std::uint32_t* rank_b;  // rank in the order of the ccw boundary w
  double nux, nuy;              // ccw90(u): inside the cone dot(nu, d) >= 0
  double nwx, nwy;              // ccw90(w): inside the cone dot(nw, d) <= 0 (M >= 3)
  bool half_plane;              // M = 2: only the u test applies
};

/// One Yao search: p's nearest point in one cone, starting from its
/// Θ-neighbour t (in the cone, so its distance bounds the answer).
class YaoSearch {
 public:
  YaoSearch(const KdTree& tree, const YaoCone& cone, std::uint32_t p, std::uint32_t t)
      : tree_(tree),
        cone_(cone),
        p_(p),
        px_(tree.x(p)),
        py_(tree.y(p)),
        ra_(cone.rank_a[p]),
        rb_(cone.rank_b[p]) {
    best_ = t;
    const i64 dx = tree.x(t) - px_, dy = tree.y(t) - py_;
    set_best(t, static_cast<i128>(dx) * dx + static_cast<i128>(dy) * dy);
  }

  /// Bottom-up: scan p's leaf, then climb, searching each sibling subtree,
  /// until the disk of the current best radius lies strictly inside a node's
  /// split cell (every point outside that subtree is then strictly farther).
  std::uint32_t run() {
    std::uint32_t k = tree_.leaf_of(p_);
    scan_leaf(tree_.node(k));
    while (!disk_inside(tree_.cell(k))) {
      const std::uint32_t parent = tree_.node(k).parent;
      if (parent == kNone) break;
      const KdTree::Node& pn = tree_.node(parent);
      search_subtree(pn.left == k ? pn.right : pn.left);
      k = parent;
    }
    return best_;
  }

 private:
  void set_best(std::uint32_t q, i128 d2) {
    best_ = q;
    best_d2_ = d2;
    // A box is skipped by distance only when its computed minimum squared
    // distance (relative error < 2^-50) exceeds the bound inflated by 2^-40.
    bound_ = static_cast<double>(d2) * (1.0 + 0x1p-40);
  }

  bool disk_inside(const KdTree::Cell& c) const {
    const i64 p[2] = {px_, py_};
    for (int d = 0; d < 2; ++d) {
      // p lies in the closed cell, so these differences are >= 0 (and below 2^62).
      if (c.has_lo[d]) {
        const i64 g = p[d] - c.lo[d];
        if (g <= 0 || static_cast<i128>(g) * g <= best_d2_) return false;
      }
      if (c.has_hi[d]) {
        const i64 g = c.hi[d] - p[d];
        if (g <= 0 || static_cast<i128>(g) * g <= best_d2_) return false;
      }
    }
    return true;
  }

  void scan_leaf(const KdTree::Node& nd) {
    for (std::uint32_t q = nd.begin; q < nd.end; ++q) {
      // In the cone exactly when after p in A and before p in B (p itself fails).
      if (cone_.rank_a[q] <= ra_ || cone_.rank_b[q] >= rb_) continue;
      const i64 ex = tree_.x(q) - px_, ey = tree_.y(q) - py_;
      const i128 d2 = static_cast<i128>(ex) * ex + static_cast<i128>(ey) * ey;
      // Nearer, or as near and first in A (CGAL's min_element over the A order).
      if (d2 < best_d2_ || (d2 == best_d2_ && cone_.rank_a[q] < cone_.rank_a[best_])) set_best(q, d2);
    }
  }

  /// False when the box certainly holds no candidate (conservative double tests).
  bool may_hold(const KdTree::Node& nd) const {
    // Box corners relative to p: exact int64 differences (|.| <= 2^62).
    const i64 dx0 = nd.minx - px_, dx1 = nd.maxx - px_, dy0 = nd.miny - py_, dy1 = nd.maxy - py_;
    const double fx0 = static_cast<double>(dx0), fx1 = static_cast<double>(dx1);
    const double fy0 = static_cast<double>(dy0), fy1 = static_cast<double>(dy1);
    const double gx = dx0 > 0 ? fx0 : dx1 < 0 ? -fx1 : 0.0;
    const double gy = dy0 > 0 ? fy0 : dy1 < 0 ? -fy1 : 0.0;
    if (gx * gx + gy * gy > bound_) return false;
    // Half-plane tests: a linear form's extremes over a box are at corners.
    // Computed values err by less than 2^-50·(|dx| + |dy|); skip only beyond 2^-46 of that.
    const double tol =
        (std::max(std::fabs(fx0), std::fabs(fx1)) + std::max(std::fabs(fy0), std::fabs(fy1))) * 0x1p-46;
    const double max_u =
        std::max(cone_.nux * fx0, cone_.nux * fx1) + std::max(cone_.nuy * fy0, cone_.nuy * fy1);
    if (max_u < -tol) return false;
    if (!cone_.half_plane) {
      const double min_w =
          std::min(cone_.nwx * fx0, cone_.nwx * fx1) + std::min(cone_.nwy * fy0, cone_.nwy * fy1);
      if (min_w > tol) return false;
    }
    return true;
  }

  /// Depth-first, the child on p's side of the split first. The height is at
  /// most 32, so the stack never holds more than 33 entries.
  void search_subtree(std::uint32_t root) {
    std::array<std::uint32_t, 80> stack;
    std::size_t top = 0;
    stack[top++] = root;
    while (top > 0) {
      const KdTree::Node& nd = tree_.node(stack[--top]);
      if (!may_hold(nd)) continue;
      if (nd.left == kNone) {
        scan_leaf(nd);
        continue;
      }
      const KdTree::Node& l = tree_.node(nd.left);
      const bool left_first = nd.split_x ? px_ <= l.maxx : py_ <= l.maxy;
      stack[top++] = left_first ? nd.right : nd.left;
      stack[top++] = left_first ? nd.left : nd.right;
    }
  }

  const KdTree& tree_;
  const YaoCone& cone_;
  const std::uint32_t p_;
  const i64 px_, py_;
  const std::uint32_t ra_, rb_;
  std::uint32_t best_ = kNone;
  i128 best_d2_ = 0;
  double bound_ = 0.0;
};

/// Directed neighbours on validated, centred points: Θ, or Yao when `tree`
/// (over the same points) is given.
void sweep_cones(std::span<const IPoint> pts, int cones, const KdTree* tree,
                 std::vector<std::uint32_t>* out) {
  const std::size_t n = pts.size();
  const std::size_t m = static_cast<std::size_t>(cones);
  out->assign(n * m, kNone);
  if (n < 2) return;
  const ConeFrame frame(cones);
  double extent = 0.0;  // S = max |x| + |y|
  for (const IPoint& p : pts)
    extent = std::max(extent, std::fabs(static_cast<double>(p.x)) + std::fabs(static_cast<double>(p.y)));
  SortScratch scratch(n);
  std::vector<std::uint32_t> order_first(n), order_a(n), order_b(n), theta_inv(n);
  std::vector<std::uint32_t> rank_a(n), rank_b(n), theta_rank(n);
  PrefixMin fenwick(n);

  order_by(frame.boundary_normal(0), frame.boundary(0), pts, extent, &scratch, order_first.data());
  std::copy(order_first.begin(), order_first.end(), order_a.begin());
  for (int i = 0; i < cones; ++i) {
    const int next = (i + 1) % cones;
    // order_a: by cone i's cw boundary; order_b: by its ccw boundary (= cone i+1's cw boundary).
    if (next == 0)
      std::copy(order_first.begin(), order_first.end(), order_b.begin());
    else
      order_by(frame.boundary_normal(next), frame.boundary(next), pts, extent, &scratch, order_b.data());
    for (std::uint32_t r = 0; r < n; ++r) rank_a[order_a[r]] = r, rank_b[order_b[r]] = r;
    order_by(frame.bisector(i), frame.bisector_cw(i), pts, extent, &scratch, theta_inv.data());
    for (std::uint32_t r = 0; r < n; ++r) theta_rank[theta_inv[r]] = r;

    // Sweep in B order; Fenwick position of q is n-1-rank_a[q], so positions
    // below p's are exactly the points after p in A.
    fenwick.reset();
    for (std::size_t r = 0; r < n; ++r) {
      const std::uint32_t p = order_b[r];
      const std::size_t pos = n - 1 - rank_a[p];
      const std::uint32_t best = fenwick.query(pos);
      (*out)[p * m + static_cast<std::size_t>(i)] = best == kNone ? kNone : theta_inv[best];
      fenwick.lower(pos, theta_rank[p]);
    }

    if (tree != nullptr) {
      const ConeDirection& nu = frame.boundary_normal(i);
      const ConeDirection& nw = frame.boundary_normal(next);
      const YaoCone cone{rank_a.data(), rank_b.data(), nu.c, nu.s, nw.c, nw.s, cones == 2};
      for (std::uint32_t p = 0; p < n; ++p) {
        std::uint32_t& slot = (*out)[p * m + static_cast<std::size_t>(i)];
        if (slot != kNone) slot = YaoSearch(*tree, cone, p, slot).run();
      }
    }
    std::swap(order_a, order_b);
  }
}

void build_neighbors(std::span<const IPoint> pts, int cones, GraphKind kind,
                     std::vector<std::uint32_t>* out) {
  const std::size_t n = pts.size(), m = static_cast<std::size_t>(cones);
  if (kind != GraphKind::yao || n < 2) return sweep_cones(pts, cones, nullptr, out);
  // Yao works on the points renumbered in k-d tree leaf order; every decision
  // is geometric (no index tie-breaks), so renumbering changes nothing but speed.
  KdTree tree(pts);
  const std::vector<std::uint32_t> old = tree.renumber();
  std::vector<IPoint> spatial(n);
  for (std::size_t j = 0; j < n; ++j) spatial[j] = pts[old[j]];
  std::vector<std::uint32_t> local;
  sweep_cones(spatial, cones, &tree, &local);
  out->assign(n * m, kNone);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < m; ++i)
      if (const std::uint32_t q = local[j * m + i]; q != kNone) (*out)[old[j] * m + i] = old[q];
}

Status edges_from(std::span<const Vec2> points, int cones, GraphKind kind,
                  std::vector<std::pair<std::uint32_t, std::uint32_t>>* edges) {
  if (edges == nullptr) return Status::invalid("edges output is null");
  std::vector<std::uint32_t> nb;
  if (Status s = cone_neighbors(points, cones, kind, &nb); !s) return s;
  const std::size_t n = points.size(), m = static_cast<std::size_t>(cones);
  // Bucket each directed edge by its smaller end (counting sort), then sort
  // and deduplicate the small buckets.
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t i = 0; i < m; ++i)
      if (const std::uint32_t q = nb[p * m + i]; q != kNone) ++start[std::min<std::size_t>(p, q) + 1];
  for (std::size_t p = 0; p < n; ++p) start[p + 1] += start[p];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1), other(start[n]);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t i = 0; i < m; ++i)
      if (const std::uint32_t q = nb[p * m + i]; q != kNone) {
        const std::size_t lo = std::min<std::size_t>(p, q);
        other[fill[lo]++] = static_cast<std::uint32_t>(std::max<std::size_t>(p, q));
      }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> result;
  result.reserve(other.size());
  for (std::size_t a = 0; a < n; ++a) {
    const auto b = other.begin() + start[a], e = other.begin() + start[a + 1];
    std::sort(b, e);
    for (auto it = b; it != e; ++it)
      if (it == b || *it != *(it - 1)) result.emplace_back(static_cast<std::uint32_t>(a), *it);
  }
  *edges = std::move(result);
  return Status::success();
}

}  // namespace

Status cone_neighbors(std::span<const Vec2> points, int cones, GraphKind kind,
                      std::vector<std::uint32_t>* out) {
  if (out == nullptr) return Status::invalid("neighbour output is null");
  if (kind != GraphKind::theta && kind != GraphKind::yao)
    return Status::invalid("cone_neighbors: kind must be theta or yao");
  if (Status s = check_cones(cones); !s) return s;
  std::vector<IPoint> pts;
  if (Status s = snap_points(points, &pts); !s) return s;
  build_neighbors(pts, cones, kind, out);
  return Status::success();
}

Status theta_graph_edges(std::span<const Vec2> points, int cones,
                         std::vector<std::pair<std::uint32_t, std::uint32_t>>* edges) {
  return edges_from(points, cones, GraphKind::theta, edges);
}

Status yao_graph_edges(std::span<const Vec2> points, int cones,
                       std::vector<std::pair<std::uint32_t, std::uint32_t>>* edges) {
  return edges_from(points, cones, GraphKind::yao, edges);
}

int cone_of(Vec2 apex, Vec2 q, int cones) {
  if (cones < 2 || cones > kMaxCones) return -1;
  for (double v : {apex.x, apex.y, q.x, q.y})
    if (!std::isfinite(v) || std::fabs(v) > kMaxCoordinate) return -1;
  const IPoint a = detail::to_fixed(apex), b = detail::to_fixed(q);
  // The frame (4M directions with 256-bit constants) is kept per thread for
  // repeated calls with the same M.
  thread_local std::optional<ConeFrame> frame;
  if (!frame || frame->cones() != cones) frame.emplace(cones);
  // Differences of snapped coordinates stay below 2^62.
  return frame->cone_of(b.x - a.x, b.y - a.y);
}

double spanner_stretch_bound(int cones) {
  if (cones < 7) return std::numeric_limits<double>::infinity();
  return 1.0 / (1.0 - 2.0 * std::sin(std::numbers::pi / cones));
}

}  // namespace navcore
