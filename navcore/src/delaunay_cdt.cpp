// delaunay_cdt.cpp: constrained Delaunay triangulation and point location.
//
// Constraints are inserted one at a time into the Delaunay triangulation of
// all the points (no Steiner points):
//   1. walk from u along the segment uw, collecting the edges it crosses (the
//      walk also validates: a crossed constraint means two constraints cross,
//      a vertex met exactly on uw means a point in a constraint's interior);
//   2. flip crossed edges whose quadrilateral is strictly convex until none
//      crosses uw (Sloan, "A fast algorithm for generating constrained
//      Delaunay triangulations", Computers & Structures 47, 1993: some
//      crossed edge is always flippable, so the process ends with uw an edge);
//   3. Lawson flips over the edges touched, never flipping a constraint,
//      restore the constrained-Delaunay property: each non-constraint edge's
//      opposite vertex lies outside (or on) the circumcircle across it, which
//      by the constrained Delaunay lemma (Chew 1989) makes the triangulation
//      the constrained Delaunay triangulation.
// Cost per constraint O(k^2) flips in the worst case, k the crossed edges.
#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <string>

#include "delaunay_mesh.h"
#include "robust_predicates.h"

namespace navcore {
namespace detail {
namespace {

struct Constraint {
  std::uint32_t u = 0, w = 0;
  bool ring = false;
  std::uint32_t group = 0;  ///< segment index, or ring index
  std::uint32_t index = 0;  ///< edge index within the ring
};

std::string describe(const Constraint& c) {
  const std::string ends = " (points " + std::to_string(c.u) + " and " + std::to_string(c.w) + ")";
  if (c.ring) return "edge " + std::to_string(c.index) + " of ring " + std::to_string(c.group) + ends;
  return "segment " + std::to_string(c.group) + ends;
}

using VertexPair = std::pair<std::uint32_t, std::uint32_t>;

class ConstraintInserter {
 public:
  ConstraintInserter(DelaunayMesh& mesh, const std::vector<Constraint>& all) : m_(mesh), all_(all) {}

  Status insert(std::uint32_t id) {
    const Constraint& c = all_[id];
    const std::uint32_t u = c.u, w = c.w;
    if (m_.find_half_edge(u, w) == kNoIndex) {
      if (Status s = make_edge(id); !s) return s;
    }
    const std::uint32_t h = m_.find_half_edge(u, w);
    const std::uint32_t g = m_.tw[h];
    if (m_.con[h] == kNoIndex) m_.con[h] = m_.con[g] = id;
    if (c.ring) {
      m_.ring_parity[h] ^= 1u;
      m_.ring_parity[g] ^= 1u;
    }
    return Status::success();
  }

 private:
  Status point_on(std::uint32_t p, std::uint32_t id) const {
    return Status::invalid("point " + std::to_string(p) + " lies in the interior of " + describe(all_[id]));
  }

  Status make_edge(std::uint32_t id) {
    const std::uint32_t u = all_[id].u, w = all_[id].w;
    const auto& P = m_.pts;
    // 1. The triangle at u that the segment enters, then the crossed edges.
    std::uint32_t cur = kNoIndex;
    {
      const std::uint32_t start = m_.vhe[u];
      std::uint32_t h = start;
      do {
        const std::uint32_t x = m_.v[nxt(h)], y = m_.v[prv(h)];
        if (x != kGhost && orient2d(P[u], P[w], P[x]) == 0 && diametral_sign(P[x], P[w], P[u]) > 0) {
          // x on the ray from u through w, and not beyond w (else w would
          // lie inside the edge ux): x is inside the segment.
          return point_on(x, id);
        }
        if (x != kGhost && y != kGhost && orient2d(P[u], P[x], P[w]) > 0 && orient2d(P[u], P[y], P[w]) < 0) {
          cur = nxt(h);  // x -> y: x right of u->w, y left of it
        }
        h = m_.tw[prv(h)];
      } while (h != start);
    }
    if (cur == kNoIndex)
      return Status::invalid("internal: no triangle at the start of " + describe(all_[id]));
    std::deque<VertexPair> crossing;
    for (;;) {
      if (m_.con[cur] != kNoIndex) {
        return Status::invalid(describe(all_[id]) + " crosses " + describe(all_[m_.con[cur]]));
      }
      const std::uint32_t x = m_.v[cur], y = m_.v[nxt(cur)];
      crossing.emplace_back(x, y);
      const std::uint32_t g = m_.tw[cur];  // y -> x in (y, x, z)
      const std::uint32_t z = m_.v[prv(g)];
      if (z == w) break;
      // The segment stays inside the hull, so it never reaches a ghost.
      const int o = orient2d(P[u], P[w], P[z]);
      if (o == 0) return point_on(z, id);
      cur = o > 0 ? nxt(g) : prv(g);  // exits through x -> z or z -> y
    }
    // 2. Sloan's flips.
    std::vector<VertexPair> touched;
    std::size_t guard = 0;
    const std::size_t limit = 64 * (crossing.size() + 4) * (crossing.size() + 4);
    while (!crossing.empty()) {
      if (++guard > limit) return Status::invalid("internal: constraint insertion did not converge");
      const auto [a, b] = crossing.front();
      crossing.pop_front();
      const std::uint32_t h = m_.find_half_edge(a, b);
      const std::uint32_t c = m_.v[prv(h)], d = m_.v[prv(m_.tw[h])];
      // The quadrilateral a d b c is strictly convex iff a and b lie strictly
      // on opposite sides of the other diagonal cd.
      if (orient2d(P[d], P[c], P[a]) * orient2d(P[d], P[c], P[b]) >= 0) {
        crossing.emplace_back(a, b);
        continue;
      }
      m_.flip(h);
      touched.insert(touched.end(), {{c, a}, {a, d}, {d, b}, {b, c}, {c, d}});
      if (c != u && c != w && d != u && d != w &&
          orient2d(P[u], P[w], P[c]) * orient2d(P[u], P[w], P[d]) < 0) {
        crossing.emplace_back(c, d);
      }
    }
    // 3. Lawson restoration; uw is marked first so that it is never flipped.
    const std::uint32_t e = m_.find_half_edge(u, w);
    m_.con[e] = m_.con[m_.tw[e]] = id;
    restore(std::move(touched));
    return Status::success();
  }

  void restore(std::vector<VertexPair> stack) {
    const auto& P = m_.pts;
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      const std::uint32_t h = m_.find_half_edge(a, b);
      if (h == kNoIndex) continue;  // flipped away meanwhile
      const std::uint32_t g = m_.tw[h];
      if (m_.con[h] != kNoIndex || m_.is_ghost(h / 3) || m_.is_ghost(g / 3)) continue;
      const std::uint32_t c = m_.v[prv(h)], d = m_.v[prv(g)];
      if (incircle(P[a], P[b], P[c], P[d]) <= 0) continue;
      m_.flip(h);
      stack.insert(stack.end(), {{c, a}, {a, d}, {d, b}, {b, c}});
    }
  }

  DelaunayMesh& m_;
  const std::vector<Constraint>& all_;
};

}  // namespace
}  // namespace detail

Status constrained_delaunay(std::span<const Vec2> points, std::span<const PointIndexPair> segments,
                            std::span<const std::vector<std::uint32_t>> rings, Triangulation* out) {
  using detail::Constraint;
  if (out == nullptr) return Status::invalid("constrained_delaunay: null output");
  if (Status s = detail::validate_point_set(points); !s) return s;
  const std::size_t n = points.size();
  std::vector<Constraint> all;
  for (std::uint32_t i = 0; i < segments.size(); ++i) {
    const auto [u, w] = segments[i];
    if (u >= n || w >= n)
      return Status::invalid("segment " + std::to_string(i) + " has a point index out of range");
    if (u == w) return Status::invalid("segment " + std::to_string(i) + " has equal endpoints");
    all.push_back({u, w, false, i, 0});
  }
  for (std::uint32_t r = 0; r < rings.size(); ++r) {
    const auto& ring = rings[r];
    if (ring.size() < 3) return Status::invalid("ring " + std::to_string(r) + " has fewer than 3 vertices");
    for (std::uint32_t k = 0; k < ring.size(); ++k) {
      const std::uint32_t u = ring[k], w = ring[(k + 1) % ring.size()];
      if (u >= n || w >= n) {
        return Status::invalid("ring " + std::to_string(r) + " has a point index out of range at vertex " +
                               std::to_string(k));
      }
      if (u == w)
        return Status::invalid("edge " + std::to_string(k) + " of ring " + std::to_string(r) +
                               " has equal endpoints");
      all.push_back({u, w, true, r, k});
    }
  }
  detail::DelaunayMesh mesh;
  mesh.build(points);
  if (mesh.collinear) {
    // No triangles: a constraint must join neighbours along the line, else a
    // point lies inside it.
    std::vector<std::uint32_t> rank(n);
    for (std::uint32_t k = 0; k < mesh.line.size(); ++k) rank[mesh.line[k]] = k;
    for (const Constraint& c : all) {
      const std::uint32_t lo = std::min(rank[c.u], rank[c.w]), hi = std::max(rank[c.u], rank[c.w]);
      if (hi - lo != 1) {
        return Status::invalid("point " + std::to_string(mesh.line[lo + 1]) + " lies in the interior of " +
                               detail::describe(c));
      }
    }
    mesh.export_to(out);
    return Status::success();
  }
  mesh.con.assign(mesh.v.size(), kNoIndex);
  mesh.ring_parity.assign(mesh.v.size(), 0);
  detail::ConstraintInserter inserter(mesh, all);
  for (std::uint32_t id = 0; id < all.size(); ++id) {
    if (Status s = inserter.insert(id); !s) return s;
  }
  mesh.export_to(out);
  // Even-odd inside marking: a breadth-first pass from the hull, toggling
  // the parity at every ring edge crossed (the rings are closed, so the
  // parity of a triangle does not depend on the path that reaches it).
  const std::uint32_t slots = mesh.triangle_slots();
  std::vector<std::uint32_t> id(slots, kNoIndex);
  std::uint32_t count = 0;
  for (std::uint32_t t = 0; t < slots; ++t) {
    if (!mesh.is_ghost(t)) id[t] = count++;
  }
  std::vector<std::uint8_t> parity(slots, 2);  // 2 = not reached yet
  std::vector<std::uint32_t> queue;
  for (std::uint32_t t = 0; t < slots; ++t) {
    if (mesh.is_ghost(t)) continue;
    for (std::uint32_t k = 0; k < 3 && parity[t] == 2; ++k) {
      const std::uint32_t h = 3 * t + k;
      if (mesh.is_ghost(mesh.tw[h] / 3)) {
        parity[t] = mesh.ring_parity[h];
        queue.push_back(t);
      }
    }
  }
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    const std::uint32_t t = queue[qi];
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t h = 3 * t + k, g = mesh.tw[h];
      if (mesh.is_ghost(g / 3) || parity[g / 3] != 2) continue;
      parity[g / 3] = static_cast<std::uint8_t>(parity[t] ^ mesh.ring_parity[h]);
      queue.push_back(g / 3);
    }
  }
  out->inside.assign(count, 0);
  for (std::uint32_t t = 0; t < slots; ++t) {
    if (id[t] != kNoIndex) out->inside[id[t]] = parity[t] == 1 ? 1 : 0;
  }
  return Status::success();
}

Status constrained_delaunay(std::span<const Ring> rings, Triangulation* out) {
  if (out == nullptr) return Status::invalid("constrained_delaunay: null output");
  std::vector<Vec2> points;
  std::map<std::pair<double, double>, std::uint32_t> index;
  std::vector<std::vector<std::uint32_t>> loops;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    std::vector<std::uint32_t> loop;
    for (const Vec2& p : rings[r]) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
        return Status::invalid("ring " + std::to_string(r) + " has a non-finite vertex");
      }
      // +0.0 and -0.0 are one point: normalize before using the value as a key.
      const std::pair<double, double> key{p.x + 0.0, p.y + 0.0};
      auto [it, fresh] = index.emplace(key, static_cast<std::uint32_t>(points.size()));
      if (fresh) points.push_back(p);
      if (loop.empty() || loop.back() != it->second) loop.push_back(it->second);
    }
    while (loop.size() > 1 && loop.front() == loop.back()) loop.pop_back();
    loops.push_back(std::move(loop));
  }
  Triangulation result;
  if (Status s = constrained_delaunay(points, {}, loops, &result); !s) return s;
  *out = std::move(result);
  return Status::success();
}

TriangleLocation locate_point(const Triangulation& tri, Vec2 p, std::uint32_t hint) {
  TriangleLocation loc;
  const std::uint32_t count = tri.triangle_count();
  if (count == 0 || !std::isfinite(p.x) || !std::isfinite(p.y)) return loc;
  const auto& P = tri.points;
  std::uint32_t t = hint < count ? hint : 0, came = kNoIndex;
  std::uint64_t rng = 0x2545f4914f6cdd1dull;
  for (;;) {
    const std::uint32_t r = static_cast<std::uint32_t>(detail::splitmix64(rng) % 3);
    bool moved = false;
    std::uint32_t zero[2] = {kNoIndex, kNoIndex};
    int zeros = 0;
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t h = 3 * t + (r + k) % 3;
      if (h == came) continue;  // p is strictly on its inner side
      const int o = detail::orient2d(P[tri.triangles[h]], P[tri.triangles[next_half_edge(h)]], p);
      if (o < 0) {
        const std::uint32_t g = tri.twins[h];
        // Strictly outside a boundary edge of a convex region: outside.
        if (g == kNoIndex) return loc;
        came = g;
        t = g / 3;
        moved = true;
        break;
      }
      if (o == 0) zero[zeros++] = h;
    }
    if (moved) continue;
    loc.triangle = t;
    if (zeros == 0) {
      loc.kind = TriangleLocation::Kind::inside;
    } else if (zeros == 1) {
      loc.kind = TriangleLocation::Kind::on_edge;
      loc.edge = zero[0];
    } else {
      // Two edges through p: p is their shared corner.
      loc.kind = TriangleLocation::Kind::on_vertex;
      loc.vertex = next_half_edge(zero[0]) == zero[1] ? tri.triangles[zero[1]] : tri.triangles[zero[0]];
    }
    return loc;
  }
}

}  // namespace navcore
