// search.cpp: path queries on a roadmap. Start and goal are joined to the
// roadmap per query (the shared graph is never modified), then A* (Euclidean
// heuristic, consistent, so the first time the goal is expanded its cost is
// optimal) or Dijkstra runs over nodes 0..n-1 plus the virtual start n and
// goal n+1.
#include "search.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace navcore {

using detail::IPoint;
using detail::PointContext;

SearchWorkspace::SearchWorkspace() : impl_(std::make_unique<Impl>()) {}
SearchWorkspace::~SearchWorkspace() = default;
SearchWorkspace::SearchWorkspace(SearchWorkspace&&) noexcept = default;
SearchWorkspace& SearchWorkspace::operator=(SearchWorkspace&&) noexcept = default;

void SearchWorkspace::Impl::prepare(std::size_t n) {
  const std::size_t total = n + 2;
  if (g.size() < total) {
    g.resize(total);
    parent.resize(total);
    arrive_side.resize(total);
    seen_stamp.resize(total, 0);
    closed_stamp.resize(total, 0);
    goal_length.resize(total);
    goal_stamp.resize(total, 0);
  }
  if (++stamp == 0) {  // wrapped: reset every stamp once in 2^32 queries
    std::fill(seen_stamp.begin(), seen_stamp.end(), 0);
    std::fill(closed_stamp.begin(), closed_stamp.end(), 0);
    std::fill(goal_stamp.begin(), goal_stamp.end(), 0);
    stamp = 1;
  }
  heap.clear();
  start_edges.clear();
}

namespace {

bool valid_point(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) <= kMaxCoordinate &&
         std::abs(p.y) <= kMaxCoordinate;
}

// The nearest point of the blocked region's boundary to p, exactly on or
// outside the blocked interior: the projection onto the nearest edge when it
// rounds to a free point, else that edge's nearer end (a boundary location).
IPoint snap_to_boundary(const detail::FreeSpace& fs, IPoint p) {
  double best = std::numeric_limits<double>::infinity();
  IPoint best_point = p;
  for (std::uint32_t e = 0; e < fs.edges().size(); ++e) {
    const IPoint a = fs.edge_from(e), b = fs.edge_to(e);
    const double dx = static_cast<double>(b.x - a.x), dy = static_cast<double>(b.y - a.y);
    const double px = static_cast<double>(p.x - a.x), py = static_cast<double>(p.y - a.y);
    const double t = std::clamp((px * dx + py * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    const double qx = dx * t - px, qy = dy * t - py;
    const double d = qx * qx + qy * qy;
    if (d < best) {
      best = d;
      IPoint q{a.x + static_cast<detail::i64>(std::llround(dx * t)),
               a.y + static_cast<detail::i64>(std::llround(dy * t))};
      if (fs.classify(q).kind == PointContext::Kind::blocked) q = (t < 0.5) ? a : b;
      best_point = q;
    }
  }
  return best_point;
}

}  // namespace

PathResult find_path(const Roadmap& roadmap, SearchWorkspace& workspace, const PathQuery& query) {
  PathResult result;
  result.roadmap_version = roadmap.world_version();
  result.start_used = query.start;
  result.goal_used = query.goal;
  if (!valid_point(query.start)) {
    result.status = StatusCode::invalid_input;
    result.message = "start coordinate is not finite or beyond 1e9";
    return result;
  }
  if (!valid_point(query.goal)) {
    result.status = StatusCode::invalid_input;
    result.message = "goal coordinate is not finite or beyond 1e9";
    return result;
  }
  const Roadmap::Impl& rm = roadmap.impl();
  const detail::FreeSpace& fs = *rm.space;
  SearchWorkspace::Impl& ws = workspace.impl();

  IPoint s = detail::to_fixed(query.start), t = detail::to_fixed(query.goal);
  PointContext cs = fs.classify(s), ct = fs.classify(t);
  if (cs.kind == PointContext::Kind::blocked) {
    if (!query.snap_to_free || fs.edges().empty()) {
      result.status = StatusCode::start_blocked;
      result.message = "the start lies inside the blocked region";
      return result;
    }
    s = snap_to_boundary(fs, s);
    cs = fs.classify(s);
  }
  if (ct.kind == PointContext::Kind::blocked) {
    if (!query.snap_to_free || fs.edges().empty()) {
      result.status = StatusCode::goal_blocked;
      result.message = "the goal lies inside the blocked region";
      return result;
    }
    t = snap_to_boundary(fs, t);
    ct = fs.classify(t);
  }
  result.start_used = detail::to_world(s);
  result.goal_used = detail::to_world(t);
  // Exact positions as the fixed-point grid holds them; equal to the input
  // unless it had detail below 2^-31 units or was snapped.
  if (s == t) {
    result.status = StatusCode::ok;
    result.path = {result.start_used};
    return result;
  }
  // Direct line of sight: the straight segment is the shortest path.
  if (fs.direction_free(cs, detail::sub(t, s)) && fs.direction_free(ct, detail::sub(s, t)) &&
      fs.segment_interior_clear(s, t)) {
    result.status = StatusCode::ok;
    result.path = {result.start_used, result.goal_used};
    result.length = detail::world_distance(s, t);
    return result;
  }

  const std::size_t n = rm.node_location.size();
  ws.prepare(n);
  const std::uint32_t stamp = ws.stamp;
  const auto S = static_cast<std::uint32_t>(n), G = static_cast<std::uint32_t>(n + 1);
  const auto locs = fs.locations();

  // The nodes a point sees: by triangular expansion when the free space has
  // its triangulation (cost of the visible region), else by the sweep.
  auto visible_from = [&](IPoint q) {
    ws.visible.clear();
    if (const detail::VisibilityMesh* mesh = fs.mesh()) {
      mesh->visible_nodes(fs, q, ws.expansion, ws.visible);
    } else {
      detail::sweep_visible_nodes(fs, q, ws.sweep, ws.visible);
    }
  };
  // Join the start: nodes it sees, left in a free direction, tangent at the node.
  visible_from(s);
  for (std::uint32_t loc : ws.visible) {
    const IPoint d = detail::sub(locs[loc].p, s);
    if (!fs.direction_free(cs, d) || !fs.passes_through(loc, d)) continue;
    ws.start_edges.emplace_back(static_cast<std::uint32_t>(rm.location_node[loc]),
                                detail::world_distance(s, locs[loc].p));
  }
  // Join the goal the same way, as a per-node edge table.
  std::size_t goal_links = 0;
  visible_from(t);
  for (std::uint32_t loc : ws.visible) {
    const IPoint d = detail::sub(locs[loc].p, t);
    if (!fs.direction_free(ct, d) || !fs.passes_through(loc, d)) continue;
    const auto node = static_cast<std::uint32_t>(rm.location_node[loc]);
    ws.goal_length[node] = detail::world_distance(t, locs[loc].p);
    ws.goal_stamp[node] = stamp;
    ++goal_links;
  }
  if (ws.start_edges.empty() || goal_links == 0) {
    result.status = StatusCode::unreachable;
    result.message = "no path joins the start and the goal";
    return result;
  }

  const bool astar = query.algorithm == SearchAlgorithm::astar;
  const Vec2 goal_world = result.goal_used;
  auto heuristic = [&](std::uint32_t v) -> double {
    if (!astar) return 0.0;
    if (v == G || v == S) return 0.0;  // the virtual nodes have no roadmap position
    const Vec2 p = rm.node_world[v];
    return std::hypot(p.x - goal_world.x, p.y - goal_world.y);
  };
  // Min-heap on f, ties to the larger g (deeper first), then the smaller node
  // index: a total order, so results do not depend on the heap's internals.
  auto heap_greater = [](const SearchWorkspace::Impl::HeapItem& a, const SearchWorkspace::Impl::HeapItem& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.node > b.node;
  };
  auto relax = [&](std::uint32_t from, std::uint32_t to, double len, std::int8_t side) {
    if (ws.closed_stamp[to] == stamp) return;
    const double g = ws.g[from] + len;
    if (ws.seen_stamp[to] == stamp && ws.g[to] <= g) return;
    ws.seen_stamp[to] = stamp;
    ws.g[to] = g;
    ws.parent[to] = from;
    ws.arrive_side[to] = side;
    ws.heap.push_back({g + heuristic(to), g, to});
    std::push_heap(ws.heap.begin(), ws.heap.end(), heap_greater);
  };
  ws.g[S] = 0.0;
  ws.seen_stamp[S] = stamp;
  ws.heap.push_back({heuristic(S), 0.0, S});
  std::uint64_t expanded = 0;
  bool found = false;
  while (!ws.heap.empty()) {
    std::pop_heap(ws.heap.begin(), ws.heap.end(), heap_greater);
    const auto item = ws.heap.back();
    ws.heap.pop_back();
    const std::uint32_t u = item.node;
    if (ws.closed_stamp[u] == stamp || item.g > ws.g[u]) continue;  // stale entry
    ws.closed_stamp[u] = stamp;
    if (u == G) {
      found = true;
      break;
    }
    ++expanded;
    if (u == S) {
      for (const auto& [v, len] : ws.start_edges) {
        relax(S, v, len,
              static_cast<std::int8_t>(
                  detail::hull_side(locs[rm.node_location[v]], detail::sub(rm.node_point[v], s))));
      }
      continue;
    }
    // Taut successors only: a shortest path bends at u around u's hull, so it
    // leaves with the hull on the side it arrived with, turning towards it. A
    // successor w failing this has d(w) < g(u) + |uw| (the bend at u can be
    // cut), so it is never on a shortest path through u, whichever of u's
    // optimal parents was recorded: pruning it keeps A* exact.
    const std::int8_t side = ws.arrive_side[u];
    const std::uint32_t p = ws.parent[u];
    const IPoint from = p == S ? s : rm.node_point[p];
    const IPoint at = rm.node_point[u];
    // The neighbours of the arrival side form one group, and in it the taut
    // ones a prefix or a suffix (roadmap.cpp): find its bounds by bisection.
    std::uint32_t b = rm.offsets[u], e = rm.offsets[u + 1];
    if (side > 0) {
      while (b < e && rm.depart_side[b] < 0) ++b;  // the right group comes first
    } else {
      while (e > b && rm.depart_side[e - 1] > 0) --e;
    }
    auto taut = [&](std::uint32_t k) {
      return detail::orient(from, at, rm.node_point[rm.targets[k]]) * side >= 0;
    };
    if (b < e) {
      const bool first = taut(b), last = taut(e - 1);
      if (!first && !last) {
        b = e;
      } else if (first != last) {
        std::uint32_t lo = b, hi = e - 1;  // taut(lo) == first, taut(hi) == last
        while (hi - lo > 1) {
          const std::uint32_t mid = lo + (hi - lo) / 2;
          (taut(mid) == first ? lo : hi) = mid;
        }
        if (first) {
          e = hi;
        } else {
          b = hi;
        }
      }
    }
    for (std::uint32_t k = b; k < e; ++k) relax(u, rm.targets[k], rm.lengths[k], rm.arrive_side[k]);
    if (ws.goal_stamp[u] == stamp) relax(u, G, ws.goal_length[u], 0);
  }
  result.expanded = expanded;
  if (!found) {
    result.status = StatusCode::unreachable;
    result.message = "no path joins the start and the goal";
    return result;
  }
  std::vector<Vec2> reversed;
  for (std::uint32_t v = G;; v = ws.parent[v]) {
    reversed.push_back(v == G ? result.goal_used : v == S ? result.start_used : rm.node_world[v]);
    if (v == S) break;
  }
  result.path.assign(reversed.rbegin(), reversed.rend());
  result.length = ws.g[G];
  result.status = StatusCode::ok;
  return result;
}

}  // namespace navcore
