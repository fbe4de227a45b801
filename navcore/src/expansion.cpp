// expansion.cpp: triangular expansion visibility.
#include "expansion.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "visibility.h"

namespace navcore::detail {

namespace {

// A lower bound on the distance from q to the segment ab (fixed-point
// units): the double computation, shrunk by more than its rounding error.
double segment_distance_lower_bound(IPoint q, IPoint a, IPoint b) {
  const double ax = static_cast<double>(a.x - q.x), ay = static_cast<double>(a.y - q.y);
  const double bx = static_cast<double>(b.x - q.x), by = static_cast<double>(b.y - q.y);
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(-(ax * dx + ay * dy) / len2, 0.0, 1.0) : 0.0;
  const double px = ax + t * dx, py = ay + t * dy;
  const double scale = std::max({std::fabs(ax), std::fabs(ay), std::fabs(bx), std::fabs(by)});
  return std::max(0.0, std::sqrt(px * px + py * py) - scale * 1e-12 - 4.0);
}
}  // namespace

namespace {
// The depth-first expansion's visitor: every roadmap node seen, every window.
struct CollectNodes {
  const std::span<const Location> locs;
  std::vector<std::uint32_t>& out;
  void seen(std::uint32_t v) {
    if (locs[v].hull == HullKind::convex) out.push_back(v);
  }
  static bool wanted(IPoint, IPoint, double) { return true; }
  static bool follow_beyond(std::uint32_t) { return true; }
};

// CollectNodes for a join: sight lines stop at the nodes they graze.
struct CollectJoinNodes : CollectNodes {
  const std::span<const std::int32_t> location_node;
  bool follow_beyond(std::uint32_t v) const { return location_node[v] < 0; }
};
}  // namespace

bool VisibilityMesh::Scratch::later(const Keyed& a, const Keyed& b) {
  if (a.lower != b.lower) return a.lower > b.lower;
  return a.item.half_edge > b.item.half_edge;
}

void VisibilityMesh::build(const FreeSpace& fs) {
  usable_ = false;
  patched_ = false;
  const auto locs = fs.locations();
  if (locs.size() < 3) return;
  std::vector<Vec2> pts;
  pts.reserve(locs.size());
  for (const auto& l : locs) {
    // The triangulation's exact predicates then see exactly our points.
    if (!exact_as_double(l.p)) return;
    pts.push_back(to_world(l.p));
  }
  std::vector<PointIndexPair> segments;
  segments.reserve(fs.edges().size());
  for (const auto& e : fs.edges()) segments.emplace_back(std::min(e.a, e.b), std::max(e.a, e.b));
  std::sort(segments.begin(), segments.end());
  segments.erase(std::unique(segments.begin(), segments.end()), segments.end());
  if (!constrained_delaunay(pts, segments, {}, &tri_).is_ok()) return;
  if (tri_.points.size() != locs.size()) return;  // vertices must be the locations, in order
  const std::uint32_t T = tri_.triangle_count();
  if (T == 0) return;

  free_.assign(T, 0);
  std::vector<std::uint32_t> all(T);
  for (std::uint32_t t = 0; t < T; ++t) all[t] = t;
  label_free(fs, all);
  index_vertices(locs);
  usable_ = true;
}

// Free triangles. A constrained half-edge u -> v that is a boundary edge in
// the same direction has the blocked side on its left, where its triangle
// is; in the opposite direction its triangle is free. Labels spread across
// unconstrained edges, and come in across them from the triangles not in
// `triangles` (labelled already); a component with no constrained edge at
// all is free (it can only occur without an outer boundary).
void VisibilityMesh::label_free(const FreeSpace& fs, std::span<const std::uint32_t> triangles) {
  constexpr std::uint8_t kUnknown = 2;
  for (std::uint32_t t : triangles) free_[t] = kUnknown;
  std::vector<std::uint32_t> queue;
  for (std::uint32_t t : triangles) {
    for (std::uint32_t s = 0; s < 3 && free_[t] == kUnknown; ++s) {
      const std::uint32_t h = 3 * t + s;
      if (tri_.constrained[h]) {
        const int d = fs.edge_direction(tri_.triangles[h], tri_.triangles[next_half_edge(h)]);
        if (d != 0) free_[t] = d > 0 ? 0 : 1;
      } else if (tri_.twins[h] != kNoIndex && free_[tri_.twins[h] / 3] != kUnknown) {
        free_[t] = free_[tri_.twins[h] / 3];
      }
    }
    if (free_[t] != kUnknown) queue.push_back(t);
  }
  auto spread = [&]() {
    while (!queue.empty()) {
      const std::uint32_t t = queue.back();
      queue.pop_back();
      for (std::uint32_t k = 0; k < 3; ++k) {
        const std::uint32_t h = 3 * t + k;
        if (tri_.constrained[h] || tri_.twins[h] == kNoIndex) continue;
        const std::uint32_t n = tri_.twins[h] / 3;
        if (free_[n] == kUnknown) {
          free_[n] = free_[t];
          queue.push_back(n);
        }
      }
    }
  };
  spread();
  for (std::uint32_t t : triangles) {
    if (free_[t] == kUnknown) {
      free_[t] = 1;
      queue.push_back(t);
      spread();
    }
  }
}

// The per-vertex structures that follow from the triangles: incident
// half-edges (CSR), the point-location hint grid, the half-edges on the hull.
void VisibilityMesh::index_vertices(std::span<const Location> locs) {
  const std::uint32_t T = tri_.triangle_count();
  vertex_offsets_.assign(locs.size() + 1, 0);
  for (std::uint32_t h = 0; h < 3 * T; ++h) ++vertex_offsets_[tri_.triangles[h] + 1];
  for (std::size_t i = 0; i < locs.size(); ++i) vertex_offsets_[i + 1] += vertex_offsets_[i];
  vertex_triangles_.assign(vertex_offsets_.back(), 0);
  std::vector<std::uint32_t> fill(vertex_offsets_.begin(), vertex_offsets_.end() - 1);
  for (std::uint32_t h = 0; h < 3 * T; ++h)
    vertex_triangles_[fill[tri_.triangles[h]]++] = h;  // half-edge leaving the vertex
  hull_half_edges_.clear();
  for (std::uint32_t h = 0; h < 3 * T; ++h) {
    if (tri_.twins[h] == kNoIndex) hull_half_edges_.push_back(h);
  }
  index_hints(locs);
}

void VisibilityMesh::index_vertices_after_patch(const VisibilityMesh& old, std::span<const Location> locs,
                                                std::span<const std::uint32_t> old_of_new,
                                                std::span<const std::uint8_t> in_cavity,
                                                std::span<const std::uint32_t> cavity) {
  const std::uint32_t T = tri_.triangle_count(), T0 = old.tri_.triangle_count();
  // Triangle t of the new mesh is old triangle t when t < T0 and t was not
  // in the cavity (a hole of the cavity gets a moved triangle, itself past
  // the new end then); old triangle t still is itself when also t < T. The
  // others: the cavity's ids, the new ids past T0, the old ones past T.
  auto same = [&](std::uint32_t t) { return t < T0 && t < T && !in_cavity[t]; };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> fresh;  // (vertex, half-edge) of the others, now
  auto add_fresh = [&](std::uint32_t t) {
    for (std::uint32_t s = 0; s < 3; ++s) fresh.emplace_back(tri_.triangles[3 * t + s], 3 * t + s);
  };
  for (std::uint32_t t : cavity) {
    if (t < T) add_fresh(t);
  }
  for (std::uint32_t t = T0; t < T; ++t) add_fresh(t);
  std::sort(fresh.begin(), fresh.end());
  // Vertex lists: a run of old vertices none of whose triangles changed
  // keeps its lists (one block); another vertex keeps the half-edges of its
  // unchanged triangles and gains the fresh ones (each list increasing). A
  // vertex with a changed triangle has a fresh one: every vertex of the
  // cavity is a corner of one of its new triangles (mesh_patch.cpp checks),
  // and a moved triangle is fresh in the hole it moved to.
  const std::size_t L = locs.size();
  vertex_offsets_.resize(L + 1);
  vertex_offsets_[0] = 0;
  vertex_triangles_.clear();
  vertex_triangles_.reserve(old.vertex_triangles_.size() + fresh.size());
  std::size_t f = 0;
  for (std::uint32_t v = 0; v < L;) {
    const std::uint32_t o = old_of_new[v];
    const bool has_fresh = f < fresh.size() && fresh[f].first == v;
    if (o != kNoIndex && !has_fresh) {
      std::uint32_t end = v + 1;
      while (end < L && old_of_new[end] == o + (end - v) && !(f < fresh.size() && fresh[f].first == end))
        ++end;
      const std::uint32_t ob = old.vertex_offsets_[o],
                          base = static_cast<std::uint32_t>(vertex_triangles_.size());
      vertex_triangles_.insert(vertex_triangles_.end(), old.vertex_triangles_.begin() + ob,
                               old.vertex_triangles_.begin() + old.vertex_offsets_[o + (end - v)]);
      for (std::uint32_t w = v; w < end; ++w)
        vertex_offsets_[w + 1] = base + old.vertex_offsets_[o + (w - v) + 1] - ob;
      v = end;
      continue;
    }
    const std::size_t first = vertex_triangles_.size();
    if (o != kNoIndex) {
      for (std::uint32_t k = old.vertex_offsets_[o]; k < old.vertex_offsets_[o + 1]; ++k) {
        if (same(old.vertex_triangles_[k] / 3)) vertex_triangles_.push_back(old.vertex_triangles_[k]);
      }
    }
    const std::size_t mid = vertex_triangles_.size();
    for (; f < fresh.size() && fresh[f].first == v; ++f) vertex_triangles_.push_back(fresh[f].second);
    if (mid != first && mid != vertex_triangles_.size())
      std::inplace_merge(vertex_triangles_.begin() + static_cast<std::ptrdiff_t>(first),
                         vertex_triangles_.begin() + static_cast<std::ptrdiff_t>(mid),
                         vertex_triangles_.end());
    vertex_offsets_[v + 1] = static_cast<std::uint32_t>(vertex_triangles_.size());
    ++v;
  }
  // Hull half-edges: the old ones of unchanged triangles and the fresh ones.
  hull_half_edges_.clear();
  for (std::uint32_t h : old.hull_half_edges_) {
    if (same(h / 3)) hull_half_edges_.push_back(h);
  }
  const std::size_t kept = hull_half_edges_.size();
  for (const auto& [v, h] : fresh) {
    if (tri_.twins[h] == kNoIndex) hull_half_edges_.push_back(h);
  }
  std::sort(hull_half_edges_.begin() + static_cast<std::ptrdiff_t>(kept), hull_half_edges_.end());
  std::inplace_merge(hull_half_edges_.begin(), hull_half_edges_.begin() + static_cast<std::ptrdiff_t>(kept),
                     hull_half_edges_.end());
  // Point-location hints: the old grid, not made again (a pass over every
  // vertex), but made again every 32 patches. Any triangle is a correct
  // start for the walk; a near one makes it short. A cell keeps its
  // triangle where that id still holds it, or a new triangle of the same
  // cavity (the first cavity slots get the new triangles, in place). A hole
  // (a later cavity slot, given a triangle moved from the end) or an id past
  // the end takes one of the new triangles (triangle 0 when there is none).
  const std::size_t Cn = cavity.size();
  const std::size_t new_triangles = T >= T0 ? Cn + (T - T0) : Cn - (T0 - T);
  if (old.hint_triangle_.empty() || T == 0 || old.hints_patched_ >= 31) {
    index_hints(locs);
    return;
  }
  hints_patched_ = old.hints_patched_ + 1;
  hint_x0_ = old.hint_x0_;
  hint_y0_ = old.hint_y0_;
  hint_cell_ = old.hint_cell_;
  hint_nx_ = old.hint_nx_;
  hint_ny_ = old.hint_ny_;
  hint_triangle_ = old.hint_triangle_;
  const std::uint32_t replacement = Cn > 0 && new_triangles > 0 ? cavity[0] : T0 < T ? T0 : 0;
  const auto holes = cavity.subspan(std::min(Cn, new_triangles));
  for (std::uint32_t& t : hint_triangle_) {
    if (t == kNoIndex) continue;
    if (t >= T || (t < T0 && in_cavity[t] && std::binary_search(holes.begin(), holes.end(), t)))
      t = replacement;
  }
}

bool VisibilityMesh::vertex_index_is_fresh(std::span<const Location> locs) const {
  VisibilityMesh fresh;
  fresh.tri_ = tri_;
  fresh.index_vertices(locs);
  return fresh.vertex_offsets_ == vertex_offsets_ && fresh.vertex_triangles_ == vertex_triangles_ &&
         fresh.hull_half_edges_ == hull_half_edges_;
}

void VisibilityMesh::index_hints(std::span<const Location> locs) {
  hints_patched_ = 0;
  // Hint grid: about one vertex per cell (four per cell made the locating
  // walks of the query joins a quarter longer), at most 512 cells a side.
  i64 x0 = locs[0].p.x, x1 = x0, y0 = locs[0].p.y, y1 = y0;
  for (const auto& l : locs) {
    x0 = std::min(x0, l.p.x);
    x1 = std::max(x1, l.p.x);
    y0 = std::min(y0, l.p.y);
    y1 = std::max(y1, l.p.y);
  }
  const double w = static_cast<double>(x1 - x0) + 1.0, h = static_cast<double>(y1 - y0) + 1.0;
  const double cells = std::clamp(static_cast<double>(locs.size()), 1.0, 512.0 * 512.0);
  hint_cell_ = std::max({std::sqrt(w * h / cells), w / 512.0, h / 512.0, 1.0});
  hint_x0_ = x0;
  hint_y0_ = y0;
  hint_nx_ = std::max(1, static_cast<int>(w / hint_cell_) + 1);
  hint_ny_ = std::max(1, static_cast<int>(h / hint_cell_) + 1);
  hint_triangle_.assign(static_cast<std::size_t>(hint_nx_) * static_cast<std::size_t>(hint_ny_), kNoIndex);
  // (A product, not a division per vertex: any cell near the vertex serves.)
  const double per_cell = 1.0 / hint_cell_;
  for (std::uint32_t v = 0; v < locs.size(); ++v) {
    if (vertex_offsets_[v] == vertex_offsets_[v + 1]) continue;
    const int cx = std::min(hint_nx_ - 1, static_cast<int>(static_cast<double>(locs[v].p.x - x0) * per_cell));
    const int cy = std::min(hint_ny_ - 1, static_cast<int>(static_cast<double>(locs[v].p.y - y0) * per_cell));
    auto& slot = hint_triangle_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(hint_nx_) +
                                static_cast<std::size_t>(cx)];
    if (slot == kNoIndex) slot = vertex_triangles_[vertex_offsets_[v]] / 3;
  }
  // A cell without a vertex takes the triangle of the nearest cell that has
  // one (breadth first over the grid), so no walk starts far away: on open
  // maps, with empty cells all around, a walk from triangle 0 crossed the map
  // (Aurora: 14,000 instructions per point location, a sixth of the join).
  std::vector<std::uint32_t> frontier, next;
  for (std::uint32_t c = 0; c < hint_triangle_.size(); ++c) {
    if (hint_triangle_[c] != kNoIndex) frontier.push_back(c);
  }
  const auto nx = static_cast<std::uint32_t>(hint_nx_), ny = static_cast<std::uint32_t>(hint_ny_);
  while (!frontier.empty()) {
    next.clear();
    for (const std::uint32_t c : frontier) {
      const std::uint32_t x = c % nx, y = c / nx, t = hint_triangle_[c];
      auto reach = [&](std::uint32_t n) {
        if (hint_triangle_[n] != kNoIndex) return;
        hint_triangle_[n] = t;
        next.push_back(n);
      };
      if (x > 0) reach(c - 1);
      if (x + 1 < nx) reach(c + 1);
      if (y > 0) reach(c - nx);
      if (y + 1 < ny) reach(c + nx);
    }
    frontier.swap(next);
  }
}

std::uint32_t VisibilityMesh::hint_for(IPoint q) const {
  // Any triangle is a correct start (the walk always ends); a near one is a
  // short walk. Every cell holds one (index_hints fills the empty ones), but
  // a mesh without vertices in its grid.
  if (hint_triangle_.empty()) return 0;
  const double fx = static_cast<double>(q.x - hint_x0_) / hint_cell_,
               fy = static_cast<double>(q.y - hint_y0_) / hint_cell_;
  const int cx = static_cast<int>(std::clamp(fx, 0.0, static_cast<double>(hint_nx_ - 1)));
  const int cy = static_cast<int>(std::clamp(fy, 0.0, static_cast<double>(hint_ny_ - 1)));
  const std::uint32_t t = hint_triangle_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(hint_nx_) +
                                         static_cast<std::size_t>(cx)];
  return t != kNoIndex ? t : 0;
}

int VisibilityMesh::blocked_at(IPoint q, std::uint32_t* triangle) const {
  if (triangle) *triangle = kNoIndex;
  if (!usable_ || !exact_as_double(q)) return -1;
  const TriangleLocation where = locate_point(tri_, to_world(q), hint_for(q));
  if (where.kind == TriangleLocation::Kind::inside) {
    if (triangle) *triangle = where.triangle;
    return free_[where.triangle] ? 0 : 1;
  }
  if (where.kind == TriangleLocation::Kind::on_edge && !tri_.constrained[where.edge]) {
    if (triangle) *triangle = where.edge / 3;
    // Labels spread across unconstrained edges, so both sides agree; check anyway.
    const std::uint32_t twin = tri_.twins[where.edge];
    if (twin == kNoIndex || free_[twin / 3] != free_[where.edge / 3]) return -1;
    return free_[where.edge / 3] ? 0 : 1;
  }
  return -1;
}

bool VisibilityMesh::triangle_holds(const FreeSpace& fs, std::uint32_t t, IPoint q) const {
  if (t >= tri_.triangle_count()) return false;
  const auto locs = fs.locations();
  for (std::uint32_t k = 0; k < 3; ++k) {
    const IPoint a = locs[tri_.triangles[3 * t + k]].p, b = locs[tri_.triangles[3 * t + (k + 1) % 3]].p;
    if (orient(a, b, q) < 0) return false;  // counter-clockwise: q strictly right of a side
  }
  return true;
}

std::size_t VisibilityMesh::memory_bytes() const {
  return tri_.points.capacity() * sizeof(Vec2) + tri_.triangles.capacity() * 4 + tri_.twins.capacity() * 4 +
         tri_.hull.capacity() * 4 + tri_.constrained.capacity() + tri_.inside.capacity() + free_.capacity() +
         vertex_offsets_.capacity() * 4 + vertex_triangles_.capacity() * 4 + hull_half_edges_.capacity() * 4 +
         hint_triangle_.capacity() * 4;
}

// The windows are open angular intervals. A sight line through a vertex
// lies on a window's boundary, where the window's area may be cut off on
// both sides while the line itself goes on (along a wall, then past a corner
// touching it from the other side); those lines are followed explicitly by
// walk_ray from the first vertex on them, so a window never needs to carry
// its boundary rays.
template <class Report>
void VisibilityMesh::walk_ray(const FreeSpace& fs, IPoint q, std::uint32_t v, Report&& report) const {
  const auto locs = fs.locations();
  const IPoint d = sub(locs[v].p, q);
  while (true) {
    // At vertex v on the ray, which lets the ray pass: find where it goes on.
    const IPoint pv = locs[v].p;
    std::uint32_t through = kNoIndex;  // half-edge crossed at an interior point
    std::uint32_t next_vertex = kNoIndex;
    for (std::uint32_t k = vertex_offsets_[v];
         k < vertex_offsets_[v + 1] && next_vertex == kNoIndex && through == kNoIndex; ++k) {
      const std::uint32_t h = vertex_triangles_[k];  // v -> u in triangle (v, u, w)
      const std::uint32_t u = tri_.triangles[next_half_edge(h)], w = tri_.triangles[prev_half_edge(h)];
      const IPoint du = sub(locs[u].p, pv), dw = sub(locs[w].p, pv);
      // (Each side's sign once: along it when zero and pointing the same way.)
      const int from_u = cross_sign(du, d), to_w = cross_sign(d, dw);
      if (from_u == 0 && dot(d.x, d.y, du.x, du.y) > 0) {
        next_vertex = u;  // along a triangle edge (a wall or not): nothing is crossed
      } else if (to_w == 0 && dot(d.x, d.y, dw.x, dw.y) > 0) {
        next_vertex = w;  // (a hull edge is listed in one triangle only, so look both ways)
      } else if (from_u > 0 && to_w > 0) {
        if (!free_[h / 3]) return;
        through = next_half_edge(h);  // u -> w, opposite v
      }
    }
    while (next_vertex == kNoIndex) {
      if (through == kNoIndex || tri_.constrained[through] || tri_.twins[through] == kNoIndex) return;
      const std::uint32_t h = tri_.twins[through];  // x -> y, the new triangle on its left
      const std::uint32_t c = tri_.triangles[prev_half_edge(h)];
      const int side = cross_sign(d, sub(locs[c].p, q));
      if (side == 0) {
        next_vertex = c;
      } else {
        through = side > 0 ? next_half_edge(h) : prev_half_edge(h);
      }
    }
    v = next_vertex;
    if (!report(v) || !fs.passes_through(v, d)) return;
  }
}

void VisibilityMesh::visible_nodes(const FreeSpace& fs, IPoint q, Scratch& scratch,
                                   std::vector<std::uint32_t>& out) const {
  const auto locs = fs.locations();
  if (!exact_as_double(q)) {
    // Not exact as a double: fall back to the sweep for this point.
    std::vector<std::uint32_t> swept;
    SweepScratch sweep;
    sweep_visible_nodes(fs, q, sweep, swept);
    const PointContext ctx = fs.classify(q);
    for (std::uint32_t w : swept) {
      if (fs.direction_free(ctx, sub(locs[w].p, q))) out.push_back(w);
    }
    return;
  }
  CollectNodes collect{locs, out};
  expand<false>(fs, q, scratch, collect);
}

void VisibilityMesh::visible_nodes_to_join(const FreeSpace& fs, IPoint q,
                                           std::span<const std::int32_t> location_node, Scratch& scratch,
                                           std::vector<std::uint32_t>& out,
                                           std::uint32_t near_triangle) const {
  if (!exact_as_double(q)) return visible_nodes(fs, q, scratch, out);
  CollectJoinNodes collect{{fs.locations(), out}, location_node};
  expand<false>(fs, q, scratch, collect, nullptr, kNoIndex, near_triangle);
}

namespace {

// d strictly inside the open cone (right, left) of less than 180 degrees.
bool strictly_inside_cone(IPoint d, IPoint right, IPoint left) {
  return cross_sign(right, d) > 0 && cross_sign(d, left) > 0;
}

// The intersection of two open cones, each under 180 degrees; false when it
// is empty. Two open arcs overlap iff one starts inside the other or both
// start together; the overlap then runs from the later start to the earlier
// end (all four directions within half a turn of each other).
bool intersect_cones(IPoint r1, IPoint l1, IPoint r2, IPoint l2, IPoint* right, IPoint* left) {
  const bool same_start = cross_sign(r1, r2) == 0 && dot(r1.x, r1.y, r2.x, r2.y) > 0;
  if (!strictly_inside_cone(r2, r1, l1) && !strictly_inside_cone(r1, r2, l2) && !same_start) return false;
  *right = cross_sign(r1, r2) > 0 ? r2 : r1;
  *left = cross_sign(l1, l2) < 0 ? l2 : l1;
  return cross_sign(*right, *left) > 0;
}

}  // namespace

void VisibilityMesh::visible_nodes_from_vertex(const FreeSpace& fs, std::uint32_t v, const Cone* cone,
                                               Scratch& scratch, std::vector<std::uint32_t>& out) const {
  const auto locs = fs.locations();
  CollectNodes collect{locs, out};
  expand<false>(fs, locs[v].p, scratch, collect, cone, v);
}

void VisibilityMesh::visible_nodes_best_first_from_vertex(const FreeSpace& fs, std::uint32_t v,
                                                          Scratch& scratch, WindowVisitor& visitor) const {
  expand<true>(fs, fs.locations()[v].p, scratch, visitor, nullptr, v);
}

namespace {

// A closed arc of directions, counter-clockwise from `right` to `left`,
// under 180 degrees (right == left: one direction), or every direction.
struct Arc {
  bool full = true;
  IPoint right, left;
};

// d in the closed arc from r counter-clockwise to l (under 180 degrees).
bool in_closed_arc(IPoint d, IPoint r, IPoint l) {
  const int sr = cross_sign(r, d), sl = cross_sign(d, l);
  return (sr > 0 || (sr == 0 && dot(r.x, r.y, d.x, d.y) > 0)) &&
         (sl > 0 || (sl == 0 && dot(d.x, d.y, l.x, l.y) > 0));
}

bool arc_contains(const Arc& outer, const Arc& inner) {
  if (outer.full) return true;
  if (inner.full) return false;
  return in_closed_arc(inner.right, outer.right, outer.left) &&
         in_closed_arc(inner.left, outer.right, outer.left);
}

// The intersection of two arcs (one piece: each is under 180 degrees, or
// full); false when empty. Closed arcs meet iff one starts inside the other.
bool intersect_arcs(const Arc& a, const Arc& b, Arc* out) {
  if (a.full || b.full) {
    *out = a.full ? b : a;
    return true;
  }
  const bool b_starts_in_a = in_closed_arc(b.right, a.right, a.left);
  if (!b_starts_in_a && !in_closed_arc(a.right, b.right, b.left)) return false;
  out->full = false;
  out->right = b_starts_in_a ? b.right : a.right;
  out->left = in_closed_arc(a.left, b.right, b.left) ? a.left : b.left;
  return true;
}

// The directions of the vectors from points of the closed box [lo, hi] to
// points of the convex hull of `pts` (a point, a segment, a triangle): the
// arc spanned by their extremes when they lie in an open half-plane (the
// Minkowski difference then misses the origin), else every direction.
//
// From one point t outside the box, the differences t - x (x in the box)
// fill the box [t.x - hi.x, t.x - lo.x] x [t.y - hi.y, t.y - lo.y], which
// misses the origin; its extreme directions are two of its corners, picked
// by which side of the origin it lies on in x and in y (no orientation test).
// The hull's differences are the convex hull of those boxes, so its extremes
// are among the points' extremes, and (each point's arc being under half a
// turn) the points' arcs lie in an arc under half a turn iff their ends do.
Arc directions_from_box(IPoint lo, IPoint hi, std::initializer_list<IPoint> pts) {
  IPoint v[6];
  int count = 0;
  for (const IPoint& t : pts) {
    const i64 x0 = t.x - hi.x, x1 = t.x - lo.x, y0 = t.y - hi.y, y1 = t.y - lo.y;
    const int cx = x0 > 0 ? 1 : x1 < 0 ? -1 : 0;  // the difference box right of, left of, or across x = 0
    const int cy = y0 > 0 ? 1 : y1 < 0 ? -1 : 0;
    // Per side pair (3 (cx + 1) + cy + 1): the corners of the difference box
    // that are its clockwise and counter-clockwise extremes, as "x1 (not
    // x0)" and "y1 (not y0)" for each.
    struct Pick {
      bool right_x1, right_y1, left_x1, left_y1;
    };
    static constexpr Pick kPicks[9] = {
        {false, true, true, false},    // left, below
        {true, true, true, false},     // left, across
        {true, true, false, false},    // left, above
        {false, true, true, true},     // across, below
        {false, false, false, false},  // across both: t in the closed box
        {true, false, false, false},   // across, above
        {false, false, true, true},    // right, below
        {false, false, false, true},   // right, across
        {true, false, false, true},    // right, above
    };
    const int side = 3 * (cx + 1) + (cy + 1);
    if (side == 4) return Arc{};
    const Pick& pick = kPicks[side];
    const IPoint right{pick.right_x1 ? x1 : x0, pick.right_y1 ? y1 : y0};
    const IPoint left{pick.left_x1 ? x1 : x0, pick.left_y1 ? y1 : y0};
    v[count++] = right;
    v[count++] = left;
  }
  // One point: its own arc. Two: the clockwise-most of the rights and the
  // counter-clockwise-most of the lefts, when the other two lie between them
  // (each arc being under half a turn, both then lie in that arc).
  if (count == 2) {
    const int c = cross_sign(v[0], v[1]);
    if (c == 0) return Arc{};
    return c > 0 ? Arc{false, v[0], v[1]} : Arc{false, v[1], v[0]};
  }
  if (count == 4) {
    const bool b_right = cross_sign(v[0], v[2]) < 0, b_left = cross_sign(v[3], v[1]) < 0;
    const IPoint r = b_right ? v[2] : v[0], other_r = b_right ? v[0] : v[2];
    const IPoint l = b_left ? v[3] : v[1], other_l = b_left ? v[1] : v[3];
    if (cross_sign(r, l) <= 0 || cross_sign(r, other_r) < 0 || cross_sign(other_r, l) < 0 ||
        cross_sign(r, other_l) < 0 || cross_sign(other_l, l) < 0)
      return Arc{};
    return Arc{false, r, l};
  }
  Arc arc;
  arc.right = arc.left = v[0];
  for (int k = 0; k < count; ++k) {
    if (cross_sign(arc.right, v[k]) < 0) arc.right = v[k];
    if (cross_sign(v[k], arc.left) < 0) arc.left = v[k];
  }
  // The running extremes are right only when everything lies strictly
  // within half a turn of them: check, and give up to the full circle.
  if (cross_sign(arc.right, arc.left) <= 0) return Arc{};
  for (int k = 0; k < count; ++k) {
    if (cross_sign(arc.right, v[k]) < 0 || cross_sign(v[k], arc.left) < 0) return Arc{};
  }
  arc.full = false;
  return arc;
}

}  // namespace

// Why this is a superset. Let the open segment from x (in the box) to a
// location u be clear and leave x in a free direction d. Each of its points
// lies in a closed free triangle, and walking along it from x to u it passes
// from one triangle to the next either across the interior of an edge, which
// is then no boundary edge (it is crossed), or at a vertex v. At a vertex
// whose location has one wedge, the free triangles around v form one fan
// joined by non-boundary edges, all through v: the walk can be taken as
// crossing those edges (at v). Only at a vertex with several wedges (a pinch)
// does it jump between triangles sharing just v. The first triangle meets
// the box, the last has u as a vertex, and d is a direction from a point of
// the box to every edge crossed and every vertex jumped through. The search
// below spreads over free triangles from those meeting the box, across
// non-boundary edges and through pinch vertices, keeping per triangle an arc
// that holds, for every such walk reaching it, the walk's direction (the arc
// it came with, cut down to the directions from the box to the edge or the
// vertex passed; arcs reaching a triangle twice are joined into the least
// arc holding both inside the triangle's own arc of directions from the
// box). So every triangle of the walk is reached with d in its arc, and u is
// marked. A walk could also leave the triangulated hull; that is ruled out
// up front.
bool VisibilityMesh::mark_locations_seeing_box(const FreeSpace& fs, IPoint lo, IPoint hi,
                                               std::vector<std::uint8_t>& out, std::size_t max_steps) const {
  const auto locs = fs.locations();
  auto point = [&](std::uint32_t h) { return locs[tri_.triangles[h]].p; };
  // The outside of the hull is one region without boundary edges: free or
  // not as seen across any hull edge.
  if (hull_half_edges_.empty()) return false;
  {
    const std::uint32_t h = hull_half_edges_[0];
    const bool outside_free = tri_.constrained[h] ? !free_[h / 3] : free_[h / 3] != 0;
    if (outside_free) return false;
  }
  if (!exact_as_double(lo) || !exact_as_double(hi)) return false;
  // The triangles meeting the box: spread from one holding a box corner
  // across every edge (the box is convex, so they are edge-connected).
  const TriangleLocation where = locate_point(tri_, to_world(lo), hint_for(lo));
  if (where.kind == TriangleLocation::Kind::outside) return false;
  struct Slot {
    Arc reach;             // holds the directions of the walks that reached it
    bool reached = false;  // reach is set
    bool queued = false;
  };
  // The slots of the triangles met, found through an index kept per thread
  // (all kNoIndex between calls: the guard resets what this call set).
  thread_local std::vector<std::uint32_t> slot_index;
  if (slot_index.size() < tri_.triangle_count()) slot_index.resize(tri_.triangle_count(), kNoIndex);
  std::vector<Slot> slot_store;
  std::vector<std::uint32_t> slotted;
  struct ResetIndex {
    std::vector<std::uint32_t>& index;
    const std::vector<std::uint32_t>& set;
    ~ResetIndex() {
      for (std::uint32_t t : set) index[t] = kNoIndex;
    }
  } reset{slot_index, slotted};
  auto has_slot = [&](std::uint32_t t) { return slot_index[t] != kNoIndex; };
  // A reference to it stays valid until the next slot is made.
  auto slot = [&](std::uint32_t t) -> Slot& {
    if (slot_index[t] == kNoIndex) {
      slot_index[t] = static_cast<std::uint32_t>(slot_store.size());
      slot_store.emplace_back();
      slotted.push_back(t);
    }
    return slot_store[slot_index[t]];
  };
  std::vector<std::uint32_t> queue, meeting{where.triangle};
  slot(where.triangle);
  const IPoint corners[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  for (std::size_t i = 0; i < meeting.size(); ++i) {
    const std::uint32_t t = meeting[i];
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t twin = tri_.twins[3 * t + k];
      if (twin == kNoIndex) {
        // A box corner beyond this hull edge: the box reaches outside the hull.
        for (const IPoint& q : corners) {
          if (orient(point(3 * t + k), point(next_half_edge(3 * t + k)), q) < 0) return false;
        }
        continue;
      }
      const std::uint32_t n = twin / 3;
      if (has_slot(n) || !triangle_meets_box(point(3 * n), point(3 * n + 1), point(3 * n + 2), lo, hi))
        continue;
      slot(n);
      meeting.push_back(n);
    }
  }
  for (std::uint32_t t : meeting) {
    Slot& s = slot(t);
    s.reached = true;  // reach: every direction
    if (!free_[t]) continue;
    s.queued = true;
    queue.push_back(t);
  }
  // A walk with directions `cut` enters free triangle n.
  auto arrive = [&](std::uint32_t n, const Arc& cut) {
    Slot& to = slot(n);  // (used before any other slot is made)
    if (to.reached && arc_contains(to.reach, cut)) return;
    if (!to.reached) {
      to.reach = cut;
    } else if (to.reach.full || cut.full) {
      to.reach = Arc{};
    } else {
      // Both arcs lie in the triangle's own arc: when it is under half a
      // turn, the least arc holding both runs from the earlier start to the
      // later end.
      const Arc own = directions_from_box(lo, hi, {point(3 * n), point(3 * n + 1), point(3 * n + 2)});
      if (own.full) {
        to.reach = Arc{};
      } else {
        if (cross_sign(cut.right, to.reach.right) > 0) to.reach.right = cut.right;
        if (cross_sign(to.reach.left, cut.left) > 0) to.reach.left = cut.left;
      }
    }
    to.reached = true;
    if (!to.queued) {
      to.queued = true;
      queue.push_back(n);
    }
  };
  // First in, first out: outwards from the box, so that a triangle's arc
  // has mostly grown to its final size before it is passed on.
  std::vector<std::uint32_t> marked;  // undone when the search runs out of steps
  for (std::size_t next = 0; next < queue.size(); ++next) {
    if (next == max_steps) {
      for (std::uint32_t v : marked) out[v] = 0;
      return false;
    }
    const std::uint32_t t = queue[next];
    Slot& from = slot(t);
    from.queued = false;
    const Arc reach = from.reach;  // (a copy: arriving elsewhere may move the slots)
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t h = 3 * t + k;
      if (!out[tri_.triangles[h]]) {
        out[tri_.triangles[h]] = 1;
        marked.push_back(tri_.triangles[h]);
      }
      const std::uint32_t twin = tri_.twins[h];
      if (twin == kNoIndex || tri_.constrained[h] || !free_[twin / 3]) continue;
      Arc cut;
      if (intersect_arcs(reach, directions_from_box(lo, hi, {point(h), point(next_half_edge(h))}), &cut))
        arrive(twin / 3, cut);
    }
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t v = tri_.triangles[3 * t + k];
      if (locs[v].wedge_count == 1) continue;  // not a pinch: its fan is crossed edge by edge
      Arc cut;
      if (!intersect_arcs(reach, directions_from_box(lo, hi, {locs[v].p}), &cut)) continue;
      for (std::uint32_t j = vertex_offsets_[v]; j < vertex_offsets_[v + 1]; ++j) {
        const std::uint32_t n = vertex_triangles_[j] / 3;
        if (n != t && free_[n]) arrive(n, cut);
      }
    }
  }
  return true;
}

template <bool kBestFirst, class Visitor>
void VisibilityMesh::expand(const FreeSpace& fs, IPoint q, Scratch& scratch, Visitor& visitor,
                            const Cone* cone, std::uint32_t at_vertex, std::uint32_t near_triangle) const {
  const auto locs = fs.locations();
  if (scratch.stamp.size() < locs.size()) scratch.stamp.assign(locs.size(), 0);
  if (++scratch.current == 0) {
    std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0);
    scratch.current = 1;
  }
  const std::uint32_t cur = scratch.current;
  auto& stack = scratch.stack;
  auto& heap = scratch.heap;
  stack.clear();
  heap.clear();
  // Best first: windows in order of a lower bound on the distance from q to
  // anything seen through them (the distance to the window's edge), and only
  // those the visitor still wants; depth first otherwise.
  auto push = [&](const Scratch::Item& item) {
    if constexpr (kBestFirst) {
      const IPoint a = locs[tri_.triangles[item.half_edge]].p;
      const IPoint b = locs[tri_.triangles[next_half_edge(item.half_edge)]].p;
      const double lower = segment_distance_lower_bound(q, a, b);
      if (!visitor.wanted(item.right, item.left, lower)) return;
      heap.push_back({lower, item});
      std::push_heap(heap.begin(), heap.end(), Scratch::later);
    } else if (cone == nullptr) {
      stack.push_back(item);
    } else {
      Scratch::Item cut = item;
      if (intersect_cones(item.right, item.left, cone->right, cone->left, &cut.right, &cut.left))
        stack.push_back(cut);
    }
  };
  auto vertex = [&](std::uint32_t h) { return tri_.triangles[h]; };
  // Reports v the first time; false when it was already reported.
  auto mark = [&](std::uint32_t v) {
    if (scratch.stamp[v] == cur) return false;
    scratch.stamp[v] = cur;
    visitor.seen(v);
    return true;
  };
  // A vertex seen with a clear open segment: report it, and follow the sight
  // line beyond it if the location lets it pass.
  auto seen = [&](std::uint32_t v) {
    if (cone != nullptr && !strictly_inside_cone(sub(locs[v].p, q), cone->right, cone->left)) return;
    if (!mark(v)) return;
    if constexpr (!kBestFirst) {
      if (!visitor.follow_beyond(v)) return;
    }
    if (!fs.passes_through(v, sub(locs[v].p, q))) return;
    if constexpr (kBestFirst) {
      // Along the ray, each vertex is farther than the last: stop where the
      // visitor no longer wants anything in that direction (asked at v
      // first: everything beyond v is at least as far, so a ray it does not
      // want is not walked at all).
      const IPoint d = sub(locs[v].p, q);
      if (!visitor.wanted(d, d, segment_distance_lower_bound(q, locs[v].p, locs[v].p))) return;
      walk_ray(fs, q, v, [&](std::uint32_t w) {
        return visitor.wanted(d, d, segment_distance_lower_bound(q, locs[w].p, locs[w].p)) && mark(w);
      });
    } else {
      walk_ray(fs, q, v, [&](std::uint32_t w) { return mark(w) && visitor.follow_beyond(w); });
    }
  };
  // The window of triangle edge u -> v with q on its left: beyond it, q looks
  // strictly counter-clockwise from u to v.
  auto open_edge = [&](std::uint32_t h) {
    const std::uint32_t twin = tri_.twins[h];
    if (twin == kNoIndex || tri_.constrained[h]) return;  // hull, or a boundary edge: blocked beyond
    push({twin, sub(locs[vertex(h)].p, q), sub(locs[vertex(next_half_edge(h))].p, q)});
  };

  // The mesh's vertices are the locations, in order: a location's point is
  // its own vertex, which point location would walk to.
  TriangleLocation where;
  if (at_vertex != kNoIndex && vertex_offsets_[at_vertex] < vertex_offsets_[at_vertex + 1]) {
    where.kind = TriangleLocation::Kind::on_vertex;
    where.vertex = at_vertex;
  } else {
    const std::uint32_t start = near_triangle < tri_.triangle_count() ? near_triangle : hint_for(q);
    where = locate_point(tri_, to_world(q), start);
  }
  switch (where.kind) {
    case TriangleLocation::Kind::inside: {
      const std::uint32_t t = where.triangle;
      if (!free_[t]) return;
      for (std::uint32_t k = 0; k < 3; ++k) seen(vertex(3 * t + k));
      for (std::uint32_t k = 0; k < 3; ++k) open_edge(3 * t + k);
      break;
    }
    case TriangleLocation::Kind::on_edge: {
      const std::uint32_t e = where.edge;
      if (tri_.twins[e] == kNoIndex) {
        // On a hull edge: its ends are seen along it, whatever the one triangle is.
        seen(vertex(e));
        seen(vertex(next_half_edge(e)));
      }
      for (std::uint32_t h : {e, tri_.twins[e]}) {
        if (h == kNoIndex || !free_[h / 3]) continue;
        const std::uint32_t t = h / 3;
        for (std::uint32_t k = 0; k < 3; ++k) seen(vertex(3 * t + k));
        open_edge(next_half_edge(h));
        open_edge(prev_half_edge(h));
      }
      break;
    }
    case TriangleLocation::Kind::on_vertex: {
      const std::uint32_t v = where.vertex;
      for (std::uint32_t k = vertex_offsets_[v]; k < vertex_offsets_[v + 1]; ++k) {
        const std::uint32_t h = vertex_triangles_[k];  // v -> u in triangle (v, u, w)
        if (!free_[h / 3]) continue;
        seen(vertex(next_half_edge(h)));
        seen(vertex(prev_half_edge(h)));
        open_edge(next_half_edge(h));
      }
      // On the hull, the neighbours along hull edges are seen even when the
      // only triangle there is blocked: the sight line runs along the edge,
      // with the untriangulated outside (free, without a boundary) beside it.
      for (std::uint32_t k = vertex_offsets_[v]; k < vertex_offsets_[v + 1]; ++k) {
        const std::uint32_t h = vertex_triangles_[k];  // v -> u
        if (tri_.twins[h] == kNoIndex) seen(vertex(next_half_edge(h)));
        const std::uint32_t back = prev_half_edge(h);  // w -> v
        if (tri_.twins[back] == kNoIndex) seen(vertex(back));
      }
      break;
    }
    case TriangleLocation::Kind::outside: {
      // Outside the triangulated hull there is no obstacle: q sees the hull
      // edges facing it and looks in through them. A facing edge's end can
      // still hide behind a collinear hull vertex, so its sight line is
      // tested exactly (only the few facing hull vertices are).
      for (std::uint32_t h : hull_half_edges_) {
        const std::uint32_t x = vertex(h), y = vertex(next_half_edge(h));
        if (orient(locs[x].p, locs[y].p, q) >= 0) continue;
        if (fs.segment_interior_clear(q, locs[x].p)) seen(x);
        if (fs.segment_interior_clear(q, locs[y].p)) seen(y);
        if (!tri_.constrained[h]) push({h, sub(locs[y].p, q), sub(locs[x].p, q)});
      }
      break;
    }
  }

  while (kBestFirst ? !heap.empty() : !stack.empty()) {
    Scratch::Item item;
    if constexpr (kBestFirst) {
      std::pop_heap(heap.begin(), heap.end(), Scratch::later);
      const Scratch::Keyed keyed = heap.back();
      heap.pop_back();
      // The visitor may have lost interest since the window was queued.
      if (!visitor.wanted(keyed.item.right, keyed.item.left, keyed.lower)) continue;
      item = keyed.item;
    } else {
      item = stack.back();
      stack.pop_back();
    }
    // Looks through item's window, then on through the window it leads to
    // where that is the one the stack would give next (depth first without
    // a cone: the last one pushed), without the push and the pop; any other
    // window goes on the stack. The order of the windows is the stack's.
    while (true) {
      const std::uint32_t h = item.half_edge;  // x -> y; q looks from its right, y first
      const std::uint32_t c = vertex(prev_half_edge(h));
      const IPoint dc = sub(locs[c].p, q);
      const int sr = cross_sign(item.right, dc), sl = cross_sign(dc, item.left);
      const std::uint32_t right_edge = next_half_edge(h);  // y -> c
      const std::uint32_t left_edge = prev_half_edge(h);   // c -> x
      auto across = [&](std::uint32_t edge) {
        return tri_.constrained[edge] ? kNoIndex : tri_.twins[edge];  // kNoIndex: blocked beyond
      };
      std::uint32_t next = kNoIndex;  // the window to look through next, without the stack
      if (sr > 0 && sl > 0) {
        // Strictly inside the window: seen through triangle interiors and
        // unconstrained edges only.
        seen(c);
        const std::uint32_t right_twin = across(right_edge), left_twin = across(left_edge);
        if (kBestFirst || cone != nullptr) {  // their order is not the plain stack's: push both
          if (right_twin != kNoIndex) push({right_twin, item.right, dc});
          if (left_twin != kNoIndex) push({left_twin, dc, item.left});
        } else if (left_twin != kNoIndex) {
          if (right_twin != kNoIndex) push({right_twin, item.right, dc});
          next = left_twin;
          item.right = dc;
        } else if (right_twin != kNoIndex) {
          next = right_twin;
          item.left = dc;
        }
      } else if ((sr <= 0 && sl > 0) || (sl <= 0 && sr > 0)) {
        // c on or right of the window's right ray: the whole window looks
        // through c -> x; on or left of its left ray: through y -> c.
        const std::uint32_t twin = across(sl > 0 ? left_edge : right_edge);
        if (twin != kNoIndex) {
          if (kBestFirst || cone != nullptr) {
            push({twin, item.right, item.left});
          } else {
            next = twin;
          }
        }
      }
      if (next == kNoIndex) break;
      item.half_edge = next;
    }
  }
}

}  // namespace navcore::detail
