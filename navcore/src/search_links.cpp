// search_links.cpp: the parts of the sliced search (search.h) that go beyond
// one start and one goal: off-mesh link ends as extra vertices, partial
// results, and shared-goal trees (a Dijkstra from the goal with no goal of
// its own). Kept apart from search.cpp, whose core loop only calls in here.
#include <algorithm>
#include <cmath>
#include <limits>

#include "search.h"

namespace navcore::detail {

IPoint SlicedSearch::vertex_point(std::uint32_t v) const {
  if (v < S_) return rm_->node_point[v];
  if (v == S_) return s_;
  if (v == G_) return t_;
  const std::uint32_t e = end_of(v);
  return links_->links[e / 2].end[e % 2];
}

Vec2 SlicedSearch::vertex_world(std::uint32_t v) const {
  if (v < S_) return rm_->node_world[v];
  if (v == S_) return result_.start_used;
  if (v == G_) return result_.goal_used;
  const std::uint32_t e = end_of(v);
  return links_->links[e / 2].world[e % 2];
}

bool SlicedSearch::has_shortcut_links() const {
  if (!links_) return false;
  for (const OffMeshLinks::Link& link : links_->links) {
    if (link.enabled && link.usable[0] && link.usable[1] && link.shortcut()) return true;
  }
  return false;
}

std::size_t SlicedSearch::begin_links(const PointContext& cs, const PointContext& ct) {
  SearchWorkspace::Impl& ws = *ws_;
  const FreeSpace& fs = *fs_;
  std::size_t goal_ends = 0;
  for (std::uint32_t e = 0; e < links_->end_count(); ++e) {
    const OffMeshLinks::Link& link = links_->links[e / 2];
    const unsigned side = e % 2;
    if (!link.usable[side]) continue;
    const IPoint p = link.end[side];
    if (sees_directly(fs, s_, cs, p, link.context[side]))
      ws.start_ends.push_back({e, world_distance(s_, p), 0});
    if (&ct != &cs && sees_directly(fs, p, link.context[side], t_, ct)) {
      for (const std::uint32_t v : {walk_vertex(e), link_vertex(e)}) {
        ws.goal_length[v] = world_distance(p, t_);
        ws.goal_stamp[v] = stamp_;
      }
      ++goal_ends;
    }
  }
  if (!astar_ || &ct == &cs) return goal_ends;
  // The heuristic's shortcut table: each directed shortcut link's entry with
  // the cheapest cost from there to the goal in the obstacle-free plane,
  // where only shortcut links can beat the straight line (Dijkstra over the
  // entries). The heuristic min(|v - goal|, |v - entry| + to_goal) is then
  // 1-Lipschitz and never above a link's cost plus the heuristic at its
  // exit: consistent, so A* stays exact.
  for (const OffMeshLinks::Link& link : links_->links) {
    if (!link.shortcut()) continue;
    for (unsigned from = 0; from < 2; ++from) {
      if (!link.traversable(from, false)) continue;
      const Vec2 exit = link.world[1 - from];
      ws.shortcuts.push_back(
          {link.world[from], exit, link.cost,
           link.cost + std::hypot(exit.x - result_.goal_used.x, exit.y - result_.goal_used.y), false});
    }
  }
  for (std::size_t round = 0; round < ws.shortcuts.size(); ++round) {
    std::size_t best = ws.shortcuts.size();
    for (std::size_t k = 0; k < ws.shortcuts.size(); ++k) {
      if (!ws.shortcuts[k].final &&
          (best == ws.shortcuts.size() || ws.shortcuts[k].to_goal < ws.shortcuts[best].to_goal))
        best = k;
    }
    auto& b = ws.shortcuts[best];
    b.final = true;
    for (auto& other : ws.shortcuts) {
      if (other.final) continue;
      const double via =
          other.cost + std::hypot(other.exit.x - b.entry.x, other.exit.y - b.entry.y) + b.to_goal;
      other.to_goal = std::min(other.to_goal, via);
    }
  }
  return goal_ends;
}

void SlicedSearch::begin_tree(const Roadmap& roadmap, SearchWorkspace::Impl& workspace, Vec2 source,
                              bool snap_to_free, const OffMeshLinks* links, ClosedListener* listener) {
  start_common(roadmap, workspace, links);
  // The source is the goal of every path read off the tree: a goal's checks.
  // (Not by begin(), whose answer for a start equal to its goal would
  // allocate a path: restarting a warm tree allocates nothing.)
  result_.goal_used = source;
  if (!is_valid_coordinate(source.x) || !is_valid_coordinate(source.y)) {
    return finish(StatusCode::invalid_input, "goal coordinate is not finite or beyond 1e9");
  }
  s_ = to_fixed(source);
  if (fs_->classify(s_).kind == PointContext::Kind::blocked) {
    if (!snap_to_free || fs_->edges().empty()) {
      return finish(StatusCode::goal_blocked, "the goal lies inside the blocked region");
    }
    s_ = snap_point_to_free(*fs_, s_);
  }
  t_ = s_;
  result_.goal_used = result_.start_used = to_world(s_);
  result_.status = StatusCode::in_progress;
  SearchWorkspace::Impl& ws = *ws_;
  const FreeSpace& fs = *fs_;
  const std::size_t n = rm_->node_world.size();
  ws.prepare(n + 2 * end_total());
  stamp_ = ws.stamp;
  S_ = static_cast<std::uint32_t>(n);
  G_ = static_cast<std::uint32_t>(n + 1);
  ws.start_ends.clear();
  ws.shortcuts.clear();
  const PointContext cs = fs.classify(s_);
  cs_ = ct_ = cs;  // (smoothing the paths read off the tree reads the source's context)
  ws.joined.clear();
  join_point(*rm_, ws, s_, cs, ws.joined);
  for (const JoinEdge& j : ws.joined) ws.start_edges.emplace_back(j.to, j.length);
  if (links_) begin_links(cs, cs);
  reverse_links_ = true;
  listener_ = listener;
  astar_ = false;
  direct_ = false;
  allow_partial_ = false;
  closest_ = S_;
  seed_source();
}

void SlicedSearch::relax_start_extras() {
  for (const JoinEdge& j : ws_->start_ends) relax(S_, walk_vertex(j.to), j.length, 0);
  if (direct_) relax(S_, G_, world_distance(s_, t_), 0);
}

void SlicedSearch::expand_link_end(std::uint32_t u) {
  const std::uint32_t e = end_of(u);
  const bool by_link = arrived_by_link(u);
  if (!by_link) {  // walked here: take the link (going back by it again never pays)
    const OffMeshLinks::Link& link = links_->links[e / 2];
    if (link.traversable(e % 2, reverse_links_)) relax(u, link_vertex(e ^ 1u), link.cost, 0);
  }
  if (!by_link && !end_in_open(e)) return;  // no walking through a boundary point
  for (const JoinEdge& j : links_->nodes_of_end(e)) relax(u, j.to, j.length, j.side);
  for (const JoinEdge& j : links_->ends_seen_from_end(e)) relax(u, walk_vertex(j.to), j.length, 0);
  if (ws_->goal_stamp[u] == stamp_) relax(u, G_, ws_->goal_length[u], 0);
}

void SlicedSearch::relax_node_ends(std::uint32_t u) {
  for (const JoinEdge& j : links_->ends_of_node(u)) relax(u, walk_vertex(j.to), j.length, 0);
}

void SlicedSearch::note_closed(std::uint32_t u) {
  if (listener_) listener_->closed(u, ws_->state[u].g);
  if (allow_partial_) {
    const Vec2 p = vertex_world(u);
    const double d = std::hypot(p.x - result_.goal_used.x, p.y - result_.goal_used.y);
    if (d < closest_distance_) {
      closest_distance_ = d;
      closest_ = u;
    }
  }
}

void SlicedSearch::read_path(std::uint32_t last) {
  std::size_t count = 1;
  for (std::uint32_t v = last; v != S_; v = ws_->state[v].parent) ++count;
  result_.path.resize(count);
  result_.links.clear();
  std::size_t index = count - 1;
  for (std::uint32_t v = last;; v = ws_->state[v].parent, --index) {
    result_.path[index] = vertex_world(v);
    if (arrived_by_link(v)) result_.links.push_back({static_cast<std::uint32_t>(index - 1), link_of(v)});
    if (v == S_) break;
  }
  std::reverse(result_.links.begin(), result_.links.end());
}

void SlicedSearch::finish_partial(StatusCode cause) {
  double length = ws_->state[closest_].g;
  std::uint32_t via = closest_;
  if (closest_ < S_) {
    // A node's cost is that of the paths that go on past it (tangent to its
    // hull); a path that ends there may arrive from any side. Join the node
    // like a goal to the closed vertices for the shortest path to it.
    SearchWorkspace::Impl& ws = *ws_;
    const IPoint p = rm_->node_point[closest_];
    const PointContext cp = fs_->classify(p);
    auto consider = [&](std::uint32_t from, double piece) {
      if (from != closest_ && is_closed(from) && ws.state[from].g + piece < length) {
        length = ws.state[from].g + piece;
        via = from;
      }
    };
    ws.joined.clear();
    join_point(*rm_, ws, p, cp, ws.joined);
    for (const JoinEdge& j : ws.joined) consider(j.to, j.length);
    if (sees_directly(*fs_, s_, fs_->classify(s_), p, cp)) consider(S_, world_distance(s_, p));
    for (std::uint32_t e = 0; links_ && e < links_->end_count(); ++e) {
      const OffMeshLinks::Link& link = links_->links[e / 2];
      if (!link.usable[e % 2] || !sees_directly(*fs_, link.end[e % 2], link.context[e % 2], p, cp)) continue;
      consider(link_vertex(e), world_distance(link.end[e % 2], p));
      if (end_in_open(e)) consider(walk_vertex(e), world_distance(link.end[e % 2], p));
    }
  }
  read_path(via);
  if (via != closest_) result_.path.push_back(vertex_world(closest_));
  result_.length = length;
  result_.partial_cause = cause;
  finish(StatusCode::partial,
         cause == StatusCode::out_of_budget
             ? "the search reached its expansion limit: the path ends at the reached point "
               "closest to the goal"
             : "the goal cannot be reached: the path ends at the reached point closest to it");
}

}  // namespace navcore::detail
