// delaunay.cpp: Delaunay triangulation of a point set, Gabriel graph, RNG.
//
// Algorithm: randomized incremental insertion (Guibas, Knuth & Sharir 1992)
// in a biased randomized insertion order (Amenta, Choi & Rote 2003): the
// points are shuffled, cut into rounds of doubling size, and each round is
// sorted along a Hilbert curve, so consecutive insertions are close and the
// visibility walk from the previous insertion is short, while the rounds keep
// the randomized analysis (O(n log n) expected). Each insertion splits the
// triangle (or edge) holding the point, or attaches it to the visible hull
// edges, then restores the Delaunay property by Lawson flips, which only
// ever involve triangles incident to the new point.
//
// Degeneracies. Exact predicates decide everything. A point on an edge splits
// it (2 -> 4 triangles); a point collinear with a hull edge but outside the
// hull does not see that edge (visibility is strict), so no flat triangle is
// ever made; cocircular quadruples are left unflipped (incircle == 0 is
// legal), which yields one valid Delaunay triangulation chosen by the fixed
// insertion order. All-collinear input has no triangles; its Delaunay graph is
// the path along the line.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "delaunay_mesh.h"
#include "robust_predicates.h"

namespace navcore {
namespace detail {
namespace {

std::string point_text(std::span<const Vec2> pts, std::uint32_t i) {
  return "point " + std::to_string(i) + " (" + std::to_string(pts[i].x) + ", " + std::to_string(pts[i].y) +
         ")";
}

/// Hilbert-curve index of (x, y) on a 2^16 x 2^16 grid: the classic
/// quadrant-by-quadrant construction, rotating/reflecting the sub-square so
/// that the curve stays continuous.
std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y) {
  constexpr std::uint32_t n = 1u << 16;
  std::uint64_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (x & s) ? 1u : 0u;
    const std::uint32_t ry = (y & s) ? 1u : 0u;
    d += static_cast<std::uint64_t>(s) * s * ((3u * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

/// The biased randomized insertion order.
std::vector<std::uint32_t> brio_order(std::span<const Vec2> pts) {
  const std::uint32_t n = static_cast<std::uint32_t>(pts.size());
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::uint64_t seed = 0x5eed5eedull;
  for (std::uint32_t i = n; i > 1; --i) {  // Fisher-Yates
    const std::uint32_t j = static_cast<std::uint32_t>(splitmix64(seed) % i);
    std::swap(order[i - 1], order[j]);
  }
  double minx = pts[0].x, maxx = pts[0].x, miny = pts[0].y, maxy = pts[0].y;
  for (const Vec2& p : pts) {
    minx = std::min(minx, p.x);
    maxx = std::max(maxx, p.x);
    miny = std::min(miny, p.y);
    maxy = std::max(maxy, p.y);
  }
  const double span = std::max(maxx - minx, maxy - miny);
  const double scale = span > 0.0 ? 65535.0 / span : 0.0;
  std::vector<std::uint64_t> key(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto gx = static_cast<std::uint32_t>(std::clamp((pts[i].x - minx) * scale, 0.0, 65535.0));
    const auto gy = static_cast<std::uint32_t>(std::clamp((pts[i].y - miny) * scale, 0.0, 65535.0));
    key[i] = hilbert_index(gx, gy);
  }
  // Rounds [0, n/2^k), ..., [n/4, n/2), [n/2, n): each about as large as all
  // the earlier ones together.
  std::vector<std::uint32_t> ends;
  for (std::uint32_t e = n; e > 0; e /= 2) {
    ends.push_back(e);
    if (e < 128) break;
  }
  std::reverse(ends.begin(), ends.end());
  std::uint32_t lo = 0;
  for (std::uint32_t hi : ends) {
    std::sort(order.begin() + lo, order.begin() + hi, [&](std::uint32_t a, std::uint32_t b) {
      return key[a] < key[b] || (key[a] == key[b] && a < b);
    });
    lo = hi;
  }
  return order;
}

std::vector<std::uint32_t> lexicographic_order(std::span<const Vec2> pts) {
  std::vector<std::uint32_t> order(pts.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return pts[a].x < pts[b].x ||
           (pts[a].x == pts[b].x && (pts[a].y < pts[b].y || (pts[a].y == pts[b].y && a < b)));
  });
  return order;
}

}  // namespace

Status validate_point_set(std::span<const Vec2> pts) {
  if (pts.size() > (std::size_t{1} << 31)) return Status::invalid("more than 2^31 points");
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    const Vec2 p = pts[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return Status::invalid(point_text(pts, i) + " is not finite");
    if (std::fabs(p.x) > kMaxCoordinate || std::fabs(p.y) > kMaxCoordinate) {
      return Status::invalid(point_text(pts, i) + " exceeds the coordinate limit 1e9");
    }
  }
  const std::vector<std::uint32_t> order = lexicographic_order(pts);
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (pts[order[k - 1]] == pts[order[k]]) {
      const std::uint32_t i = std::min(order[k - 1], order[k]), j = std::max(order[k - 1], order[k]);
      return Status::invalid("points " + std::to_string(i) + " and " + std::to_string(j) +
                             " are the same point (" + std::to_string(pts[i].x) + ", " +
                             std::to_string(pts[i].y) + ")");
    }
  }
  return Status::success();
}

std::uint32_t DelaunayMesh::new_triangle() {
  const std::uint32_t t = triangle_slots();
  v.resize(v.size() + 3, kGhost);
  tw.resize(tw.size() + 3, kNoIndex);
  if (!con.empty()) {
    con.resize(v.size(), kNoIndex);
    ring_parity.resize(v.size(), 0);
  }
  return t;
}

void DelaunayMesh::set_triangle(std::uint32_t t, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  v[3 * t] = a;
  v[3 * t + 1] = b;
  v[3 * t + 2] = c;
}

std::uint32_t DelaunayMesh::find_half_edge(std::uint32_t a, std::uint32_t b) const {
  const std::uint32_t start = vhe[a];
  std::uint32_t h = start;
  do {
    if (v[nxt(h)] == b) return h;
    h = tw[prv(h)];  // the next half-edge leaving a, counter-clockwise
  } while (h != start);
  return kNoIndex;
}

void DelaunayMesh::flip(std::uint32_t h) {
  const std::uint32_t g = tw[h];
  const std::uint32_t t1 = h / 3, t2 = g / 3;
  const std::uint32_t a = v[h], b = v[nxt(h)], c = v[prv(h)], d = v[prv(g)];
  const std::uint32_t e_bc = tw[nxt(h)], e_ca = tw[prv(h)], e_ad = tw[nxt(g)], e_db = tw[prv(g)];
  std::uint32_t c_bc = 0, c_ca = 0, c_ad = 0, c_db = 0;
  std::uint8_t r_bc = 0, r_ca = 0, r_ad = 0, r_db = 0;
  const bool constrained = !con.empty();
  if (constrained) {
    c_bc = con[nxt(h)], c_ca = con[prv(h)], c_ad = con[nxt(g)], c_db = con[prv(g)];
    r_bc = ring_parity[nxt(h)], r_ca = ring_parity[prv(h)], r_ad = ring_parity[nxt(g)],
    r_db = ring_parity[prv(g)];
  }
  set_triangle(t1, c, a, d);  // c->a, a->d, d->c
  set_triangle(t2, d, b, c);  // d->b, b->c, c->d
  link(3 * t1, e_ca);
  link(3 * t1 + 1, e_ad);
  link(3 * t2, e_db);
  link(3 * t2 + 1, e_bc);
  link(3 * t1 + 2, 3 * t2 + 2);
  if (constrained) {
    con[3 * t1] = c_ca, con[3 * t1 + 1] = c_ad, con[3 * t2] = c_db, con[3 * t2 + 1] = c_bc;
    con[3 * t1 + 2] = con[3 * t2 + 2] = kNoIndex;
    ring_parity[3 * t1] = r_ca, ring_parity[3 * t1 + 1] = r_ad, ring_parity[3 * t2] = r_db,
                    ring_parity[3 * t2 + 1] = r_bc;
    ring_parity[3 * t1 + 2] = ring_parity[3 * t2 + 2] = 0;
  }
  vhe[c] = 3 * t1;
  vhe[a] = 3 * t1 + 1;
  vhe[d] = 3 * t2;
  vhe[b] = 3 * t2 + 1;
}

void DelaunayMesh::build(std::span<const Vec2> points) {
  pts = points;
  const std::uint32_t n = static_cast<std::uint32_t>(points.size());
  v.clear(), tw.clear(), con.clear(), ring_parity.clear(), line.clear();
  vhe.assign(n, kNoIndex);
  collinear = true;
  if (n < 3) {
    line = lexicographic_order(points);
    return;
  }
  std::vector<std::uint32_t> order = brio_order(points);
  // The first triangle: the first point off the line of the first two.
  std::size_t k = 2;
  while (k < n && orient2d(pts[order[0]], pts[order[1]], pts[order[k]]) == 0) ++k;
  if (k == n) {
    // Collinear: along a line the lexicographic order is the order on the line.
    line = lexicographic_order(points);
    return;
  }
  collinear = false;
  std::swap(order[2], order[k]);
  std::uint32_t a = order[0], b = order[1], c = order[2];
  if (orient2d(pts[a], pts[b], pts[c]) < 0) std::swap(b, c);
  v.reserve(6 * std::size_t{n} + 6), tw.reserve(6 * std::size_t{n} + 6);
  const std::uint32_t t = new_triangle();
  const std::uint32_t gab = new_triangle(), gbc = new_triangle(), gca = new_triangle();
  set_triangle(t, a, b, c);
  set_triangle(gab, b, a, kGhost);
  set_triangle(gbc, c, b, kGhost);
  set_triangle(gca, a, c, kGhost);
  link(3 * t, 3 * gab);
  link(3 * t + 1, 3 * gbc);
  link(3 * t + 2, 3 * gca);
  // Ghost (y, x, G) slot 1 (x -> G) meets the slot 2 (G -> x) of the ghost
  // whose base starts at x.
  link(3 * gab + 1, 3 * gca + 2);  // a -> G  |  G -> a
  link(3 * gbc + 1, 3 * gab + 2);  // b -> G  |  G -> b
  link(3 * gca + 1, 3 * gbc + 2);  // c -> G  |  G -> c
  vhe[a] = 3 * t, vhe[b] = 3 * t + 1, vhe[c] = 3 * t + 2;
  last_ = t;
  for (std::size_t i = 3; i < n; ++i) insert(order[i]);
}

void DelaunayMesh::insert(std::uint32_t p) {
  const Vec2 q = pts[p];
  // Visibility walk, remembering the edge it came through (p is strictly on
  // its inner side, no need to test it) and starting each triangle's tests
  // at a random edge: in a Delaunay triangulation the walk cannot cycle
  // (Edelsbrunner 1989), the randomization only evens out the cost.
  std::uint32_t t = last_, came = kNoIndex;
  for (;;) {
    const std::uint32_t r = static_cast<std::uint32_t>(splitmix64(rng_) % 3);
    bool moved = false;
    int zeros = 0;
    std::uint32_t zero_edge = kNoIndex;
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t h = 3 * t + (r + k) % 3;
      if (h == came) continue;
      const int o = orient2d(pts[v[h]], pts[v[nxt(h)]], q);
      if (o < 0) {
        const std::uint32_t g = tw[h];
        if (is_ghost(g / 3)) {
          insert_outside(g / 3, p);
          legalize();
          return;
        }
        came = g;
        t = g / 3;
        moved = true;
        break;
      }
      if (o == 0) ++zeros, zero_edge = h;
    }
    if (moved) continue;
    // p is in the closed triangle t; two zero tests would mean p equals a
    // vertex, excluded by the duplicate check.
    if (zeros == 0) {
      split_triangle(t, p);
    } else {
      split_edge(zero_edge, p);
    }
    legalize();
    return;
  }
}

void DelaunayMesh::split_triangle(std::uint32_t t, std::uint32_t p) {
  const std::uint32_t a = v[3 * t], b = v[3 * t + 1], c = v[3 * t + 2];
  const std::uint32_t e_ab = tw[3 * t], e_bc = tw[3 * t + 1], e_ca = tw[3 * t + 2];
  const std::uint32_t t1 = new_triangle(), t2 = new_triangle();
  set_triangle(t, a, b, p);
  set_triangle(t1, b, c, p);
  set_triangle(t2, c, a, p);
  link(3 * t, e_ab);
  link(3 * t1, e_bc);
  link(3 * t2, e_ca);
  link(3 * t + 1, 3 * t1 + 2);   // b -> p | p -> b
  link(3 * t1 + 1, 3 * t2 + 2);  // c -> p | p -> c
  link(3 * t2 + 1, 3 * t + 2);   // a -> p | p -> a
  vhe[a] = 3 * t, vhe[b] = 3 * t1, vhe[c] = 3 * t2, vhe[p] = 3 * t + 2;
  stack_.push_back(3 * t);
  stack_.push_back(3 * t1);
  stack_.push_back(3 * t2);
  last_ = t;
}

void DelaunayMesh::split_edge(std::uint32_t h, std::uint32_t p) {
  const std::uint32_t t = h / 3, g = tw[h], tg = g / 3;
  const std::uint32_t a = v[h], b = v[nxt(h)], c = v[prv(h)];
  const std::uint32_t e_bc = tw[nxt(h)], e_ca = tw[prv(h)];
  const std::uint32_t e_ad = tw[nxt(g)], e_db = tw[prv(g)];
  const bool ghost = is_ghost(tg);  // then g is the ghost's slot 0, b -> a
  const std::uint32_t d = v[prv(g)];
  const std::uint32_t t1 = new_triangle(), t3 = new_triangle();
  set_triangle(t, c, a, p);   // c->a, a->p, p->c
  set_triangle(t1, b, c, p);  // b->c, c->p, p->b
  link(3 * t, e_ca);
  link(3 * t1, e_bc);
  link(3 * t + 2, 3 * t1 + 1);
  if (!ghost) {
    set_triangle(tg, a, d, p);  // a->d, d->p, p->a
    set_triangle(t3, d, b, p);  // d->b, b->p, p->d
    link(3 * tg, e_ad);
    link(3 * t3, e_db);
    link(3 * tg + 1, 3 * t3 + 2);
    link(3 * t + 1, 3 * tg + 2);   // a -> p | p -> a
    link(3 * t3 + 1, 3 * t1 + 2);  // b -> p | p -> b
    vhe[d] = 3 * t3;
    stack_.push_back(3 * tg);
    stack_.push_back(3 * t3);
  } else {
    // Ghost (b, a, G) becomes ghosts (p, a, G) and (b, p, G): here e_ad is
    // the twin of a -> G and e_db that of G -> b.
    set_triangle(tg, p, a, kGhost);  // p->a, a->G, G->p
    set_triangle(t3, b, p, kGhost);  // b->p, p->G, G->b
    link(3 * tg + 1, e_ad);
    link(3 * t3 + 2, e_db);
    link(3 * tg + 2, 3 * t3 + 1);
    link(3 * t + 1, 3 * tg);   // a -> p | p -> a
    link(3 * t3, 3 * t1 + 2);  // b -> p | p -> b
  }
  vhe[a] = 3 * t + 1, vhe[b] = 3 * t1, vhe[c] = 3 * t, vhe[p] = 3 * t + 2;
  stack_.push_back(3 * t);
  stack_.push_back(3 * t1);
  last_ = t;
}

void DelaunayMesh::insert_outside(std::uint32_t g0, std::uint32_t p) {
  const Vec2 q = pts[p];
  // Ghost (x, y, G) is visible when p lies strictly left of x -> y, i.e.
  // strictly outside the hull edge y -> x. The visible hull edges form one
  // chain (the hull is convex and has positive area); walk it both ways.
  auto visible = [&](std::uint32_t g) { return orient2d(pts[v[3 * g]], pts[v[3 * g + 1]], q) > 0; };
  const std::uint32_t limit = triangle_slots();
  std::uint32_t first = g0, last = g0;
  for (std::uint32_t i = 0; i < limit; ++i) {
    const std::uint32_t before = tw[3 * first + 2] / 3;
    if (before == last || !visible(before)) break;
    first = before;
  }
  for (std::uint32_t i = 0; i < limit; ++i) {
    const std::uint32_t after = tw[3 * last + 1] / 3;
    if (after == first || !visible(after)) break;
    last = after;
  }
  const std::uint32_t before_he = tw[3 * first + 2];  // x_first -> G in the ghost before the chain
  const std::uint32_t after_he = tw[3 * last + 1];    // G -> y_last in the ghost after it
  const std::uint32_t x_first = v[3 * first], y_last = v[3 * last + 1];
  // Each visible ghost (x, y, G) becomes the finite (x, y, p), counter-
  // clockwise because p is left of x -> y; the ghost-ghost edges inside the
  // chain become the finite edges y - p.
  for (std::uint32_t g = first;; g = tw[3 * g + 1] / 3) {
    v[3 * g + 2] = p;
    stack_.push_back(3 * g);
    if (g == last) break;
  }
  const std::uint32_t n1 = new_triangle(), n2 = new_triangle();
  set_triangle(n1, x_first, p, kGhost);  // x_first->p, p->G, G->x_first
  set_triangle(n2, p, y_last, kGhost);   // p->y_last, y_last->G, G->p
  link(3 * n1, 3 * first + 2);
  link(3 * n1 + 2, before_he);
  link(3 * n1 + 1, 3 * n2 + 2);
  link(3 * n2, 3 * last + 1);
  link(3 * n2 + 1, after_he);
  vhe[p] = 3 * first + 2;
  last_ = first;
}

void DelaunayMesh::legalize() {
  // Every stacked half-edge x -> y lies in a triangle (x, y, p) with p the
  // new point; flipping an illegal one creates two new edges opposite p.
  while (!stack_.empty()) {
    const std::uint32_t h = stack_.back();
    stack_.pop_back();
    const std::uint32_t g = tw[h];
    if (is_ghost(g / 3)) continue;  // hull edges are always Delaunay
    if (!con.empty() && con[h] != kNoIndex) continue;
    const std::uint32_t a = v[h], b = v[nxt(h)], c = v[prv(h)], d = v[prv(g)];
    if (incircle(pts[a], pts[b], pts[c], pts[d]) <= 0) continue;
    const std::uint32_t t1 = h / 3, t2 = g / 3;
    flip(h);                       // t1 = (c, a, d), t2 = (d, b, c)
    stack_.push_back(3 * t1 + 1);  // a -> d
    stack_.push_back(3 * t2);      // d -> b
  }
}

void DelaunayMesh::export_to(Triangulation* out) const {
  out->points.assign(pts.begin(), pts.end());
  out->triangles.clear(), out->twins.clear(), out->hull.clear(), out->constrained.clear(),
      out->inside.clear();
  if (collinear) {
    out->hull = line;
    return;
  }
  const std::uint32_t slots = triangle_slots();
  std::vector<std::uint32_t> id(slots, kNoIndex);
  std::uint32_t count = 0, some_ghost = kNoIndex;
  for (std::uint32_t t = 0; t < slots; ++t) {
    if (is_ghost(t)) {
      some_ghost = t;
    } else {
      id[t] = count++;
    }
  }
  out->triangles.reserve(3 * std::size_t{count});
  out->twins.reserve(3 * std::size_t{count});
  if (!con.empty()) out->constrained.reserve(3 * std::size_t{count});
  for (std::uint32_t t = 0; t < slots; ++t) {
    if (is_ghost(t)) continue;
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t h = 3 * t + k, g = tw[h];
      out->triangles.push_back(v[h]);
      out->twins.push_back(is_ghost(g / 3) ? kNoIndex : 3 * id[g / 3] + g % 3);
      if (!con.empty()) out->constrained.push_back(con[h] != kNoIndex ? 1 : 0);
    }
  }
  // Ghost bases chain clockwise around the hull: (x, y, G) then (y, z, G).
  std::vector<std::uint32_t> cw;
  for (std::uint32_t g = some_ghost;;) {
    cw.push_back(v[3 * g]);
    g = tw[3 * g + 1] / 3;
    if (g == some_ghost) break;
  }
  out->hull.assign(cw.rbegin(), cw.rend());
}

}  // namespace detail

// ---------------------------------------------------------------------------
// Public functions

Status delaunay_triangulation(std::span<const Vec2> points, Triangulation* out) {
  if (out == nullptr) return Status::invalid("delaunay_triangulation: null output");
  if (Status s = detail::validate_point_set(points); !s) return s;
  detail::DelaunayMesh mesh;
  mesh.build(points);
  mesh.export_to(out);
  return Status::success();
}

std::vector<PointIndexPair> triangulation_edges(const Triangulation& tri) {
  std::vector<PointIndexPair> edges;
  if (tri.triangles.empty()) {
    for (std::size_t k = 1; k < tri.hull.size(); ++k) {
      edges.emplace_back(std::min(tri.hull[k - 1], tri.hull[k]), std::max(tri.hull[k - 1], tri.hull[k]));
    }
  } else {
    edges.reserve(tri.triangles.size() / 2 + tri.hull.size());
    for (std::uint32_t h = 0; h < tri.triangles.size(); ++h) {
      if (tri.twins[h] != kNoIndex && tri.twins[h] < h) continue;
      const std::uint32_t a = tri.triangles[h], b = tri.triangles[next_half_edge(h)];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

Status delaunay_edges(std::span<const Vec2> points, std::vector<PointIndexPair>* edges) {
  if (edges == nullptr) return Status::invalid("delaunay_edges: null output");
  Triangulation tri;
  if (Status s = delaunay_triangulation(points, &tri); !s) return s;
  *edges = triangulation_edges(tri);
  return Status::success();
}

// Gabriel test on a Delaunay edge ab. Claim: if some point r != a, b lies in
// the closed disk D with diameter ab, then so does the apex c of the Delaunay
// triangle abc on r's side of ab. Proof: r is not on the line ab (D meets it
// in the segment ab, which holds no point besides a and b since ab is an edge
// of a triangulation), say left of ab, and abc is the left triangle (a hull
// edge has points on one side only). If c were outside D, the angle acb would
// be acute, so the circumcentre of abc lies left of ab, farther than the
// midpoint of ab; then the left half of D lies inside the circumdisk except
// for a and b, so r would lie strictly inside the circumcircle of a Delaunay
// triangle, a contradiction. Hence testing the apexes suffices, and GG is
// computed in O(n) from the triangulation.
std::vector<PointIndexPair> gabriel_edges(const Triangulation& dt) {
  if (dt.triangles.empty()) return triangulation_edges(dt);  // a path: every edge is Gabriel
  std::vector<PointIndexPair> edges;
  const auto& P = dt.points;
  for (std::uint32_t h = 0; h < dt.triangles.size(); ++h) {
    const std::uint32_t g = dt.twins[h];
    if (g != kNoIndex && g < h) continue;
    const std::uint32_t a = dt.triangles[h], b = dt.triangles[next_half_edge(h)];
    const std::uint32_t c = dt.triangles[prev_half_edge(h)];
    if (detail::diametral_sign(P[a], P[b], P[c]) <= 0) continue;
    if (g != kNoIndex && detail::diametral_sign(P[a], P[b], P[dt.triangles[prev_half_edge(g)]]) <= 0)
      continue;
    edges.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

// RNG test on a Gabriel edge ab: is there a point r with |ra| < |ab| and
// |rb| < |ab| (the open lune)? The search explores, from a, the Delaunay
// neighbours inside the open disk B(a, |ab|), which contains the lune, and
// this finds every point of the disk by the greedy-routing lemma for Delaunay
// triangulations (Bose & Morin 2004): every point s != a has a Delaunay
// neighbour strictly closer to a. Proof for any Delaunay triangulation, also
// degenerate ones: let x be the last point of segment s->a inside the Voronoi
// cell of s (a is not in it). The sites at distance |xs| from x other than s
// are at distance <= |xs| + |xa| = |sa| from a, with equality only for a
// site on the ray from a through x, which is s itself; so all are strictly
// closer to a. If x is interior to a Voronoi edge its other site u makes su
// an edge of every Delaunay triangulation; if x is a Voronoi vertex the
// sites around it form a convex cocircular polygon whose boundary edges are in
// every Delaunay triangulation, and s's polygon neighbours are among those
// sites. So from any point of B(a, |ab|) a chain of strictly decreasing
// distance to a, staying inside the disk, leads to a: the disk's points are
// connected to a within it. The search stops at the first lune point.
// Cost: the points in the disk; O(1) expected per edge on uniform, clustered
// and grid inputs, O(n) for an edge whose disk holds many points while its
// lune is empty (see docs/delaunay.md).
std::vector<PointIndexPair> rng_edges(const Triangulation& dt) {
  std::vector<PointIndexPair> gg = gabriel_edges(dt);
  if (dt.triangles.empty()) return gg;  // path: lunes meet the line in open segments, empty
  const auto& P = dt.points;
  const std::uint32_t n = static_cast<std::uint32_t>(P.size());
  // Vertex adjacency in compressed rows.
  std::vector<PointIndexPair> all = triangulation_edges(dt);
  std::vector<std::uint32_t> start(n + 1, 0), adj(2 * all.size());
  for (const auto& [i, j] : all) ++start[i + 1], ++start[j + 1];
  for (std::uint32_t i = 0; i < n; ++i) start[i + 1] += start[i];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& [i, j] : all) adj[fill[i]++] = j, adj[fill[j]++] = i;
  }
  std::vector<std::uint32_t> mark(n, kNoIndex), queue;
  std::vector<PointIndexPair> out;
  out.reserve(gg.size());
  for (std::uint32_t e = 0; e < gg.size(); ++e) {
    const auto [a, b] = gg[e];
    bool empty = true;
    queue.clear();
    queue.push_back(a);
    mark[a] = e;
    for (std::size_t qi = 0; qi < queue.size() && empty; ++qi) {
      const std::uint32_t s = queue[qi];
      for (std::uint32_t k = start[s]; k < start[s + 1]; ++k) {
        const std::uint32_t r = adj[k];
        if (mark[r] == e) continue;
        mark[r] = e;
        if (detail::compare_distance(P[r], P[a], P[a], P[b]) >= 0) continue;  // outside B(a, |ab|)
        if (detail::compare_distance(P[r], P[b], P[a], P[b]) < 0) {
          empty = false;  // r is in the lune
          break;
        }
        queue.push_back(r);
      }
    }
    if (empty) out.emplace_back(a, b);
  }
  return out;
}

Status gabriel_edges(std::span<const Vec2> points, std::vector<PointIndexPair>* edges) {
  if (edges == nullptr) return Status::invalid("gabriel_edges: null output");
  Triangulation tri;
  if (Status s = delaunay_triangulation(points, &tri); !s) return s;
  *edges = gabriel_edges(tri);
  return Status::success();
}

Status rng_edges(std::span<const Vec2> points, std::vector<PointIndexPair>* edges) {
  if (edges == nullptr) return Status::invalid("rng_edges: null output");
  Triangulation tri;
  if (Status s = delaunay_triangulation(points, &tri); !s) return s;
  *edges = rng_edges(tri);
  return Status::success();
}

}  // namespace navcore
