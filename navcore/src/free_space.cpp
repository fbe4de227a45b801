// free_space.cpp: building the exact free-space structure and its predicates.
#include "free_space.h"

#include "expansion.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

namespace navcore::detail {

namespace {

// Counter-clockwise angle from u to v is at least 180 degrees (v == u counts as 0).
bool gap_at_least_half_turn(IPoint u, IPoint v) {
  const int c = cross_sign(u, v);
  if (c < 0) return true;
  if (c > 0) return false;
  return dot(u.x, u.y, v.x, v.y) < 0;
}
bool gap_exactly_half_turn(IPoint u, IPoint v) {
  return cross_sign(u, v) == 0 && dot(u.x, u.y, v.x, v.y) < 0;
}

}  // namespace

// Removes repeated points, straight-through vertices and zero-width spikes.
void simplify_ring(std::vector<IPoint>& ring) {
  // Most rings (a union's output) have nothing to drop: check before copying.
  const std::size_t size = ring.size();
  bool clean = size >= 3;
  for (std::size_t i = 0; clean && i < size; ++i) {
    const IPoint prev = ring[(i + size - 1) % size], cur = ring[i], next = ring[(i + 1) % size];
    clean = !(cur == prev || cur == next || orient(prev, cur, next) == 0);
  }
  if (clean) return;
  bool changed = true;
  while (changed && ring.size() >= 3) {
    changed = false;
    std::vector<IPoint> out;
    out.reserve(ring.size());
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const IPoint prev = out.empty() ? ring[(i + n - 1) % n] : out.back();
      const IPoint cur = ring[i];
      const IPoint next = ring[(i + 1) % n];
      if (cur == prev || cur == next || orient(prev, cur, next) == 0) {
        changed = true;  // collinear (straight or spike) or repeated: drop the vertex
        continue;
      }
      out.push_back(cur);
    }
    ring.swap(out);
  }
  if (ring.size() < 3) ring.clear();
}

std::uint64_t ring_hash(std::span<const IPoint> ring) {
  std::uint64_t h = 1469598103934665603ull ^ ring.size();
  for (const IPoint& p : ring) h = hash_step(hash_step(h, p.x), p.y);
  return h;
}

bool strictly_inside_wedge(IPoint d, IPoint r1, IPoint r2) {
  // d is inside iff, going counter-clockwise from r1, we meet d (strictly
  // after r1) before r2 (strictly). Three signs decide it:
  // - a wedge under half a turn: d strictly left of r1 and strictly right of r2;
  // - over half a turn: the complement of the closed wedge from r2 to r1,
  //   which is under half a turn: d strictly left of r1 or strictly right of r2;
  // - exactly half a turn (r2 = -r1): d strictly left of r1; an empty
  //   wedge (r2 along r1): nothing.
  // (The same answer as angle_less_from(r1, d, r2) with d, r2 off r1's and
  // r2's directions: Wedges.StrictlyInsideAgreesWithTheAngleOrder.)
  // (A zero ray is no direction; the angle order answered for it as below.)
  if (r1.x == 0 && r1.y == 0) return cross_sign(d, r2) > 0;
  if (r2.x == 0 && r2.y == 0) return cross_sign(r1, d) > 0;
  const int turn = cross_sign(r1, r2), left_of_r1 = cross_sign(r1, d), right_of_r2 = cross_sign(d, r2);
  if (turn > 0) return left_of_r1 > 0 && right_of_r2 > 0;
  if (turn < 0) return left_of_r1 > 0 || right_of_r2 > 0;
  return dot(r1.x, r1.y, r2.x, r2.y) < 0 && left_of_r1 > 0;
}

BendSides free_sides_of_bend(const FreeSpace& fs, const PointContext& at, IPoint back, IPoint ahead) {
  BendSides sides;
  if (at.kind != PointContext::Kind::on_location && at.kind != PointContext::Kind::on_edge) return sides;
  // Two open arcs (a1, a2) and (b1, b2) overlap iff a1 lies in (b1, b2), b1
  // lies in (a1, a2), or they start together.
  auto overlaps = [](IPoint a1, IPoint a2, IPoint b1, IPoint b2) {
    return strictly_inside_wedge(a1, b1, b2) || strictly_inside_wedge(b1, a1, a2) || same_direction(a1, b1);
  };
  auto mark = [&](IPoint r1, IPoint r2) {
    if (overlaps(r1, r2, back, ahead)) sides.right_free = false;
    if (overlaps(r1, r2, ahead, back)) sides.left_free = false;
  };
  if (at.kind == PointContext::Kind::on_edge) {
    const IPoint dir = sub(fs.edge_to(at.index), fs.edge_from(at.index));
    mark(dir, IPoint{-dir.x, -dir.y});
  } else {
    const Location& L = fs.locations()[at.index];
    for (std::uint32_t k = 0; k < L.wedge_count; ++k) {
      const Wedge& w = fs.wedges()[L.first_wedge + k];
      mark(w.r1, w.r2);
    }
  }
  return sides;
}

// ---------------------------------------------------------------- EdgeGrid

void EdgeGrid::build(std::span<const IPoint> points, std::span<const BoundaryEdge> edges) {
  offsets_.clear();
  items_.clear();
  nx_ = ny_ = 0;
  if (edges.empty()) return;
  i64 min_x = points[edges[0].a].x, max_x = min_x, min_y = points[edges[0].a].y, max_y = min_y;
  for (const auto& e : edges) {
    for (std::uint32_t v : {e.a, e.b}) {
      min_x = std::min(min_x, points[v].x);
      max_x = std::max(max_x, points[v].x);
      min_y = std::min(min_y, points[v].y);
      max_y = std::max(max_y, points[v].y);
    }
  }
  origin_x_ = min_x;
  origin_y_ = min_y;
  const double w = static_cast<double>(max_x - min_x), h = static_cast<double>(max_y - min_y);
  // About one edge per cell: cell side from the average edge length and the
  // area, at most 2048 cells per side.
  double total_len = 0.0;
  for (const auto& e : edges) {
    total_len += std::hypot(static_cast<double>(points[e.b].x - points[e.a].x),
                            static_cast<double>(points[e.b].y - points[e.a].y));
  }
  const double avg_len = total_len / static_cast<double>(edges.size());
  const double by_area = std::sqrt(std::max(w * h, 1.0) / static_cast<double>(edges.size()));
  double cell = std::max({avg_len, by_area, std::max(w, h) / 2048.0, 1.0});
  cell_ = cell;
  nx_ = std::max(1, static_cast<int>(std::ceil(w / cell)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil(h / cell)) + 1);
  nx_ = std::min(nx_, 2049);
  ny_ = std::min(ny_, 2049);
  // Rounding in the double-valued cell walk is far below a millionth of a
  // cell plus a few fixed-point units; that padding makes the walk conservative.
  pad_ = cell_ * 1e-6 + 4.0;
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> counts(cells + 1, 0);
  auto walk = [&](const BoundaryEdge& e, auto&& visit) {
    for_cells_of_segment(static_cast<double>(points[e.a].x - origin_x_),
                         static_cast<double>(points[e.a].y - origin_y_),
                         static_cast<double>(points[e.b].x - origin_x_),
                         static_cast<double>(points[e.b].y - origin_y_), visit);
  };
  for (const auto& e : edges) {
    walk(e, [&](std::size_t c) {
      ++counts[c];
      return true;
    });
  }
  offsets_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) offsets_[c + 1] = offsets_[c] + counts[c];
  items_.resize(offsets_[cells]);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::uint32_t i = 0; i < edges.size(); ++i) {
    walk(edges[i], [&](std::size_t c) {
      items_[fill[c]++] = i;
      return true;
    });
  }
}

// ---------------------------------------------------------------- FreeSpace

void FreeSpace::set_hull(Location& L) const {
  // The wedges are sorted by their start direction and have disjoint
  // interiors. They fit in a sector < 180 iff one of the gaps between
  // consecutive wedges (cyclically) exceeds 180; then the hull runs from the
  // wedge after that gap to the wedge before it.
  L.hull = HullKind::none;
  const std::uint32_t k = L.wedge_count;
  for (std::uint32_t g = 0; g < k; ++g) {
    const Wedge& before = wedges_[L.first_wedge + g];
    const Wedge& after = wedges_[L.first_wedge + (g + 1) % k];
    if (!gap_at_least_half_turn(before.r2, after.r1)) continue;
    if (k == 1 && same_direction(before.r2, after.r1)) continue;  // a full turn cannot happen
    L.hull = gap_exactly_half_turn(before.r2, after.r1) ? HullKind::flat : HullKind::convex;
    L.hull_start = after.r1;
    L.hull_end = before.r2;
    break;
  }
}

void FreeSpace::index_incidence() {
  incident_offsets_.assign(locations_.size() + 1, 0);
  for (const auto& e : edges_) {
    ++incident_offsets_[e.a + 1];
    ++incident_offsets_[e.b + 1];
  }
  for (std::size_t i = 0; i < locations_.size(); ++i) incident_offsets_[i + 1] += incident_offsets_[i];
  incident_.assign(incident_offsets_.back(), 0);
  std::vector<std::uint32_t> fill(incident_offsets_.begin(), incident_offsets_.end() - 1);
  for (std::uint32_t i = 0; i < edges_.size(); ++i) {
    incident_[fill[edges_[i].a]++] = i;
    incident_[fill[edges_[i].b]++] = i;
  }
}

void FreeSpace::build(std::vector<std::vector<IPoint>> rings, bool bounded) {
  bounded_ = bounded;
  patched_ = false;
  serial_ = next_serial();
  patched_from_ = 0;
  patch_old_of_new_.clear();
  patch_changed_.clear();
  patch_removed_.clear();
  // Simplified, the empty ones dropped (the others keep their order).
  input_serial_ = 0;
  ring_of_input_.assign(rings.size(), kNoIndex);
  std::uint32_t kept = 0;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    simplify_ring(rings[r]);
    if (rings[r].empty()) continue;
    ring_of_input_[r] = kept;
    if (kept != r) std::swap(rings[kept], rings[r]);
    ++kept;
  }
  rings.resize(kept);
  ring_hash_index_.clear();
  for (std::uint32_t r = 0; r < rings.size(); ++r) ring_hash_index_.emplace_back(ring_hash(rings[r]), r);
  std::sort(ring_hash_index_.begin(), ring_hash_index_.end());

  // 1. Unique locations.
  std::vector<IPoint> pts;
  for (const auto& r : rings) pts.insert(pts.end(), r.begin(), r.end());
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());

  // 2. Split ring edges at locations lying strictly inside them (T-junctions,
  // where one ring touches another's edge), so that every point where rings
  // meet is a location of each ring involved. Each ring vertex's location
  // index is kept along (ring_locs), and which vertices the split inserted.
  std::vector<std::vector<std::uint32_t>> ring_locs(rings.size());
  edge_starts_inserted_.clear();
  {
    // A grid of the points, built as degenerate edges, finds candidates fast.
    std::vector<BoundaryEdge> point_items(pts.size());
    for (std::uint32_t i = 0; i < pts.size(); ++i) point_items[i] = {i, i};
    EdgeGrid point_grid;
    point_grid.build(pts, point_items);
    auto loc_of = [&](IPoint p) {
      return static_cast<std::uint32_t>(std::lower_bound(pts.begin(), pts.end(), p) - pts.begin());
    };
    std::vector<std::uint32_t> hits;
    for (std::size_t r = 0; r < rings.size(); ++r) {
      auto& ring = rings[r];
      std::vector<IPoint> out;
      auto& locs = ring_locs[r];
      out.reserve(ring.size());
      locs.reserve(ring.size());
      const std::size_t n = ring.size();
      std::uint32_t loc_a = loc_of(ring[0]);
      const std::uint32_t loc_first = loc_a;
      for (std::size_t i = 0; i < n; ++i) {
        const IPoint a = ring[i], b = ring[(i + 1) % n];
        const std::uint32_t loc_b = i + 1 < n ? loc_of(b) : loc_first;
        out.push_back(a);
        locs.push_back(loc_a);
        edge_starts_inserted_.push_back(0);
        loc_a = loc_b;
        hits.clear();
        point_grid.for_each_near_segment(a, b, [&](std::uint32_t k) {
          const IPoint c = pts[k];
          if (!(c == a) && !(c == b) && orient(a, b, c) == 0 && strictly_between(a, b, c)) hits.push_back(k);
          return true;
        });
        if (hits.empty()) continue;
        std::sort(hits.begin(), hits.end());
        hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
        std::sort(hits.begin(), hits.end(),
                  [&](std::uint32_t u, std::uint32_t v) { return dist2(a, pts[u]) < dist2(a, pts[v]); });
        for (std::uint32_t k : hits) {
          out.push_back(pts[k]);
          locs.push_back(k);
          edge_starts_inserted_.push_back(1);
        }
      }
      ring.swap(out);
    }
  }

  // 3. Locations, edges (ring by ring, one per ring vertex: edge
  // ring_edge_offsets_[r] + i leaves vertex i of split ring r) and wedges.
  locations_.assign(pts.size(), Location{});
  for (std::size_t i = 0; i < pts.size(); ++i) locations_[i].p = pts[i];
  edges_.clear();
  ring_edge_offsets_.assign(1, 0);
  for (const auto& locs : ring_locs) {
    const std::size_t n = locs.size();
    for (std::size_t i = 0; i < n; ++i) edges_.push_back({locs[i], locs[(i + 1) % n]});
    ring_edge_offsets_.push_back(static_cast<std::uint32_t>(edges_.size()));
  }
  set_ring_boxes();
  set_ring_hulls();
  index_incidence();
  wedges_.clear();
  wedges_.reserve(edges_.size());
  for (std::uint32_t l = 0; l < locations_.size(); ++l) append_wedges(l);

  // 4. Spatial index.
  grid_.build(pts, edges_);
}

void FreeSpace::append_wedges(std::uint32_t loc) {
  // Where several corners meet, a blocked wedge runs from a leaving edge to
  // the NEXT arriving edge counter-clockwise, whichever ring it belongs to.
  // For rings that already pair up that way (each corner's wedge free of
  // other edges) this changes nothing; it also reads the other way of
  // splitting a pinch correctly: two holes of one blocked region touching at
  // a vertex (as a Clipper union gives them) claim 270 degrees each, yet the
  // sectors between their edges are the same two 90-degree blocked wedges.
  // So the wedges at a location depend on its incident edges alone (the
  // blocked side is left of each edge: seen from the location, a wedge runs
  // counter-clockwise from a leaving edge's direction to an arriving one's).
  Location& L = locations_[loc];
  L.first_wedge = static_cast<std::uint32_t>(wedges_.size());
  const IPoint p = L.p;
  for (std::uint32_t e : incident_edges(loc)) {
    if (edges_[e].a != loc) continue;
    const IPoint r1 = sub(locations_[edges_[e].b].p, p);
    bool any = false;
    IPoint best{};
    for (std::uint32_t f : incident_edges(loc)) {
      if (edges_[f].b != loc) continue;
      const IPoint d = sub(locations_[edges_[f].a].p, p);
      if (same_direction(d, r1)) continue;
      if (!any || angle_less_from(r1, d, best)) best = d;
      any = true;
    }
    wedges_.push_back(Wedge{r1, any ? best : r1});
  }
  std::sort(wedges_.begin() + L.first_wedge, wedges_.end(),
            [](const Wedge& x, const Wedge& y) { return angle_less(x.r1, y.r1); });
  L.wedge_count = static_cast<std::uint32_t>(wedges_.size() - L.first_wedge);
  set_hull(L);
}

int FreeSpace::edge_direction(std::uint32_t u, std::uint32_t v) const {
  for (std::uint32_t e : incident_edges(u)) {
    if (edges_[e].a == u && edges_[e].b == v) return 1;
    if (edges_[e].a == v && edges_[e].b == u) return -1;
  }
  return 0;
}

std::int64_t FreeSpace::find_location(IPoint p) const {
  auto it = std::lower_bound(locations_.begin(), locations_.end(), p,
                             [](const Location& l, const IPoint& q) { return l.p < q; });
  if (it == locations_.end() || !(it->p == p)) return -1;
  return it - locations_.begin();
}

bool FreeSpace::point_blocked_by_parity(IPoint p) const {
  // Crossings of the ray from p towards +x, with the half-open rule on y so
  // that a vertex on the ray's line is counted once. Each edge is counted once
  // even when the grid lists it in several cells.
  thread_local std::vector<std::uint32_t> candidates;
  candidates.clear();
  grid_.for_each_right_of(p, [&](std::uint32_t e) { candidates.push_back(e); });
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  bool odd = false;
  for (std::uint32_t e : candidates) {
    const IPoint u = edge_from(e), v = edge_to(e);
    if ((u.y > p.y) == (v.y > p.y)) continue;
    const int o = orient(u, v, p);
    if (v.y > u.y ? o > 0 : o < 0) odd = !odd;
  }
  // Inside an odd number of rings: with an outer boundary, that is inside the
  // walkable outline (free); without one, inside an obstacle (blocked).
  return odd != bounded_;
}

PointContext FreeSpace::classify(IPoint p) const {
  PointContext ctx;
  ctx.p = p;
  const std::int64_t loc = find_location(p);
  if (loc >= 0) {
    ctx.kind = PointContext::Kind::on_location;
    ctx.index = static_cast<std::uint32_t>(loc);
    return ctx;
  }
  bool found = false;
  grid_.for_each_near_point(p, [&](std::uint32_t e) {
    if (found) return;
    if (on_segment(edge_from(e), edge_to(e), p)) {
      found = true;
      ctx.kind = PointContext::Kind::on_edge;
      ctx.index = e;
    }
  });
  if (found) return ctx;
  // Inside: the triangle containing p says, when there is one (a point
  // location walk, cheaper than counting crossings); else parity.
  const int blocked = mesh_ ? mesh_->blocked_at(p, &ctx.mesh_triangle) : -1;
  if (blocked >= 0) {
    ctx.kind = blocked ? PointContext::Kind::blocked : PointContext::Kind::free;
    return ctx;
  }
  ctx.kind = point_blocked_by_parity(p) ? PointContext::Kind::blocked : PointContext::Kind::free;
  return ctx;
}

bool FreeSpace::passes_through(std::uint32_t loc, IPoint d) const {
  const Location& L = locations_[loc];
  switch (L.hull) {
    case HullKind::none:
      return false;
    case HullKind::flat:
      // The wedges fill a closed half-plane: only its bounding line passes.
      return cross_sign(d, L.hull_start) == 0;
    case HullKind::convex: {
      // The hull is under 180 degrees, so it lies in a closed side of the line
      // iff both of its bounding directions do.
      const int s1 = cross_sign(d, L.hull_start), s2 = cross_sign(d, L.hull_end);
      return (s1 >= 0 && s2 >= 0) || (s1 <= 0 && s2 <= 0);
    }
  }
  return false;
}

bool FreeSpace::direction_free(const PointContext& at, IPoint d) const {
  switch (at.kind) {
    case PointContext::Kind::free:
      return true;
    case PointContext::Kind::blocked:
      return false;
    case PointContext::Kind::on_edge: {
      // Blocked is left of the edge: d may not point strictly to the left.
      const IPoint dir = sub(edge_to(at.index), edge_from(at.index));
      return cross_sign(dir, d) <= 0;
    }
    case PointContext::Kind::on_location: {
      const Location& L = locations_[at.index];
      for (std::uint32_t k = 0; k < L.wedge_count; ++k) {
        const Wedge& w = wedges_[L.first_wedge + k];
        if (strictly_inside_wedge(d, w.r1, w.r2)) return false;
      }
      return true;
    }
  }
  return false;
}

bool FreeSpace::edge_blocks_segment(std::uint32_t e, IPoint a, IPoint b) const {
  const BoundaryEdge& E = edges_[e];
  const IPoint u = locations_[E.a].p, v = locations_[E.b].p;
  const int ou = orient(a, b, u), ov = orient(a, b, v);
  if (ou != 0 && ov != 0) {
    if (ou == ov) return false;
    const int oa = orient(u, v, a), ob = orient(u, v, b);
    return oa != 0 && ob != 0 && oa != ob;  // transversal crossing of both interiors
  }
  // An edge end on the segment's line: if it lies strictly inside the segment,
  // the location decides (fact 1).
  const IPoint d = sub(b, a);
  if (ou == 0 && strictly_between(a, b, u) && !passes_through(E.a, d)) return true;
  if (ov == 0 && strictly_between(a, b, v) && !passes_through(E.b, d)) return true;
  return false;
}

bool FreeSpace::segment_interior_clear(IPoint a, IPoint b) const {
  if (a == b) return true;
  return grid_.for_each_near_segment(a, b, [&](std::uint32_t e) { return !edge_blocks_segment(e, a, b); });
}

bool FreeSpace::segment_interior_clear_naive(IPoint a, IPoint b) const {
  if (a == b) return true;
  for (std::uint32_t e = 0; e < edges_.size(); ++e) {
    if (edge_blocks_segment(e, a, b)) return false;
  }
  return true;
}

bool FreeSpace::segment_clear_of_edges(IPoint a, IPoint b, std::span<const std::uint32_t> edges) const {
  if (a == b) return true;
  for (std::uint32_t e : edges) {
    if (edge_blocks_segment(e, a, b)) return false;
  }
  return true;
}

bool FreeSpace::segment_valid(IPoint a, IPoint b) const { return segment_valid(classify(a), classify(b)); }

bool FreeSpace::segment_valid(const PointContext& ca, const PointContext& cb) const {
  const IPoint a = ca.p, b = cb.p;
  if (ca.kind == PointContext::Kind::blocked || cb.kind == PointContext::Kind::blocked) return false;
  if (a == b) return true;
  if (!direction_free(ca, sub(b, a)) || !direction_free(cb, sub(a, b))) return false;
  if (!segment_interior_clear(a, b)) return false;
  // A segment between two free points that crosses nothing can still lie in
  // the blocked interior only if both ends are on the boundary; the direction
  // tests above exclude leaving into the interior, so it is free.
  return true;
}

std::uint64_t FreeSpace::next_serial() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

void FreeSpace::set_ring_boxes() {
  ring_boxes_.resize(ring_count());
  for (std::size_t r = 0; r < ring_boxes_.size(); ++r) {
    const std::uint32_t first = ring_edge_offsets_[r];
    const IPoint p0 = first < ring_edge_offsets_[r + 1] ? edge_from(first) : IPoint{};
    RingBox b{p0.x, p0.y, p0.x, p0.y};
    for (std::uint32_t e = first; e < ring_edge_offsets_[r + 1]; ++e) {
      const IPoint p = edge_from(e);
      b = {std::min(b.x0, p.x), std::min(b.y0, p.y), std::max(b.x1, p.x), std::max(b.y1, p.y)};
    }
    ring_boxes_[r] = b;
  }
}

void append_convex_hull(std::vector<IPoint>& points, std::vector<IPoint>& out) {
  std::sort(points.begin(), points.end(),
            [](IPoint a, IPoint b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) {
    out.insert(out.end(), points.begin(), points.end());
    return;
  }
  // The lower chain left to right, then the upper one back; a point that
  // does not turn strictly left is popped, so collinear ones go too.
  const std::size_t base = out.size();
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t chain = out.size();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const IPoint p = pass == 0 ? points[i] : points[points.size() - 1 - i];
      while (out.size() >= chain + 2 && orient(out[out.size() - 2], out.back(), p) <= 0) out.pop_back();
      out.push_back(p);
    }
    out.pop_back();  // the chain's last point starts the other chain
  }
  if (out.size() - base < 3) {  // all in line: the two ends
    out.resize(base);
    out.push_back(points.front());
    out.push_back(points.back());
  }
}

void FreeSpace::set_ring_hulls() {
  ring_hull_offsets_.assign(1, 0);
  ring_hull_points_.clear();
  std::vector<IPoint> points;
  for (std::size_t r = 0; r < ring_count(); ++r) {
    points.clear();
    for (std::uint32_t e = ring_edge_offsets_[r]; e < ring_edge_offsets_[r + 1]; ++e)
      points.push_back(edge_from(e));
    append_convex_hull(points, ring_hull_points_);
    ring_hull_offsets_.push_back(static_cast<std::uint32_t>(ring_hull_points_.size()));
  }
}

FreeSpace FreeSpace::rings_only() const {
  FreeSpace copy;
  copy.locations_ = locations_;
  copy.edges_ = edges_;
  copy.ring_edge_offsets_ = ring_edge_offsets_;
  return copy;
}

bool FreeSpace::ring_hulls_are_fresh() const {
  FreeSpace copy = rings_only();
  copy.set_ring_hulls();
  return copy.ring_hull_offsets_ == ring_hull_offsets_ && copy.ring_hull_points_ == ring_hull_points_;
}

std::size_t FreeSpace::ring_boxes_at(std::uint32_t loc, std::span<PointBox> out) const {
  const auto edges = incident_edges(loc);
  for (std::size_t k = 0; k < edges.size() && k < out.size(); ++k) {
    const RingBox& b = ring_boxes_[ring_of_edge(edges[k])];
    out[k] = {{b.x0, b.y0}, {b.x1, b.y1}};
  }
  return edges.size();
}

bool FreeSpace::ring_boxes_are_fresh() const {
  FreeSpace copy = rings_only();
  copy.set_ring_boxes();
  if (copy.ring_boxes_.size() != ring_boxes_.size()) return false;
  for (std::size_t r = 0; r < ring_boxes_.size(); ++r) {
    const RingBox &a = ring_boxes_[r], &b = copy.ring_boxes_[r];
    if (a.x0 != b.x0 || a.y0 != b.y0 || a.x1 != b.x1 || a.y1 != b.y1) return false;
  }
  return true;
}

std::vector<std::vector<IPoint>> FreeSpace::rings() const {
  std::vector<std::vector<IPoint>> out(ring_count());
  for (std::size_t r = 0; r < out.size(); ++r) {
    for (std::uint32_t e = ring_edge_offsets_[r]; e < ring_edge_offsets_[r + 1]; ++e)
      out[r].push_back(edge_from(e));
  }
  return out;
}

std::size_t FreeSpace::memory_bytes() const {
  std::size_t bytes =
      locations_.capacity() * sizeof(Location) + wedges_.capacity() * sizeof(Wedge) +
      edges_.capacity() * sizeof(BoundaryEdge) + incident_offsets_.capacity() * 4 + incident_.capacity() * 4 +
      grid_.memory_bytes() + ring_hash_index_.capacity() * 16 +
      (ring_edge_offsets_.capacity() + ring_of_input_.capacity()) * 4 +
      ring_boxes_.capacity() * sizeof(RingBox) + ring_hull_offsets_.capacity() * 4 +
      ring_hull_points_.capacity() * sizeof(IPoint) + edge_starts_inserted_.capacity() +
      (patch_old_of_new_.capacity() + patch_changed_.capacity() + patch_removed_.capacity()) * 4;
  if (mesh_) bytes += mesh_->memory_bytes();
  return bytes;
}

}  // namespace navcore::detail
