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
  struct Approx {
    double key;
    std::uint32_t idx;
  };
  struct Exact {
    i64 k1, k2;
    std::uint32_t idx;
  };
  std::vector<Approx> approx;
  std::vector<Exact> exact;
};

/// Writes the points in the order compare_by(e1, e2) (a total order of
/// distinct points) into `order`.
///
/// e1 at a multiple of 45°: both keys are exact integer linear forms. Otherwise
/// the points are sorted by dot(e1, q) in double, whose error is below
/// 5·2^-53·(|qx| + |qy|) <= 2^-50·S (S = max |qx| + |qy|); two keys more than
/// `tolerance` = 2^-48·S apart are therefore in the right order, and each
/// maximal run of neighbours closer than that is re-sorted exactly.
void order_by(const ConeDirection& e1, const ConeDirection& e2, std::span<const IPoint> pts, double tolerance,
              SortScratch* scratch, std::uint32_t* order) {
  const std::size_t n = pts.size();
  if (e1.exact) {
    auto& v = scratch->exact;
    for (std::size_t j = 0; j < n; ++j) {
      // |x|, |y| <= 2^61, so each form stays below 2^62 in magnitude.
      v[j] = {e1.ex * pts[j].x + e1.ey * pts[j].y, e2.ex * pts[j].x + e2.ey * pts[j].y,
              static_cast<std::uint32_t>(j)};
    }
    std::sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n),
              [](const SortScratch::Exact& a, const SortScratch::Exact& b) {
                return a.k1 < b.k1 || (a.k1 == b.k1 && a.k2 < b.k2);
              });
    for (std::size_t j = 0; j < n; ++j) order[j] = v[j].idx;
    return;
  }
  auto& v = scratch->approx;
  for (std::size_t j = 0; j < n; ++j)
    v[j] = {static_cast<double>(pts[j].x) * e1.c + static_cast<double>(pts[j].y) * e1.s,
            static_cast<std::uint32_t>(j)};
  std::sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n),
            [](const SortScratch::Approx& a, const SortScratch::Approx& b) { return a.key < b.key; });
  const auto exact_less = [&](const SortScratch::Approx& a, const SortScratch::Approx& b) {
    const int c = compare_by(e1, e2, pts[a.idx], pts[b.idx]);
    return c < 0;
  };
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin + 1;
    while (end < n && v[end].key - v[end - 1].key <= tolerance) ++end;
    if (end - begin > 1)
      std::sort(v.begin() + static_cast<std::ptrdiff_t>(begin), v.begin() + static_cast<std::ptrdiff_t>(end),
                exact_less);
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

/// A k-d tree over the (centred) points, leaves of at most kLeafSize points
/// stored contiguously for the Yao searches.
class KdTree {
 public:
  static constexpr std::uint32_t kLeafSize = 8;
  struct Node {
    i64 minx, miny, maxx, maxy;  // bounding box of the node's points
    std::uint32_t begin, end;    // the node's points: x_[begin..end) ...
    std::uint32_t left, right;   // children, or kNone for a leaf
    bool split_x;                // children split by x (else by y)
  };

  explicit KdTree(std::span<const IPoint> pts) {
    std::vector<std::uint32_t> ids(pts.size());
    for (std::uint32_t j = 0; j < ids.size(); ++j) ids[j] = j;
    nodes_.reserve(2 * (pts.size() / kLeafSize + 1) + 1);
    if (!ids.empty()) build(pts, ids, 0, static_cast<std::uint32_t>(ids.size()));
    x_.resize(ids.size()), y_.resize(ids.size()), id_ = ids;
    for (std::size_t j = 0; j < ids.size(); ++j) x_[j] = pts[ids[j]].x, y_[j] = pts[ids[j]].y;
  }

  const std::vector<Node>& nodes() const { return nodes_; }
  i64 x(std::uint32_t j) const { return x_[j]; }
  i64 y(std::uint32_t j) const { return y_[j]; }
  std::uint32_t id(std::uint32_t j) const { return id_[j]; }

 private:
  // Recursion depth is the tree height, at most 32 (median splits).
  std::uint32_t build(std::span<const IPoint> pts, std::vector<std::uint32_t>& ids, std::uint32_t begin,
                      std::uint32_t end) {
    const std::uint32_t me = static_cast<std::uint32_t>(nodes_.size());
    Node node{pts[ids[begin]].x,
              pts[ids[begin]].y,
              pts[ids[begin]].x,
              pts[ids[begin]].y,
              begin,
              end,
              kNone,
              kNone,
              false};
    for (std::uint32_t j = begin; j < end; ++j) {
      const IPoint& p = pts[ids[j]];
      node.minx = std::min(node.minx, p.x), node.maxx = std::max(node.maxx, p.x);
      node.miny = std::min(node.miny, p.y), node.maxy = std::max(node.maxy, p.y);
    }
    nodes_.push_back(node);
    if (end - begin <= kLeafSize) return me;
    const bool split_x = (node.maxx - node.minx) >= (node.maxy - node.miny);
    nodes_[me].split_x = split_x;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return split_x ? pts[a].x < pts[b].x : pts[a].y < pts[b].y;
                     });
    const std::uint32_t l = build(pts, ids, begin, mid);
    const std::uint32_t r = build(pts, ids, mid, end);
    nodes_[me].left = l;
    nodes_[me].right = r;
    return me;
  }

  std::vector<Node> nodes_;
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

/// Squared length as a double, within a relative 2^-52 of the exact int128.
double approx_d2(i128 v) { return static_cast<double>(v); }

/// Yao-neighbour of p in one cone, given its Θ-neighbour t (in the cone).
std::uint32_t yao_search(const KdTree& tree, std::span<const IPoint> pts, const YaoCone& cone,
                         std::uint32_t p, std::uint32_t t) {
  const IPoint pp = pts[p];
  const std::uint32_t ra = cone.rank_a[p], rb = cone.rank_b[p];
  std::uint32_t best = t;
  i128 best_d2 = detail::dist2(pp, pts[t]);
  // A box is skipped by distance only when its computed minimum squared
  // distance (relative error < 2^-50) exceeds the bound inflated by 2^-40.
  double bound = approx_d2(best_d2) * (1.0 + 0x1p-40);
  const auto& nodes = tree.nodes();
  // Depth-first, nearer child first; the height is at most 32, so the stack
  // never holds more than 33 entries.
  std::array<std::uint32_t, 80> stack;
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const KdTree::Node& nd = nodes[stack[--top]];
    // Box corners relative to p: exact int64 differences (|.| <= 2^62).
    const i64 dx0 = nd.minx - pp.x, dx1 = nd.maxx - pp.x, dy0 = nd.miny - pp.y, dy1 = nd.maxy - pp.y;
    const double gx = dx0 > 0 ? static_cast<double>(dx0) : dx1 < 0 ? static_cast<double>(-dx1) : 0.0;
    const double gy = dy0 > 0 ? static_cast<double>(dy0) : dy1 < 0 ? static_cast<double>(-dy1) : 0.0;
    if (gx * gx + gy * gy > bound) continue;
    {
      // Half-plane tests on the box: a linear form's extremes are at corners.
      // Computed values err by less than 2^-50·(|dx| + |dy|); skip only beyond 2^-46 of that.
      const double fx0 = static_cast<double>(dx0), fx1 = static_cast<double>(dx1);
      const double fy0 = static_cast<double>(dy0), fy1 = static_cast<double>(dy1);
      const double tol =
          (std::max(std::fabs(fx0), std::fabs(fx1)) + std::max(std::fabs(fy0), std::fabs(fy1))) * 0x1p-46;
      const double max_u =
          std::max(cone.nux * fx0, cone.nux * fx1) + std::max(cone.nuy * fy0, cone.nuy * fy1);
      if (max_u < -tol) continue;
      if (!cone.half_plane) {
        const double min_w =
            std::min(cone.nwx * fx0, cone.nwx * fx1) + std::min(cone.nwy * fy0, cone.nwy * fy1);
        if (min_w > tol) continue;
      }
    }
    if (nd.left == kNone) {
      for (std::uint32_t j = nd.begin; j < nd.end; ++j) {
        const std::uint32_t q = tree.id(j);
        // In the cone exactly when after p in A and before p in B (p itself fails).
        if (cone.rank_a[q] <= ra || cone.rank_b[q] >= rb) continue;
        const i64 ex = tree.x(j) - pp.x, ey = tree.y(j) - pp.y;
        const i128 d2 = static_cast<i128>(ex) * ex + static_cast<i128>(ey) * ey;
        if (d2 < best_d2 || (d2 == best_d2 && cone.rank_a[q] < cone.rank_a[best])) {
          best = q;
          best_d2 = d2;
          bound = approx_d2(best_d2) * (1.0 + 0x1p-40);
        }
      }
      continue;
    }
    // The child on p's side of the split is searched first (pushed last).
    const KdTree::Node& l = nodes[nd.left];
    const bool left_first = nd.split_x ? pp.x <= l.maxx : pp.y <= l.maxy;
    stack[top++] = left_first ? nd.right : nd.left;
    stack[top++] = left_first ? nd.left : nd.right;
  }
  return best;
}

/// Directed neighbours on validated, centred points.
void build_neighbors(std::span<const IPoint> pts, int cones, GraphKind kind,
                     std::vector<std::uint32_t>* out) {
  const std::size_t n = pts.size();
  const std::size_t m = static_cast<std::size_t>(cones);
  out->assign(n * m, kNone);
  if (n < 2) return;
  const ConeFrame frame(cones);
  double extent = 0.0;  // S = max |x| + |y|
  for (const IPoint& p : pts)
    extent = std::max(extent, std::fabs(static_cast<double>(p.x)) + std::fabs(static_cast<double>(p.y)));
  const double tolerance = extent * 0x1p-48;

  SortScratch scratch;
  scratch.approx.assign(n, SortScratch::Approx{0.0, 0});
  scratch.exact.assign(n, SortScratch::Exact{0, 0, 0});
  std::vector<std::uint32_t> order_first(n), order_a(n), order_b(n), theta_inv(n);
  std::vector<std::uint32_t> rank_a(n), rank_b(n), theta_rank(n);
  PrefixMin fenwick(n);
  const bool yao = kind == GraphKind::yao;
  std::vector<KdTree> tree_holder;
  if (yao) tree_holder.emplace_back(pts);

  order_by(frame.boundary_normal(0), frame.boundary(0), pts, tolerance, &scratch, order_first.data());
  std::copy(order_first.begin(), order_first.end(), order_a.begin());
  for (int i = 0; i < cones; ++i) {
    const int next = (i + 1) % cones;
    // order_a: by cone i's cw boundary; order_b: by its ccw boundary (= cone i+1's cw boundary).
    if (next == 0)
      std::copy(order_first.begin(), order_first.end(), order_b.begin());
    else
      order_by(frame.boundary_normal(next), frame.boundary(next), pts, tolerance, &scratch, order_b.data());
    for (std::uint32_t r = 0; r < n; ++r) rank_a[order_a[r]] = r, rank_b[order_b[r]] = r;
    order_by(frame.bisector(i), frame.bisector_cw(i), pts, tolerance, &scratch, theta_inv.data());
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

    if (yao) {
      const ConeDirection& nu = frame.boundary_normal(i);
      const ConeDirection& nw = frame.boundary_normal(next);
      const YaoCone cone{rank_a.data(), rank_b.data(), nu.c, nu.s, nw.c, nw.s, cones == 2};
      for (std::uint32_t p = 0; p < n; ++p) {
        std::uint32_t& slot = (*out)[p * m + static_cast<std::size_t>(i)];
        if (slot != kNone) slot = yao_search(tree_holder.front(), pts, cone, p, slot);
      }
    }
    std::swap(order_a, order_b);
  }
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
