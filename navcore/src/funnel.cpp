// funnel.cpp: the shortest path homotopic to a given valid path, by the
// funnel algorithm over the triangles the path runs through (string pulling,
// as navmesh planners straighten a corridor).
//
// The path is traced through the triangulation. Each triangle edge it crosses
// becomes a portal (its left and right end as seen travelling along the
// path). Where the path touches a vertex (a bend at a corner, or a corner it
// grazes on a straight piece) it is pushed off the vertex to the side that is
// free there (one side is, for a valid bend), and the triangle edges around
// the vertex on that side become portals with the vertex as one end. The
// corridor is then a strip of free triangles holding a path homotopic to the
// given one, and the funnel gives the shortest path through it. The search
// checks the result (segment and bend validity, not longer) before using it,
// so a degenerate corridor can only make it fall back to shortcutting.
#include <algorithm>

#include "expansion.h"

namespace navcore::detail {

bool VisibilityMesh::taut_path(const FreeSpace& fs, std::span<const IPoint> path, FunnelScratch& scratch,
                               std::vector<IPoint>& out) const {
  out.clear();
  if (!usable_ || path.size() < 3) return false;
  const auto locs = fs.locations();
  for (const IPoint& p : path) {
    if (!exact_as_double(p)) return false;
  }
  auto& portals = scratch.portals;
  portals.clear();
  // A portal that crosses back over the edge just crossed cancels it (the path
  // stepped into a triangle and out again the same way): the corridor stays a
  // sequence of distinct consecutive triangles, as the funnel needs, and
  // still holds a path homotopic to the given one.
  auto add_portal = [&](IPoint l, IPoint r) {
    if (portals.size() > 1 && portals.back().left == r && portals.back().right == l) {
      portals.pop_back();
    } else {
      portals.push_back({l, r});
    }
  };
  auto vertex = [&](std::uint32_t h) { return tri_.triangles[h]; };
  auto point = [&](std::uint32_t v) { return locs[v].p; };

  // Portals around vertex v for a path that arrives from direction `back`
  // (pointing back along the path) and leaves along `ahead`.
  std::vector<std::uint32_t>& around = scratch.around;
  auto fan = [&](std::uint32_t v, IPoint back, IPoint ahead) {
    if (same_direction(back, ahead)) return false;  // a U-turn: no side to pass on
    const PointContext at{PointContext::Kind::on_location, v, point(v)};
    const BendSides sides = free_sides_of_bend(fs, at, back, ahead);
    const bool right_free = sides.right_free;
    if (sides.right_free == sides.left_free) return false;  // both free: not a corner; neither: invalid
    // The neighbours of v strictly inside the free sector, in travel order.
    // Each neighbour x is met once: as the far end of the half-edge v -> x
    // (one triangle holds it), or, across a hull edge x -> v (no triangle
    // holds v -> x), as the near end of that edge.
    around.clear();
    auto consider = [&](std::uint32_t x) {
      const IPoint d = sub(point(x), point(v));
      if (right_free ? strictly_inside_wedge(d, back, ahead) : strictly_inside_wedge(d, ahead, back))
        around.push_back(x);
    };
    for (std::uint32_t k = vertex_offsets_[v]; k < vertex_offsets_[v + 1]; ++k) {
      const std::uint32_t h = vertex_triangles_[k];  // v -> u in triangle (v, u, w)
      consider(vertex(next_half_edge(h)));
      const std::uint32_t into = prev_half_edge(h);  // w -> v
      if (tri_.twins[into] == kNoIndex) consider(vertex(into));
    }
    const IPoint base = right_free ? back : ahead;
    std::sort(around.begin(), around.end(), [&](std::uint32_t a, std::uint32_t b) {
      return angle_less_from(base, sub(point(a), point(v)), sub(point(b), point(v)));
    });
    if (!right_free) std::reverse(around.begin(), around.end());
    // Passing v with the free sector on the right: v is the corridor's left side.
    for (std::uint32_t x : around) {
      if (right_free) {
        add_portal(point(v), point(x));
      } else {
        add_portal(point(x), point(v));
      }
    }
    return true;
  };

  // Traces the segment a -> b (b the next path point, `last` whether it is
  // the goal) from `at_vertex` (a's location, or kNoIndex with the triangle
  // `inside` holding a). Appends the crossed edges as portals; at a vertex
  // strictly inside the segment it adds that vertex's fan. Returns false on a
  // case it does not handle (the caller then shortcuts instead).
  auto in_closed_triangle = [&](std::uint32_t t, IPoint p) { return triangle_holds(fs, t, p); };
  auto trace = [&](IPoint a, std::uint32_t at_vertex, std::uint32_t inside, IPoint b) {
    const IPoint d = sub(b, a);
    std::uint32_t entered = kNoIndex;  // half-edge x -> y just crossed (x left, y right)
    std::uint32_t guard = 0;
    const std::uint32_t limit = 4 * tri_.triangle_count() + 16;
    while (guard++ < limit) {
      if (at_vertex != kNoIndex) {
        const IPoint pv = point(at_vertex);
        if (pv == b) return true;
        // Leave the vertex along d: along an edge to a neighbour, or into a triangle.
        std::uint32_t next_vertex = kNoIndex;
        entered = kNoIndex;
        for (std::uint32_t k = vertex_offsets_[at_vertex]; k < vertex_offsets_[at_vertex + 1]; ++k) {
          const std::uint32_t h = vertex_triangles_[k];  // v -> u in triangle (v, u, w)
          const std::uint32_t u = vertex(next_half_edge(h)), w = vertex(prev_half_edge(h));
          const IPoint du = sub(point(u), pv), dw = sub(point(w), pv);
          // (Each side's sign once: along it when zero and pointing the same way.)
          const int from_u = cross_sign(du, d), to_w = cross_sign(d, dw);
          if (from_u == 0 && dot(d.x, d.y, du.x, du.y) > 0) {
            next_vertex = u;
          } else if (to_w == 0 && dot(d.x, d.y, dw.x, dw.y) > 0) {
            next_vertex = w;
          } else if (from_u > 0 && to_w > 0) {
            if (!free_[h / 3]) return false;
            if (in_closed_triangle(h / 3, b)) return true;
            const std::uint32_t cross = next_half_edge(h);  // u -> w: u right, w left
            if (tri_.constrained[cross] || tri_.twins[cross] == kNoIndex) return false;
            add_portal(point(w), point(u));
            entered = tri_.twins[cross];  // w -> u in the next triangle
          }
          if (next_vertex != kNoIndex || entered != kNoIndex) break;
        }
        if (next_vertex != kNoIndex) {
          if (point(next_vertex) == b) return true;
          // b on the edge short of its far end (a path end that is no mesh
          // vertex, on an edge): reached along the edge.
          const IPoint beyond = sub(point(next_vertex), b);
          if (dot(d.x, d.y, beyond.x, beyond.y) > 0) return true;
          // Along an edge to a vertex strictly inside the segment: pass it on its free side.
          if (!fan(next_vertex, IPoint{-d.x, -d.y}, d)) return false;
          at_vertex = next_vertex;
          continue;
        }
        if (entered == kNoIndex) return false;
        at_vertex = kNoIndex;
      } else if (entered == kNoIndex) {
        // Starting inside triangle `inside`: leave it through the edge the ray crosses.
        if (in_closed_triangle(inside, b)) return true;
        bool left = false;
        for (std::uint32_t k = 0; k < 3 && !left; ++k) {
          const std::uint32_t h = 3 * inside + k;  // x -> y, a on its left
          const IPoint x = point(vertex(h)), y = point(vertex(next_half_edge(h)));
          const int sx = cross_sign(d, sub(x, a)), sy = cross_sign(d, sub(y, a));
          if (sx == 0 && dot(d.x, d.y, x.x - a.x, x.y - a.y) > 0) {
            at_vertex = vertex(h);  // the ray runs into a corner of the triangle
            if (point(at_vertex) == b) return true;
            if (!fan(at_vertex, IPoint{-d.x, -d.y}, d)) return false;
            left = true;
          } else if (sx < 0 && sy > 0) {
            if (tri_.constrained[h] || tri_.twins[h] == kNoIndex) return false;
            add_portal(y, x);
            entered = tri_.twins[h];
            left = true;
          }
        }
        if (!left) return false;
        continue;
      }
      // In the triangle beyond `entered` (x -> y, x left, y right), apex c.
      const std::uint32_t t = entered / 3;
      if (!free_[t]) return false;
      if (in_closed_triangle(t, b)) return true;
      const std::uint32_t c = vertex(prev_half_edge(entered));
      const int side = cross_sign(d, sub(point(c), a));
      if (side == 0) {
        if (point(c) == b) return true;
        if (!fan(c, IPoint{-d.x, -d.y}, d)) return false;
        at_vertex = c;
        continue;
      }
      // c left of the ray: out through y -> c (c left, y right); right: through c -> x.
      const std::uint32_t exit = side > 0 ? next_half_edge(entered) : prev_half_edge(entered);
      if (tri_.constrained[exit] || tri_.twins[exit] == kNoIndex) return false;
      const IPoint l = side > 0 ? point(c) : point(vertex(entered));
      const IPoint r = side > 0 ? point(vertex(next_half_edge(entered))) : point(c);
      add_portal(l, r);
      entered = tri_.twins[exit];
    }
    return false;
  };

  // Where the path starts: a vertex, or strictly inside a triangle.
  const std::size_t last = path.size() - 1;
  std::uint32_t start_vertex = kNoIndex, start_triangle = kNoIndex;
  // A start on a triangle edge whose first piece runs along that edge: the
  // edge's end it heads to (path[1] is a corner, so a mesh vertex: that end
  // or beyond it along the same line).
  std::uint32_t start_along_to = kNoIndex;
  {
    const std::int64_t loc = fs.find_location(path[0]);
    if (loc >= 0) {
      start_vertex = static_cast<std::uint32_t>(loc);
    } else {
      const TriangleLocation where = locate_point(tri_, to_world(path[0]), hint_for(path[0]));
      if (where.kind == TriangleLocation::Kind::inside) {
        start_triangle = where.triangle;
      } else if (where.kind == TriangleLocation::Kind::on_edge) {
        // On a triangle edge (lattice starts often are): start in the
        // triangle on the side the path heads into (each half-edge has its
        // triangle on its left).
        const std::uint32_t e = where.edge;
        const IPoint along = sub(point(vertex(next_half_edge(e))), point(vertex(e)));
        const IPoint d = sub(path[1], path[0]);
        const int side = cross_sign(along, d);
        if (side == 0) {
          start_along_to = dot(along.x, along.y, d.x, d.y) > 0 ? vertex(next_half_edge(e)) : vertex(e);
        } else {
          const std::uint32_t h = side > 0 ? e : tri_.twins[e];
          if (h == kNoIndex) return false;
          start_triangle = h / 3;
        }
      } else {
        return false;
      }
    }
  }
  portals.push_back({path[0], path[0]});
  for (std::size_t i = 0; i < last; ++i) {
    std::uint32_t from_vertex = start_vertex;
    if (i > 0) {
      const std::int64_t loc = fs.find_location(path[i]);
      if (loc < 0) return false;  // interior path points are corners
      from_vertex = static_cast<std::uint32_t>(loc);
      if (!fan(from_vertex, sub(path[i - 1], path[i]), sub(path[i + 1], path[i]))) return false;
    }
    if (i == 0 && start_along_to != kNoIndex) {
      // Along the start's edge to its end v, no edge crossed on the way; past
      // v (strictly inside the piece) on v's free side, then on from v.
      if (point(start_along_to) == path[1]) continue;
      const IPoint d = sub(path[1], path[0]);
      if (!fan(start_along_to, IPoint{-d.x, -d.y}, d)) return false;
      if (!trace(point(start_along_to), start_along_to, kNoIndex, path[1])) return false;
      continue;
    }
    if (!trace(path[i], from_vertex, start_triangle, path[i + 1])) return false;
  }
  portals.push_back({path[last], path[last]});

  // The funnel (the "simple stupid funnel" of Mononen's Detour, in exact
  // arithmetic): apex, and the left and right boundary points with the portal
  // each came from; when one side crosses the other, the other's point is a
  // bend of the path and the scan restarts from it.
  out.push_back(path[0]);
  IPoint apex = path[0], left = path[0], right = path[0];
  std::size_t apex_index = 0, left_index = 0, right_index = 0;
  for (std::size_t i = 1; i < portals.size(); ++i) {
    const IPoint l = portals[i].left, r = portals[i].right;
    if (orient(apex, right, r) >= 0) {  // r does not widen the funnel on the right
      if (apex == right || orient(apex, left, r) < 0) {
        right = r;
        right_index = i;
      } else {  // r crosses the left side: the left point is a bend
        apex = left;
        out.push_back(apex);
        apex_index = left_index;
        right = left = apex;
        right_index = left_index = apex_index;
        i = apex_index;
        continue;
      }
    }
    if (orient(apex, left, l) <= 0) {  // l does not widen the funnel on the left
      if (apex == left || orient(apex, right, l) > 0) {
        left = l;
        left_index = i;
      } else {  // l crosses the right side: the right point is a bend
        apex = right;
        out.push_back(apex);
        apex_index = right_index;
        right = left = apex;
        right_index = left_index = apex_index;
        i = apex_index;
        continue;
      }
    }
  }
  if (!(out.back() == path[last])) out.push_back(path[last]);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out.size() >= 2;
}

}  // namespace navcore::detail
