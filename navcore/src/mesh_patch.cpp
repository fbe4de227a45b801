// mesh_patch.cpp: carrying a visibility triangulation over to a changed free
// space by re-triangulating only a cavity around the change.
//
// The mesh is a constrained triangulation whose vertices are the free space's
// locations (in their order) and whose constrained edges are exactly its
// boundary edges. After an edit, let B be the closed box around every
// location that was removed or added, every location whose incident
// boundary edges differ, and the far ends of those edges (old and new). Then
//  - every boundary edge that differs has both ends in B, so it lies in B
//    (B is convex);
//  - the cavity C, the triangles meeting the open box B padded by one unit,
//    contains every triangle that meets B; a triangle outside C is disjoint
//    from B, so its vertices and edges are unchanged, and the cavity's
//    boundary edges (between C and the rest) miss B too: no removed location
//    is on them and no new location or edge touches them;
//  - the triangles of C cover B (inside the hull), so every new location and
//    edge lies strictly inside the cavity.
// The cavity is re-triangulated on its own: a constrained Delaunay
// triangulation of its remaining and new vertices, with its boundary edges
// and the new space's boundary edges among those vertices as constraints.
// Only the triangles on the cavity's side of its boundary are kept (a flood
// from the boundary that never crosses it; the rest of the local hull, holes
// of the cavity included, belongs to triangles that stay). Because the
// triangles of C meeting the open padded box form one edge-connected set
// (a path through the open box can avoid every vertex), one seed reaches the
// whole cavity around that box.
#include <algorithm>

#include "expansion.h"
#include "incremental.h"

namespace navcore::detail {

namespace {

bool triangle_meets_box(IPoint a, IPoint b, IPoint c, const ChangeBox& box) {
  return triangle_meets_box(a, b, c, IPoint{box.x0, box.y0}, IPoint{box.x1, box.y1});
}

std::uint64_t key(std::uint32_t u, std::uint32_t v) { return (static_cast<std::uint64_t>(u) << 32) | v; }

}  // namespace

bool VisibilityMesh::patch(const VisibilityMesh& old, const FreeSpace& fs0, const FreeSpace& fs1,
                           const SpaceChange& change) {
  usable_ = false;
  patched_ = false;
  const auto L0 = fs0.locations(), L1 = fs1.locations();
  if (!change.valid || !old.usable_ || old.tri_.points.size() != L0.size() || L1.size() < 3 ||
      change.new_of_old.size() != L0.size() || change.old_of_new.size() != L1.size())
    return false;
  const std::vector<std::uint32_t>& new_of_old = change.new_of_old;

  // 1. One box per changed location (with its incident edges, old and new),
  // remembering a seed for it: an old vertex there, else a new location.
  struct Item {
    ChangeBox box;
    std::uint32_t old_vertex, new_vertex;
  };
  std::vector<Item> items;
  auto item_of = [&](const FreeSpace& fs, std::uint32_t loc, ChangeBox& box) {
    box.add(fs.locations()[loc].p);
    for (std::uint32_t e : fs.incident_edges(loc)) {
      box.add(fs.edge_from(e));
      box.add(fs.edge_to(e));
    }
  };
  for (std::uint32_t j : change.changed) {
    if (!exact_as_double(L1[j].p)) return false;
    const IPoint p = L1[j].p;
    const std::uint32_t i = change.old_of_new[j];
    Item item{{p.x, p.y, p.x, p.y}, i, j};
    item_of(fs1, j, item.box);
    if (i != kNoIndex) item_of(fs0, i, item.box);
    items.push_back(item);
  }
  for (std::uint32_t i : change.removed) {
    const IPoint p = L0[i].p;
    Item item{{p.x, p.y, p.x, p.y}, i, kNoIndex};
    item_of(fs0, i, item.box);
    items.push_back(item);
  }
  const Triangulation& t0 = old.tri_;
  const std::uint32_t T0 = t0.triangle_count();
  if (items.empty()) {
    // Same locations, same edges: the old mesh as it is.
    *this = old;
    patched_ = true;
    return true;
  }
  std::vector<ChangeBox> item_boxes;
  for (const Item& item : items) item_boxes.push_back(item.box);
  std::vector<ChangeBox> padded = merge_overlapping_boxes(std::move(item_boxes));
  for (ChangeBox& b : padded) b = b.padded(1);
  auto meets_padded = [&](IPoint a, IPoint b, IPoint c) {
    return std::any_of(padded.begin(), padded.end(),
                       [&](const ChangeBox& x) { return triangle_meets_box(a, b, c, x); });
  };

  // 3. The cavity: triangles meeting a padded box, grown across shared edges
  // from a seed triangle per box (at a changed item inside it).
  auto p0 = [&](std::uint32_t h) { return L0[t0.triangles[h]].p; };
  std::vector<std::uint8_t> in_cavity(T0, 0);
  std::vector<std::uint32_t> cavity;
  for (const ChangeBox& box : padded) {
    const auto it = std::find_if(items.begin(), items.end(), [&](const Item& item) {
      return box.contains(item.new_vertex != kNoIndex ? L1[item.new_vertex].p : L0[item.old_vertex].p);
    });
    std::uint32_t seed = kNoIndex;
    if (it->old_vertex != kNoIndex) {
      seed = old.vertex_triangles_[old.vertex_offsets_[it->old_vertex]] / 3;
    } else {
      const IPoint q = L1[it->new_vertex].p;
      const TriangleLocation where = locate_point(t0, to_world(q), old.hint_for(q));
      if (where.kind == TriangleLocation::Kind::outside) return false;
      seed = where.kind == TriangleLocation::Kind::on_edge ? where.edge / 3 : where.triangle;
    }
    if (in_cavity[seed]) continue;
    in_cavity[seed] = 1;
    cavity.push_back(seed);
  }
  for (std::size_t k = 0; k < cavity.size(); ++k) {
    const std::uint32_t t = cavity[k];
    for (std::uint32_t s = 0; s < 3; ++s) {
      const std::uint32_t g = t0.twins[3 * t + s];
      if (g == kNoIndex || in_cavity[g / 3]) continue;
      const std::uint32_t n = g / 3;
      if (!meets_padded(p0(3 * n), p0(3 * n + 1), p0(3 * n + 2))) continue;
      in_cavity[n] = 1;
      cavity.push_back(n);
    }
  }
  // Past a quarter of the mesh a build is about as cheap and simpler.
  if (cavity.size() > T0 / 4 + 64) return false;

  // 4. The cavity's vertices (local numbering) and its boundary half-edges
  // (cavity triangle on their left; hull edges included).
  std::vector<std::uint32_t> local_of_new(L1.size(), kNoIndex);
  std::vector<std::uint32_t> new_of_local;
  auto local = [&](std::uint32_t v_new) {
    if (local_of_new[v_new] == kNoIndex) {
      local_of_new[v_new] = static_cast<std::uint32_t>(new_of_local.size());
      new_of_local.push_back(v_new);
    }
    return local_of_new[v_new];
  };
  struct BoundaryHalfEdge {
    std::uint32_t old_half_edge;  // in a cavity triangle
    std::uint32_t u, v;           // local ends
  };
  std::vector<BoundaryHalfEdge> boundary;
  for (std::uint32_t t : cavity) {
    for (std::uint32_t s = 0; s < 3; ++s) {
      const std::uint32_t h = 3 * t + s;
      const std::uint32_t vn = new_of_old[t0.triangles[h]];
      if (vn != kNoIndex) local(vn);
      const std::uint32_t g = t0.twins[h];
      if (g != kNoIndex && in_cavity[g / 3]) continue;
      const std::uint32_t wn = new_of_old[t0.triangles[next_half_edge(h)]];
      // A removed location on the cavity's boundary: only a hull vertex can be
      // one (every other's triangles all meet the box), and the hull changes.
      if (vn == kNoIndex || wn == kNoIndex) return false;
      boundary.push_back({h, local(vn), local(wn)});
    }
  }
  for (std::uint32_t j : change.changed) {
    if (change.old_of_new[j] == kNoIndex) local(j);
  }
  const auto n_local = static_cast<std::uint32_t>(new_of_local.size());

  // 5. Constraints: the cavity's boundary and the new space's boundary edges
  // among the cavity's vertices.
  std::vector<PointIndexPair> segments;
  std::vector<std::uint64_t> boundary_keys;
  for (const BoundaryHalfEdge& b : boundary) {
    segments.emplace_back(std::min(b.u, b.v), std::max(b.u, b.v));
    boundary_keys.push_back(key(b.u, b.v));
  }
  std::sort(boundary_keys.begin(), boundary_keys.end());
  auto is_cavity_boundary = [&](std::uint32_t a, std::uint32_t b) {
    return std::binary_search(boundary_keys.begin(), boundary_keys.end(), key(a, b)) ||
           std::binary_search(boundary_keys.begin(), boundary_keys.end(), key(b, a));
  };
  for (std::uint32_t a = 0; a < n_local; ++a) {
    for (std::uint32_t e : fs1.incident_edges(new_of_local[a])) {
      const BoundaryEdge& be = fs1.edges()[e];
      const std::uint32_t other = be.a == new_of_local[a] ? be.b : be.a;
      const std::uint32_t b = local_of_new[other];
      if (b != kNoIndex && a < b) segments.emplace_back(a, b);
    }
  }
  std::sort(segments.begin(), segments.end());
  segments.erase(std::unique(segments.begin(), segments.end()), segments.end());
  std::vector<Vec2> pts(n_local);
  for (std::uint32_t a = 0; a < n_local; ++a) pts[a] = to_world(L1[new_of_local[a]].p);
  Triangulation lt;
  if (!constrained_delaunay(pts, segments, {}, &lt).is_ok() || lt.points.size() != n_local) return false;

  // 6. Keep the local triangles on the cavity's side of its boundary.
  const std::uint32_t LT = lt.triangle_count();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> local_half_edges(3 * LT);
  for (std::uint32_t h = 0; h < 3 * LT; ++h)
    local_half_edges[h] = {key(lt.triangles[h], lt.triangles[next_half_edge(h)]), h};
  std::sort(local_half_edges.begin(), local_half_edges.end());
  auto local_half_edge = [&](std::uint32_t a, std::uint32_t b) {
    const auto it = std::lower_bound(local_half_edges.begin(), local_half_edges.end(),
                                     std::pair<std::uint64_t, std::uint32_t>{key(a, b), 0});
    return it != local_half_edges.end() && it->first == key(a, b) ? it->second : kNoIndex;
  };
  std::vector<std::uint8_t> kept(LT, 0);
  std::vector<std::uint32_t> queue;
  std::vector<std::uint32_t> boundary_local(boundary.size());
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const std::uint32_t h = local_half_edge(boundary[k].u, boundary[k].v);
    if (h == kNoIndex) return false;
    boundary_local[k] = h;
    if (!kept[h / 3]) {
      kept[h / 3] = 1;
      queue.push_back(h / 3);
    }
  }
  while (!queue.empty()) {
    const std::uint32_t t = queue.back();
    queue.pop_back();
    for (std::uint32_t s = 0; s < 3; ++s) {
      const std::uint32_t h = 3 * t + s;
      if (is_cavity_boundary(lt.triangles[h], lt.triangles[next_half_edge(h)])) continue;
      const std::uint32_t g = lt.twins[h];
      if (g == kNoIndex) return false;  // the flood left the cavity: its boundary is not closed
      if (!kept[g / 3]) {
        kept[g / 3] = 1;
        queue.push_back(g / 3);
      }
    }
  }
  // Every vertex of the cavity must be a corner of a kept triangle (a new
  // location outside the old hull is not).
  {
    std::vector<std::uint8_t> covered(n_local, 0);
    for (std::uint32_t t = 0; t < LT; ++t) {
      if (!kept[t]) continue;
      for (std::uint32_t s = 0; s < 3; ++s) covered[lt.triangles[3 * t + s]] = 1;
    }
    if (std::find(covered.begin(), covered.end(), 0) != covered.end()) return false;
  }

  // 7. Assemble in place: the old arrays copied with their vertices
  // renumbered, the kept local triangles written into the cavity's slots
  // (past the end when there are more of them). Slots left over are filled
  // below by moving the last triangles into them.
  std::vector<std::uint32_t> kept_local;
  for (std::uint32_t t = 0; t < LT; ++t) {
    if (kept[t]) kept_local.push_back(t);
  }
  std::sort(cavity.begin(), cavity.end());
  const std::size_t K = kept_local.size(), Cn = cavity.size();
  std::vector<std::uint32_t> slot_of_local(LT, kNoIndex);
  for (std::size_t i = 0; i < K; ++i)
    slot_of_local[kept_local[i]] = i < Cn ? cavity[i] : T0 + static_cast<std::uint32_t>(i - Cn);
  auto new_half_edge_of_local = [&](std::uint32_t h) { return 3 * slot_of_local[h / 3] + h % 3; };
  const std::uint32_t T_grown =
      std::max(T0, T0 + static_cast<std::uint32_t>(K) - static_cast<std::uint32_t>(std::min(K, Cn)));
  tri_.triangles = t0.triangles;
  tri_.twins = t0.twins;
  tri_.constrained = t0.constrained;
  free_ = old.free_;
  tri_.triangles.resize(3 * static_cast<std::size_t>(T_grown));
  tri_.twins.resize(3 * static_cast<std::size_t>(T_grown));
  tri_.constrained.resize(3 * static_cast<std::size_t>(T_grown));
  free_.resize(T_grown);
  if (L1.size() != L0.size() || !change.removed.empty()) {
    // Removed vertices belong to cavity triangles only, which are overwritten.
    for (std::uint32_t& v : tri_.triangles) v = new_of_old[v];
  }
  std::vector<std::uint32_t> new_slots;
  for (std::uint32_t t : kept_local) {
    const std::uint32_t nt = slot_of_local[t];
    new_slots.push_back(nt);
    for (std::uint32_t s = 0; s < 3; ++s) {
      const std::uint32_t h = 3 * t + s, nh = 3 * nt + s;
      const std::uint32_t u = new_of_local[lt.triangles[h]],
                          w = new_of_local[lt.triangles[next_half_edge(h)]];
      tri_.triangles[nh] = u;
      tri_.constrained[nh] = fs1.edge_direction(u, w) != 0 ? 1 : 0;
      if (!is_cavity_boundary(lt.triangles[h], lt.triangles[next_half_edge(h)]))
        tri_.twins[nh] = new_half_edge_of_local(lt.twins[h]);
    }
  }
  // Across the cavity's boundary: the kept half-edge and the outside one.
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const std::uint32_t nh = new_half_edge_of_local(boundary_local[k]);
    const std::uint32_t outside = t0.twins[boundary[k].old_half_edge];
    tri_.twins[nh] = outside;
    if (outside != kNoIndex) tri_.twins[outside] = nh;
  }

  // 8. Free labels of the new triangles, as build() gives them, the old
  // triangles' labels coming in across the cavity's boundary.
  label_free(fs1, new_slots);

  // 9. Slots left over (fewer new triangles than the cavity had), highest
  // first: the last triangle moves in, its neighbours follow.
  std::uint32_t T1 = T_grown;
  for (std::size_t i = Cn; i-- > K;) {
    const std::uint32_t hole = cavity[i];
    const std::uint32_t last = --T1;
    if (hole == last) continue;
    for (std::uint32_t s = 0; s < 3; ++s) {
      const std::uint32_t from = 3 * last + s, to = 3 * hole + s;
      tri_.triangles[to] = tri_.triangles[from];
      tri_.constrained[to] = tri_.constrained[from];
      tri_.twins[to] = tri_.twins[from];
      if (tri_.twins[to] != kNoIndex) tri_.twins[tri_.twins[to]] = to;
    }
    free_[hole] = free_[last];
  }
  tri_.triangles.resize(3 * static_cast<std::size_t>(T1));
  tri_.twins.resize(3 * static_cast<std::size_t>(T1));
  tri_.constrained.resize(3 * static_cast<std::size_t>(T1));
  free_.resize(T1);
  tri_.inside.assign(T1, 0);
  tri_.points.resize(L1.size());
  for (std::size_t j = 0; j < L1.size(); ++j) tri_.points[j] = to_world(L1[j].p);

  tri_.hull.clear();
  for (std::uint32_t v : t0.hull) {
    if (new_of_old[v] != kNoIndex) tri_.hull.push_back(new_of_old[v]);
  }
  index_vertices_after_patch(old, L1, change.old_of_new, in_cavity, cavity);
  usable_ = true;
  patched_ = true;
  return true;
}

}  // namespace navcore::detail
