// visibility.cpp: the rotational sweep and the visibility-graph builders.
#include "visibility.h"

#include <algorithm>
#include <thread>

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

void sweep_visible_nodes(const FreeSpace& fs, IPoint p, SweepScratch& scratch, std::vector<std::uint32_t>& out) {
  out.clear();
  const auto locs = fs.locations();
  const std::size_t n = locs.size();
  if (n == 0) return;

  // 1. Locations by angle around p, then by distance (exact).
  auto& keyed = scratch.keyed;
  keyed.clear();
  keyed.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (locs[i].p == p) continue;
    keyed.emplace_back(pseudo_angle(static_cast<double>(locs[i].p.x - p.x), static_cast<double>(locs[i].p.y - p.y)), i);
  }
  std::sort(keyed.begin(), keyed.end());
  auto& order = scratch.order;
  order.resize(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  auto exact_less = [&](std::uint32_t a, std::uint32_t b) {
    const IPoint da = sub(locs[a].p, p), db = sub(locs[b].p, p);
    if (angle_less(da, db)) return true;
    if (angle_less(db, da)) return false;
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

  // 2. Initial status: edges crossed by the ray towards +x.
  const auto edges = fs.edges();
  auto& in_status = scratch.in_status;
  in_status.assign(edges.size(), 0);
  std::set<std::uint32_t, NearerAlongRay> status(NearerAlongRay{&fs, p});
  for (std::uint32_t e = 0; e < edges.size(); ++e) {
    const IPoint u = fs.edge_from(e), v = fs.edge_to(e);
    const int o = orient(p, u, v);
    if (o == 0) continue;  // along a ray from p (or through p): never strictly spans a direction
    const IPoint s = o > 0 ? u : v, t = o > 0 ? v : u;  // counter-clockwise from s to t
    if (s.y < p.y && t.y > p.y) {
      status.insert(e);
      in_status[e] = 1;
    }
  }

  // 3. Sweep, one group of locations on the same ray at a time.
  auto for_edges_at = [&](std::uint32_t w, bool starting, auto&& f) {
    for (std::uint32_t e : fs.incident_edges(w)) {
      const BoundaryEdge& E = edges[e];
      const std::uint32_t other = E.a == w ? E.b : E.a;
      const int o = orient(p, locs[w].p, locs[other].p);
      if (o == 0) continue;
      if ((o > 0) == starting) f(e);
    }
  };
  std::size_t i = 0;
  while (i < order.size()) {
    std::size_t j = i + 1;
    const IPoint dir = sub(locs[order[i]].p, p);
    while (j < order.size()) {
      const IPoint dj = sub(locs[order[j]].p, p);
      if (cross_sign(dir, dj) != 0 || dot(dir.x, dir.y, dj.x, dj.y) <= 0) break;
      ++j;
    }
    for (std::size_t k = i; k < j; ++k) {
      for_edges_at(order[k], false, [&](std::uint32_t e) {
        if (in_status[e]) {
          status.erase(e);
          in_status[e] = 0;
        }
      });
    }
    const bool has_nearest = !status.empty();
    IPoint na{}, nb{};
    int p_side = 0;
    if (has_nearest) {
      const std::uint32_t ne = *status.begin();
      na = fs.edge_from(ne);
      nb = fs.edge_to(ne);
      p_side = orient(na, nb, p);
    }
    for (std::size_t k = i; k < j; ++k) {
      const std::uint32_t w = order[k];
      if (has_nearest && orient(na, nb, locs[w].p) == -p_side) break;  // behind the nearest edge
      if (locs[w].hull == HullKind::convex) out.push_back(w);
      if (!fs.passes_through(w, dir)) break;  // nothing further on this ray is clear
    }
    for (std::size_t k = i; k < j; ++k) {
      for_edges_at(order[k], true, [&](std::uint32_t e) {
        if (!in_status[e]) {
          status.insert(e);
          in_status[e] = 1;
        }
      });
    }
    i = j;
  }
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> build_visibility_edges_sweep(const FreeSpace& fs,
                                                                                  unsigned threads) {
  const auto locs = fs.locations();
  std::vector<std::uint32_t> nodes;
  for (std::uint32_t i = 0; i < locs.size(); ++i) {
    if (locs[i].hull == HullKind::convex) nodes.push_back(i);
  }
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(1, nodes.size() / 64)));
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> parts(threads);
  auto work = [&](unsigned t) {
    SweepScratch scratch;
    std::vector<std::uint32_t> seen;
    for (std::size_t k = t; k < nodes.size(); k += threads) {
      const std::uint32_t u = nodes[k];
      sweep_visible_nodes(fs, locs[u].p, scratch, seen);
      for (std::uint32_t w : seen) {
        if (w <= u) continue;  // each edge once, from its smaller end
        const IPoint d = sub(locs[w].p, locs[u].p);
        if (fs.passes_through(u, d) && fs.passes_through(w, d)) parts[t].emplace_back(u, w);
      }
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
    for (auto& th : pool) th.join();
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> all;
  for (auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  std::sort(all.begin(), all.end());
  return all;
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
