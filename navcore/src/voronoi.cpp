// voronoi.cpp: the Voronoi diagram as the dual of the Delaunay triangulation,
// clipped to a box, in a doubly connected edge list.
//
// Topology comes from the triangulation, never from rounded coordinates:
//   * Voronoi vertices are the Delaunay triangles' circumcentres, triangles
//     sharing an edge with incircle == 0 (exactly cocircular) being merged
//     into one vertex, so no zero-length edge exists;
//   * the Voronoi half-edge dual to the Delaunay directed edge a -> b lies on
//     the bisector of ab, runs from the circumcentre of the triangle right of
//     a -> b to that of the triangle left of it (infinity for a ghost), in
//     direction rot90(b - a), and has a's cell on its left;
//   * around a's cell the half-edges follow a's Delaunay neighbours counter-
//     clockwise: next(dual(a->b)) = dual(twin(prev(a->b))) (the next edge out
//     of a), skipping edges to the vertex at infinity and merged edges.
// Clipping decides, once per Voronoi vertex, whether it is in the closed box,
// and once per edge, which part of it is (Liang-Barsky). A cell's clipped
// boundary then follows its own cycle: when a half-edge leaves the box at a
// cut point, the boundary continues along the box counter-clockwise to the
// cut point where the cell's next surviving half-edge enters. These arcs are
// derived per cell, so every cut point starts one arc and ends one, and the
// outer face is the cycle of all arcs reversed; only the box corners are
// placed by comparing positions along the perimeter, one corner to exactly
// one arc. The result is a consistent planar map by construction, for which
// V - E + F = 2 with F = cells + 1 (the outer face).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "delaunay_mesh.h"
#include "robust_predicates.h"

namespace navcore {
namespace {

using detail::kGhost;
using detail::nxt;
using detail::prv;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// One directed Voronoi edge before clipping.
struct DirEdge {
  std::uint32_t site = 0;  ///< the cell on its left
  std::uint32_t twin = 0;
  std::uint32_t next = 0;         ///< next directed edge around the same cell
  std::uint32_t from = kNoIndex;  ///< Voronoi vertex, kNoIndex = at infinity
  std::uint32_t to = kNoIndex;
};

/// The clipped part of a directed edge: from its start to its end.
struct Piece {
  bool present = false;
  std::uint32_t start = kNoIndex;  ///< DCEL vertex
  std::uint32_t end = kNoIndex;
  bool start_is_cut = false;  ///< enters the box at `start`
  bool end_is_cut = false;    ///< leaves the box at `end`
};

Vec2 circumcentre(Vec2 a, Vec2 b, Vec2 c) {
  // Relative to a, in extended precision; the formula solves
  // 2 (b - a) . x = |b - a|^2 and 2 (c - a) . x = |c - a|^2.
  const long double bx = static_cast<long double>(b.x) - a.x, by = static_cast<long double>(b.y) - a.y;
  const long double cx = static_cast<long double>(c.x) - a.x, cy = static_cast<long double>(c.y) - a.y;
  const long double d = 2.0L * (bx * cy - by * cx);
  const long double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const Vec2 r{static_cast<double>(a.x + (cy * b2 - by * c2) / d),
               static_cast<double>(a.y + (bx * c2 - cx * b2) / d)};
  if (std::isfinite(r.x) && std::isfinite(r.y)) return r;
  // Only a triangle too thin for the formula gets here; its centroid keeps
  // the topology (decided elsewhere) with a misplaced vertex.
  return {(a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0};
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::uint32_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

class VoronoiBuilder {
 public:
  VoronoiBuilder(std::span<const Vec2> sites, AxisBox box) : sites_(sites), box_(box) {}

  void run(VoronoiDiagram* out) {
    out->vertices.clear();
    out->half_edges.clear();
    out->face_half_edge.assign(sites_.size() + 1, kNoIndex);
    out->outer_face = static_cast<std::uint32_t>(sites_.size());
    out->box = box_;
    if (sites_.empty()) return;
    if (sites_.size() == 1) {
      whole_box(out);
      return;
    }
    mesh_.build(sites_);
    if (mesh_.collinear) {
      collinear_edges();
    } else {
      dual_edges();
    }
    clip_all();
    assemble(out);
  }

 private:
  // -- the unclipped dual ---------------------------------------------------

  void dual_edges() {
    const std::uint32_t slots = mesh_.triangle_slots();
    UnionFind uf(slots);
    const auto& v = mesh_.v;
    const auto& tw = mesh_.tw;
    for (std::uint32_t h = 0; h < v.size(); ++h) {
      const std::uint32_t g = tw[h];
      if (g < h || mesh_.is_ghost(h / 3) || mesh_.is_ghost(g / 3)) continue;
      if (detail::incircle(sites_[v[h]], sites_[v[nxt(h)]], sites_[v[prv(h)]], sites_[v[prv(g)]]) == 0) {
        uf.unite(h / 3, g / 3);
      }
    }
    // One Voronoi vertex per class of finite triangles.
    std::vector<std::uint32_t> vertex_of(slots, kNoIndex);
    for (std::uint32_t t = 0; t < slots; ++t) {
      if (mesh_.is_ghost(t)) continue;
      const std::uint32_t r = uf.find(t);
      if (vertex_of[r] == kNoIndex) {
        vertex_of[r] = static_cast<std::uint32_t>(vpos_.size());
        vpos_.push_back(circumcentre(sites_[v[3 * r]], sites_[v[3 * r + 1]], sites_[v[3 * r + 2]]));
      }
      vertex_of[t] = vertex_of[r];
    }
    // Directed edges: one per finite half-edge whose two triangles are not
    // merged.
    std::vector<std::uint32_t> dir_of(v.size(), kNoIndex);
    edges_.reserve(v.size());
    for (std::uint32_t h = 0; h < v.size(); ++h) {
      const std::uint32_t a = v[h], b = v[nxt(h)];
      if (a == kGhost || b == kGhost) continue;
      const std::uint32_t left = h / 3, right = tw[h] / 3;
      const std::uint32_t to = mesh_.is_ghost(left) ? kNoIndex : vertex_of[left];
      const std::uint32_t from = mesh_.is_ghost(right) ? kNoIndex : vertex_of[right];
      if (to != kNoIndex && to == from) continue;  // cocircular: merged, zero length
      dir_of[h] = static_cast<std::uint32_t>(edges_.size());
      edges_.push_back({a, 0, 0, from, to});
    }
    for (std::uint32_t h = 0; h < v.size(); ++h) {
      const std::uint32_t id = dir_of[h];
      if (id == kNoIndex) continue;
      edges_[id].twin = dir_of[tw[h]];
      // Next edge out of the same site, counter-clockwise, that is a
      // Voronoi edge. A site of a non-collinear set has at least two.
      std::uint32_t g = tw[prv(h)];
      while (dir_of[g] == kNoIndex) g = tw[prv(g)];
      edges_[id].next = dir_of[g];
    }
  }

  void collinear_edges() {
    // Sites along a line: the cells are slabs between parallel bisectors.
    const auto& line = mesh_.line;
    const std::uint32_t n = static_cast<std::uint32_t>(line.size());
    for (std::uint32_t k = 0; k + 1 < n; ++k) {
      for (int side = 0; side < 2; ++side) {
        edges_.push_back({side == 0 ? line[k] : line[k + 1], 0, 0, kNoIndex, kNoIndex});
      }
    }
    // Edge 2k: line[k] -> line[k+1]; edge 2k + 1: line[k+1] -> line[k].
    for (std::uint32_t k = 0; k + 1 < n; ++k) {
      edges_[2 * k].twin = 2 * k + 1;
      edges_[2 * k + 1].twin = 2 * k;
      // line[k]'s cycle: its edge towards line[k+1], then towards line[k-1].
      edges_[2 * k].next = k > 0 ? 2 * (k - 1) + 1 : 2 * k;
      // line[k+1]'s cycle: towards line[k], then towards line[k+2].
      edges_[2 * k + 1].next = k + 2 < n ? 2 * (k + 1) : 2 * k + 1;
    }
  }

  // -- clipping ---------------------------------------------------------------

  bool in_box(Vec2 p) const {
    return p.x >= box_.min.x && p.x <= box_.max.x && p.y >= box_.min.y && p.y <= box_.max.y;
  }

  /// Perimeter coordinate, counter-clockwise from the lower-left corner.
  double perimeter(Vec2 p, int side) const {
    const double w = box_.max.x - box_.min.x, h = box_.max.y - box_.min.y;
    switch (side) {
      case 0:
        return p.x - box_.min.x;  // bottom
      case 1:
        return w + (p.y - box_.min.y);  // right
      case 2:
        return w + h + (box_.max.x - p.x);  // top
      default:
        return 2 * w + h + (box_.max.y - p.y);  // left
    }
  }

  /// The side nearest to p (used when rounding leaves a cut point's side
  /// undecided: an end classified outside whose rounded position is inside).
  int nearest_side(Vec2 p) const {
    const double d[4] = {std::fabs(p.y - box_.min.y), std::fabs(box_.max.x - p.x),
                         std::fabs(box_.max.y - p.y), std::fabs(p.x - box_.min.x)};
    return static_cast<int>(std::min_element(d, d + 4) - d);
  }

  std::uint32_t add_cut(Vec2 p, int side) {
    // Snap onto the side exactly and clamp along it.
    p.x = std::clamp(p.x, box_.min.x, box_.max.x);
    p.y = std::clamp(p.y, box_.min.y, box_.max.y);
    if (side == 0) p.y = box_.min.y;
    if (side == 1) p.x = box_.max.x;
    if (side == 2) p.y = box_.max.y;
    if (side == 3) p.x = box_.min.x;
    const std::uint32_t id = static_cast<std::uint32_t>(out_vertices_.size());
    out_vertices_.push_back(p);
    cut_s_.resize(out_vertices_.size(), -1.0);
    cut_s_[id] = perimeter(p, side);
    return id;
  }

  void clip_all() {
    // DCEL ids for the Voronoi vertices inside the box.
    vertex_id_.assign(vpos_.size(), kNoIndex);
    for (std::uint32_t i = 0; i < vpos_.size(); ++i) {
      if (in_box(vpos_[i])) {
        vertex_id_[i] = static_cast<std::uint32_t>(out_vertices_.size());
        out_vertices_.push_back(vpos_[i]);
      }
    }
    pieces_.assign(edges_.size(), Piece{});
    for (std::uint32_t i = 0; i < edges_.size(); ++i) {
      const DirEdge& e = edges_[i];
      if (e.twin < i) continue;  // clipped once, with the twin
      clip(i);
      const Piece& p = pieces_[i];
      Piece& q = pieces_[e.twin];
      q.present = p.present;
      q.start = p.end, q.end = p.start;
      q.start_is_cut = p.end_is_cut, q.end_is_cut = p.start_is_cut;
    }
  }

  void clip(std::uint32_t i) {
    const DirEdge& e = edges_[i];
    Piece& piece = pieces_[i];
    // Parametrization base + t * dir over [t0, t1]; for rays and lines dir
    // is rot90(b - a) and the base the sites' midpoint (on the bisector).
    const Vec2 a = sites_[e.site], b = sites_[edges_[e.twin].site];
    Vec2 base{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    Vec2 dir{-(b.y - a.y), b.x - a.x};
    double t0 = -kInfinity, t1 = kInfinity;
    if (e.from != kNoIndex && e.to != kNoIndex) {
      base = vpos_[e.from];
      dir = vpos_[e.to] - vpos_[e.from];
      t0 = 0.0, t1 = 1.0;
    } else if (e.from != kNoIndex) {
      base = vpos_[e.from];
      t0 = 0.0;
    } else if (e.to != kNoIndex) {
      base = vpos_[e.to];
      t1 = 0.0;
    }
    const bool start_in = e.from != kNoIndex && vertex_id_[e.from] != kNoIndex;
    const bool end_in = e.to != kNoIndex && vertex_id_[e.to] != kNoIndex;
    // Liang-Barsky: side k is the half-plane p_k * t <= q_k.
    const double p[4] = {-dir.y, dir.x, dir.y, -dir.x};  // bottom, right, top, left
    const double q[4] = {base.y - box_.min.y, box_.max.x - base.x, box_.max.y - base.y, base.x - box_.min.x};
    double lo = t0, hi = t1;
    int lo_side = -1, hi_side = -1;
    bool empty = false;
    for (int k = 0; k < 4; ++k) {
      if (p[k] == 0.0) {
        if (q[k] < 0.0) empty = true;  // parallel to side k and beyond it
        continue;
      }
      const double r = q[k] / p[k];
      if (p[k] < 0.0) {
        if (r > lo) lo = r, lo_side = k;  // enters across side k at t = r
      } else if (r < hi) {
        hi = r, hi_side = k;  // leaves across side k at t = r
      }
    }
    if (start_in) lo = t0;
    if (end_in) hi = t1;
    if (!start_in && !end_in && (empty || !(lo < hi))) return;  // misses the box
    if (start_in && !end_in) hi = std::max(hi, lo);
    if (end_in && !start_in) lo = std::min(lo, hi);
    piece.present = true;
    if (start_in) {
      piece.start = vertex_id_[e.from];
    } else {
      piece.start = add_cut(base + lo * dir, lo_side < 0 ? nearest_side(base + lo * dir) : lo_side);
      piece.start_is_cut = true;
    }
    if (end_in) {
      piece.end = vertex_id_[e.to];
    } else {
      piece.end = add_cut(base + hi * dir, hi_side < 0 ? nearest_side(base + hi * dir) : hi_side);
      piece.end_is_cut = true;
    }
  }

  // -- assembly ---------------------------------------------------------------

  void whole_box(VoronoiDiagram* out) {
    out->vertices = {box_.min, {box_.max.x, box_.min.y}, box_.max, {box_.min.x, box_.max.y}};
    for (std::uint32_t k = 0; k < 4; ++k) {
      // Inner k: corner k -> k+1 (face 0), outer 4 + k its twin.
      out->half_edges.push_back({k, 4 + k, (k + 1) % 4, (k + 3) % 4, 0, true});
    }
    for (std::uint32_t k = 0; k < 4; ++k) {
      out->half_edges.push_back({(k + 1) % 4, k, 4 + (k + 3) % 4, 4 + (k + 1) % 4, 1, true});
    }
    out->face_half_edge = {0, 4};
  }

  void assemble(VoronoiDiagram* out) {
    auto& he = out->half_edges;
    // Half-edges of the pieces: pieces i and twin(i) are twins.
    std::vector<std::uint32_t> he_of(edges_.size(), kNoIndex);
    for (std::uint32_t i = 0; i < edges_.size(); ++i) {
      if (!pieces_[i].present) continue;
      he_of[i] = static_cast<std::uint32_t>(he.size());
      VoronoiDiagram::HalfEdge x;
      x.origin = pieces_[i].start;
      x.face = edges_[i].site;
      he.push_back(x);
    }
    for (std::uint32_t i = 0; i < edges_.size(); ++i) {
      if (he_of[i] != kNoIndex) he[he_of[i]].twin = he_of[edges_[i].twin];
    }
    // Arcs: for each piece leaving the box at cut u, the next surviving edge
    // of the same cell enters at cut w; the box from u to w belongs to it.
    struct Arc {
      std::uint32_t from_piece, to_piece, u, w;
      std::vector<std::uint32_t> corners;
    };
    std::vector<Arc> arcs;
    std::vector<std::uint32_t> arc_starting(out_vertices_.size(), kNoIndex),
        arc_ending(out_vertices_.size(), kNoIndex);
    for (std::uint32_t i = 0; i < edges_.size(); ++i) {
      const Piece& p = pieces_[i];
      if (!p.present) continue;
      if (!p.end_is_cut) {
        // Ends at a Voronoi vertex inside the box: the cell's next edge starts
        // there and survives (its start is inside the box).
        he[he_of[i]].next = he_of[edges_[i].next];
        continue;
      }
      std::uint32_t j = edges_[i].next;
      while (!pieces_[j].present) j = edges_[j].next;
      arc_starting[p.end] = static_cast<std::uint32_t>(arcs.size());
      arc_ending[pieces_[j].start] = static_cast<std::uint32_t>(arcs.size());
      arcs.push_back({i, j, p.end, pieces_[j].start, {}});
    }
    // Corners: each to the arc starting at the last cut point at or before it
    // along the perimeter (cyclically); a corner with a cut point exactly on
    // it is not needed.
    std::vector<std::uint32_t> cuts;
    for (std::uint32_t x = 0; x < out_vertices_.size(); ++x) {
      if (arc_starting[x] != kNoIndex) cuts.push_back(x);
    }
    std::sort(cuts.begin(), cuts.end(), [&](std::uint32_t a, std::uint32_t b) {
      return cut_s_[a] < cut_s_[b] || (cut_s_[a] == cut_s_[b] && a < b);
    });
    if (cuts.empty()) {
      // Unreachable with two or more sites (a cell boundary always reaches the
      // box); kept so that a broken invariant cannot index an empty list.
      he.clear();
      out_vertices_.clear();
      whole_box(out);
      return;
    }
    const double w = box_.max.x - box_.min.x, h = box_.max.y - box_.min.y, perim = 2 * (w + h);
    const Vec2 corner_pos[4] = {box_.min, {box_.max.x, box_.min.y}, box_.max, {box_.min.x, box_.max.y}};
    const double corner_s[4] = {0.0, w, w + h, 2 * w + h};
    for (int k = 0; k < 4; ++k) {
      bool taken = false;
      for (std::uint32_t x : cuts) taken = taken || out_vertices_[x] == corner_pos[k];
      if (taken) continue;
      auto it = std::upper_bound(cuts.begin(), cuts.end(), corner_s[k],
                                 [&](double s, std::uint32_t x) { return s < cut_s_[x]; });
      const std::uint32_t u = it == cuts.begin() ? cuts.back() : *(it - 1);
      const std::uint32_t id = static_cast<std::uint32_t>(out_vertices_.size());
      out_vertices_.push_back(corner_pos[k]);
      arcs[arc_starting[u]].corners.push_back(id);
      corner_offset_.push_back(std::fmod(corner_s[k] - cut_s_[u] + perim, perim));
      corner_vertex_.push_back(id);
    }
    auto offset_of = [&](std::uint32_t vtx) {
      for (std::size_t k = 0; k < corner_vertex_.size(); ++k) {
        if (corner_vertex_[k] == vtx) return corner_offset_[k];
      }
      return 0.0;
    };
    // Box half-edges of each arc: inner (the cell's, counter-clockwise) and
    // outer twins (the outer face's, clockwise).
    std::vector<std::uint32_t> arc_first_inner(arcs.size()), arc_last_outer(arcs.size()),
        arc_first_outer(arcs.size());
    const std::uint32_t outer = out->outer_face;
    for (std::uint32_t a = 0; a < arcs.size(); ++a) {
      Arc& arc = arcs[a];
      std::sort(arc.corners.begin(), arc.corners.end(),
                [&](std::uint32_t x, std::uint32_t y) { return offset_of(x) < offset_of(y); });
      std::vector<std::uint32_t> chain{arc.u};
      chain.insert(chain.end(), arc.corners.begin(), arc.corners.end());
      chain.push_back(arc.w);
      const std::uint32_t face = edges_[arc.from_piece].site;
      const std::uint32_t first = static_cast<std::uint32_t>(he.size());
      const std::uint32_t m = static_cast<std::uint32_t>(chain.size() - 1);
      // inner k: chain[k] -> chain[k+1] at first + 2k, outer twin at first + 2k + 1.
      for (std::uint32_t k = 0; k < m; ++k) {
        VoronoiDiagram::HalfEdge in, ou;
        in.origin = chain[k], in.twin = first + 2 * k + 1, in.face = face, in.on_box = true;
        in.next = k + 1 < m ? first + 2 * (k + 1) : he_of[arc.to_piece];
        ou.origin = chain[k + 1], ou.twin = first + 2 * k, ou.face = outer, ou.on_box = true;
        ou.next = k > 0 ? first + 2 * (k - 1) + 1 : kNoIndex;  // set below for k == 0
        he.push_back(in);
        he.push_back(ou);
      }
      he[he_of[arc.from_piece]].next = first;
      arc_first_inner[a] = first;
      arc_first_outer[a] = first + 1;               // arrives at u
      arc_last_outer[a] = first + 2 * (m - 1) + 1;  // leaves w
    }
    // The outer half-edge arriving at u continues with the outer half-edge
    // leaving u, which belongs to the arc ending at u.
    for (std::uint32_t a = 0; a < arcs.size(); ++a) {
      he[arc_first_outer[a]].next = arc_last_outer[arc_ending[arcs[a].u]];
    }
    for (std::uint32_t x = 0; x < he.size(); ++x) he[he[x].next].prev = x;
    for (std::uint32_t x = 0; x < he.size(); ++x) {
      if (out->face_half_edge[he[x].face] == kNoIndex) out->face_half_edge[he[x].face] = x;
    }
    out->vertices = std::move(out_vertices_);
  }

  std::span<const Vec2> sites_;
  AxisBox box_;
  detail::DelaunayMesh mesh_;
  std::vector<Vec2> vpos_;  // unclipped Voronoi vertices
  std::vector<DirEdge> edges_;
  std::vector<Piece> pieces_;
  std::vector<std::uint32_t> vertex_id_;  // Voronoi vertex -> DCEL vertex (kNoIndex if outside)
  std::vector<Vec2> out_vertices_;
  std::vector<double> cut_s_;  // perimeter coordinate of cut points (-1 otherwise)
  std::vector<double> corner_offset_;
  std::vector<std::uint32_t> corner_vertex_;
};

}  // namespace

Status voronoi_diagram(std::span<const Vec2> sites, const VoronoiOptions& options, VoronoiDiagram* out) {
  if (out == nullptr) return Status::invalid("voronoi_diagram: null output");
  if (Status s = detail::validate_point_set(sites); !s) return s;
  AxisBox box;
  if (options.box) {
    box = *options.box;
    if (!std::isfinite(box.min.x) || !std::isfinite(box.min.y) || !std::isfinite(box.max.x) ||
        !std::isfinite(box.max.y) || !(box.min.x < box.max.x) || !(box.min.y < box.max.y)) {
      return Status::invalid("voronoi_diagram: the box is not finite or is empty");
    }
    for (std::uint32_t i = 0; i < sites.size(); ++i) {
      const Vec2 p = sites[i];
      if (!(p.x > box.min.x && p.x < box.max.x && p.y > box.min.y && p.y < box.max.y)) {
        return Status::invalid("voronoi_diagram: site " + std::to_string(i) +
                               " is not strictly inside the box");
      }
    }
  } else {
    if (!(options.margin > 0.0) || !std::isfinite(options.margin)) {
      return Status::invalid("voronoi_diagram: margin must be positive and finite");
    }
    if (!sites.empty()) {
      box.min = box.max = sites[0];
      for (const Vec2& p : sites) {
        box.min = {std::min(box.min.x, p.x), std::min(box.min.y, p.y)};
        box.max = {std::max(box.max.x, p.x), std::max(box.max.y, p.y)};
      }
      const double extent = std::max(box.max.x - box.min.x, box.max.y - box.min.y);
      const double grow = extent > 0.0 ? options.margin * extent : 1.0;
      box.min = {box.min.x - grow, box.min.y - grow};
      box.max = {box.max.x + grow, box.max.y + grow};
    }
  }
  VoronoiDiagram result;
  VoronoiBuilder(sites, box).run(&result);
  *out = std::move(result);
  return Status::success();
}

}  // namespace navcore
