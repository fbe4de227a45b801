// visibility.cpp: the rotational sweep and the visibility-graph builders.
#include "visibility.h"

#include "expansion.h"
#include "parallel.h"

#include <algorithm>
#include <thread>
#include <vector>

namespace navcore::detail {

namespace {

// Does edge e1 meet a ray from p before edge e2 does? Both are in the status,
// so both strictly span the ray's direction, and they do not cross. If e2 lies
// in one closed side of e1's line, e1 is nearer exactly when p is on the other
// side; otherwise e2 straddles e1's line, so e1 lies in one closed side of
// e2's line, and e1 is nearer exactly when p is on e1's side of it. No angle
// is needed, which is why the status order is stable during the sweep.
struct NearerAlongRay {
  const FreeSpace* fs;
  IPoint p;
  bool operator()(std::uint32_t e1, std::uint32_t e2) const {
    if (e1 == e2) return false;
    const IPoint a1 = fs->edge_from(e1), b1 = fs->edge_to(e1);
    const IPoint a2 = fs->edge_from(e2), b2 = fs->edge_to(e2);
    const int o1 = orient(a1, b1, a2), o2 = orient(a1, b1, b2);
    if (o1 * o2 >= 0 && (o1 != 0 || o2 != 0)) {
      const int side = o1 != 0 ? o1 : o2;
      return orient(a1, b1, p) != side;
    }
    const int o3 = orient(a2, b2, a1), o4 = orient(a2, b2, b1);
    const int side = o3 != 0 ? o3 : o4;
    return side != 0 && orient(a2, b2, p) == side;
  }
};

// A monotone stand-in for the angle of (dx, dy) in [0, 4): used to sort
// quickly; the exact order is restored afterwards.
double pseudo_angle(double dx, double dy) {
  const double t = dy / (std::abs(dx) + std::abs(dy));
  if (dx >= 0) return dy >= 0 ? t : 4.0 + t;
  return 2.0 - t;
}

}  // namespace

void sweep_visible_nodes(const FreeSpace& fs, IPoint p, SweepScratch& scratch,
                         std::vector<std::uint32_t>& out) {
  out.clear();
  sweep_visible_nodes_in(fs, p, DirectionRange{}, scratch, out);
}

void tangent_ranges(const FreeSpace& fs, std::uint32_t loc, DirectionRange out[2]) {
  // Hull from hs counter-clockwise to he (under 180 degrees). The line of
  // direction d leaves the hull on one side iff d lies in [he, -hs] or in
  // [-he, hs]: turning d from he to -hs sweeps the side "after" the hull.
  const Location& L = fs.locations()[loc];
  const IPoint hs = L.hull_start, he = L.hull_end;
  out[0] = DirectionRange{he, IPoint{-hs.x, -hs.y}, false};
  out[1] = DirectionRange{IPoint{-he.x, -he.y}, hs, false};
}

void sweep_visible_nodes_in(const FreeSpace& fs, IPoint p, const DirectionRange& range, SweepScratch& scratch,
                            std::vector<std::uint32_t>& out) {
  const auto locs = fs.locations();
  const std::size_t n = locs.size();
  if (n == 0) return;
  const IPoint base = range.full ? IPoint{1, 0} : range.from;

  // 1. Locations in the range by angle from `base`, then by distance (exact).
  // The closed range [from, to]: dir is in it iff its angle from `from` does
  // not exceed that of `to`.
  auto& keyed = scratch.keyed;
  keyed.clear();
  const double base_key = pseudo_angle(static_cast<double>(base.x), static_cast<double>(base.y));
  for (std::uint32_t i = 0; i < n; ++i) {
    if (locs[i].p == p) continue;
    const IPoint d = sub(locs[i].p, p);
    if (!range.full && angle_less_from(range.from, range.to, d)) continue;
    double key = pseudo_angle(static_cast<double>(d.x), static_cast<double>(d.y)) - base_key;
    if (key < 0) key += 4.0;
    keyed.emplace_back(key, i);
  }
  std::sort(keyed.begin(), keyed.end());
  auto& order = scratch.order;
  order.resize(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  auto exact_less = [&](std::uint32_t a, std::uint32_t b) {
    const IPoint da = sub(locs[a].p, p), db = sub(locs[b].p, p);
    if (angle_less_from(base, da, db)) return true;
    if (angle_less_from(base, db, da)) return false;
    return dist2(p, locs[a].p) < dist2(p, locs[b].p);
  };
  // Insertion sort with the exact order: the rounded keys misplace only
  // near-ties, so this costs little more than a linear pass.
  for (std::size_t i = 1; i < order.size(); ++i) {
    const std::uint32_t v = order[i];
    std::size_t j = i;
    while (j > 0 && exact_less(v, order[j - 1])) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = v;
  }
  if (order.empty()) return;

  // 2. Initial status: edges whose open span strictly contains `base`,
  // nearest first. The status is a sorted vector: it stays short (the edges
  // one ray crosses), so shifting beats a tree's allocation and pointer chasing.
  const auto edges = fs.edges();
  auto& in_status = scratch.in_status;
  in_status.assign(edges.size(), 0);
  auto& status = scratch.status;
  status.clear();
  const NearerAlongRay nearer{&fs, p};
  for (std::uint32_t e = 0; e < edges.size(); ++e) {
    const IPoint u = fs.edge_from(e), v = fs.edge_to(e);
    const int o = orient(p, u, v);
    if (o == 0) continue;  // along a ray from p (or through p): never strictly spans a direction
    const IPoint s = sub(o > 0 ? u : v, p), t = sub(o > 0 ? v : u, p);  // counter-clockwise from s to t
    if (cross_sign(s, base) > 0 && cross_sign(base, t) > 0) {
      status.push_back(e);
      in_status[e] = 1;
    }
  }
  std::sort(status.begin(), status.end(), nearer);
  auto status_erase = [&](std::uint32_t e) {
    auto it = std::lower_bound(status.begin(), status.end(), e, nearer);
    while (it != status.end() && *it != e) ++it;  // equal-keyed neighbours cannot occur; be safe
    if (it != status.end()) status.erase(it);
  };
  auto status_insert = [&](std::uint32_t e) {
    status.insert(std::upper_bound(status.begin(), status.end(), e, nearer), e);
  };

  // 3. Sweep, one group of locations on the same ray at a time: first the
  // edges ending on this ray leave the status, then the group's locations are
  // tested against the nearest remaining edge, then the edges starting here join.
  auto& starting = scratch.starting;
  std::size_t i = 0;
  while (i < order.size()) {
    std::size_t j = i + 1;
    const IPoint dir = sub(locs[order[i]].p, p);
    while (j < order.size()) {
      const IPoint dj = sub(locs[order[j]].p, p);
      if (cross_sign(dir, dj) != 0 || dot(dir.x, dir.y, dj.x, dj.y) <= 0) break;
      ++j;
    }
    starting.clear();
    for (std::size_t k = i; k < j; ++k) {
      const std::uint32_t w = order[k];
      for (std::uint32_t e : fs.incident_edges(w)) {
        const BoundaryEdge& E = edges[e];
        const std::uint32_t other = E.a == w ? E.b : E.a;
        const int o = orient(p, locs[w].p, locs[other].p);
        if (o > 0) {
          starting.push_back(e);
        } else if (o < 0 && in_status[e]) {
          status_erase(e);
          in_status[e] = 0;
        }
      }
    }
    if (!status.empty()) {
      const std::uint32_t ne = status.front();
      const IPoint na = fs.edge_from(ne), nb = fs.edge_to(ne);
      const int p_side = orient(na, nb, p);
      for (std::size_t k = i; k < j; ++k) {
        const std::uint32_t w = order[k];
        if (orient(na, nb, locs[w].p) == -p_side) break;  // behind the nearest edge
        if (locs[w].hull == HullKind::convex) out.push_back(w);
        if (!fs.passes_through(w, dir)) break;  // nothing further on this ray is clear
      }
    } else {
      for (std::size_t k = i; k < j; ++k) {
        const std::uint32_t w = order[k];
        if (locs[w].hull == HullKind::convex) out.push_back(w);
        if (!fs.passes_through(w, dir)) break;
      }
    }
    for (std::uint32_t e : starting) {
      if (!in_status[e]) {
        status_insert(e);
        in_status[e] = 1;
      }
    }
    i = j;
  }
}

namespace {

// Runs visible(u, scratch, out) for every node u on `threads` threads and
// keeps the pairs (u, w), u < w, tangent at both ends.
template <class Scratch, class Visible>
std::vector<std::pair<std::uint32_t, std::uint32_t>> edges_from_every_node(const FreeSpace& fs,
                                                                           unsigned threads,
                                                                           Visible&& visible) {
  const auto locs = fs.locations();
  std::vector<std::uint32_t> nodes;
  for (std::uint32_t i = 0; i < locs.size(); ++i) {
    if (locs[i].hull == HullKind::convex) nodes.push_back(i);
  }
  threads = worker_count(threads, nodes.size());
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> parts(threads);
  auto work = [&](unsigned t) {
    Scratch scratch;
    std::vector<std::uint32_t> seen;
    for (std::size_t k = t; k < nodes.size(); k += threads) {
      const std::uint32_t u = nodes[k];
      seen.clear();
      visible(u, scratch, seen);
      for (std::uint32_t w : seen) {
        if (w <= u) continue;  // each edge once, from its smaller end
        const IPoint d = sub(locs[w].p, locs[u].p);
        if (fs.passes_through(u, d) && fs.passes_through(w, d)) parts[t].emplace_back(u, w);
      }
    }
  };
  run_on_threads(threads, work);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> all;
  for (auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

}  // namespace

std::vector<std::pair<std::uint32_t, std::uint32_t>> build_visibility_edges_sweep(const FreeSpace& fs,
                                                                                  unsigned threads) {
  return edges_from_every_node<SweepScratch>(fs, threads,
                                             [&](std::uint32_t u, SweepScratch& scratch, auto& seen) {
                                               // Only directions in which an edge can be tangent at u need
                                               // sweeping.
                                               DirectionRange ranges[2];
                                               tangent_ranges(fs, u, ranges);
                                               const IPoint p = fs.locations()[u].p;
                                               sweep_visible_nodes_in(fs, p, ranges[0], scratch, seen);
                                               sweep_visible_nodes_in(fs, p, ranges[1], scratch, seen);
                                             });
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> build_visibility_edges_expansion(const FreeSpace& fs,
                                                                                      unsigned threads) {
  const VisibilityMesh* mesh = fs.mesh();
  if (!mesh) return build_visibility_edges_sweep(fs, threads);
  return edges_from_every_node<VisibilityMesh::Scratch>(
      fs, threads, [&](std::uint32_t u, VisibilityMesh::Scratch& scratch, auto& seen) {
        mesh->visible_nodes(fs, fs.locations()[u].p, scratch, seen);
      });
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> build_visibility_edges_naive(const FreeSpace& fs) {
  const auto locs = fs.locations();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> all;
  for (std::uint32_t u = 0; u < locs.size(); ++u) {
    if (locs[u].hull != HullKind::convex) continue;
    for (std::uint32_t w = u + 1; w < locs.size(); ++w) {
      if (locs[w].hull != HullKind::convex) continue;
      const IPoint d = sub(locs[w].p, locs[u].p);
      if (!fs.passes_through(u, d) || !fs.passes_through(w, d)) continue;
      if (fs.segment_interior_clear_naive(locs[u].p, locs[w].p)) all.emplace_back(u, w);
    }
  }
  return all;
}

}  // namespace navcore::detail
