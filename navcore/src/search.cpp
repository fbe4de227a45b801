// search.cpp: path queries on a roadmap. Start and goal are joined to the
// roadmap per query (the shared graph is never modified), then A* (Euclidean
// heuristic, consistent, so the first time the goal is expanded its cost is
// optimal) or Dijkstra runs over nodes 0..n-1 plus the virtual start n and
// goal n+1.
#include "search.h"

#include <algorithm>
#include <array>

#include <cmath>
#include <limits>
#include "cone_roadmap.h"

#include "point_roadmap.h"

namespace navcore {

SearchWorkspace::SearchWorkspace() : impl_(std::make_unique<Impl>()) {}
SearchWorkspace::~SearchWorkspace() = default;
SearchWorkspace::SearchWorkspace(SearchWorkspace&&) noexcept = default;
SearchWorkspace& SearchWorkspace::operator=(SearchWorkspace&&) noexcept = default;

void SearchWorkspace::reserve(const Roadmap& roadmap, const OffMeshLinks* links) {
  Impl& ws = *impl_;
  const Roadmap::Impl& rm = roadmap.impl();
  const std::size_t n = rm.node_world.size();
  const std::size_t ends = links ? links->end_count() : 0;
  // Arrays only grow, their contents kept: a search in progress (between
  // two ticks) goes on as if nothing had happened.
  ws.grow_state(n + 2 + 2 * ends);
  // Room written once: a fresh allocation's pages fault in when first
  // written, which would otherwise fall in a query.
  auto room = [](auto& v, std::size_t count) {
    if (v.capacity() >= count) return;
    const std::size_t used = v.size();
    v.resize(count);
    v.resize(used);
  };
  room(ws.heap, n);
  room(ws.waiting, n);
  room(ws.waiting_next, n);
  if (ws.bucket_head.size() < kOpenListBuckets) ws.bucket_head.resize(kOpenListBuckets, kNoIndex);
  room(ws.visible, n);
  room(ws.start_edges, n);
  room(ws.joined, n);
  room(ws.goal_edges, rm.point_nodes ? n : 0);
  room(ws.expansion.stack, n);  // the windows a join's expansion holds at once
  // The triangular expansion's per-location marks (as its first use sizes them).
  if (const detail::FreeSpace* fs = rm.space.get()) {
    const std::size_t locations = fs->locations().size();
    if (ws.expansion.stamp.size() < locations) ws.expansion.stamp.resize(locations, 0);
  }
}

void SearchWorkspace::Impl::grow_state(std::size_t total) {
  if (state.size() >= total) return;
  // (Stamp 0 is no query's: prepare starts every query at 1 or more.)
  state.resize(total, VertexState{0.0, 0.0, 0, 0, 0, 0});
  goal_length.resize(total);
  goal_stamp.resize(total, 0);
}

void SearchWorkspace::Impl::prepare(std::size_t n) {
  grow_state(n + 2);
  if (++stamp == 0) {  // wrapped: reset every stamp once in 2^32 queries
    for (VertexState& v : state) v.seen = v.closed = 0;
    std::fill(goal_stamp.begin(), goal_stamp.end(), 0);
    stamp = 1;
  }
  heap.clear();
  waiting.clear();
  waiting_next.clear();
  std::fill(bucket_head.begin(), bucket_head.begin() + static_cast<std::ptrdiff_t>(buckets_touched),
            kNoIndex);
  bucket_now = bucket_items = buckets_touched = 0;
  bucket_base = bucket_scale = 0.0;
  start_edges.clear();
}

namespace detail {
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

IPoint snap_point_to_free(const FreeSpace& fs, IPoint p) { return snap_to_boundary(fs, p); }

namespace {

// Inserts p into the convex counter-clockwise polygon `poly` (at least three
// corners): the edges p sees (p right of them or in line) go, p takes their
// place. False when p is inside the polygon or on its boundary (a corner p
// already is counts as inserted). Corners left in line with p stay: they do
// not change a chain's length.
bool insert_into_convex(std::vector<IPoint>& poly, IPoint p, std::vector<IPoint>& scratch) {
  const std::size_t h = poly.size();
  if (std::find(poly.begin(), poly.end(), p) != poly.end()) return true;
  auto sees = [&](std::size_t i) { return orient(poly[i], poly[(i + 1) % h], p) <= 0; };
  std::size_t start = h;  // the first edge p sees after one it does not
  for (std::size_t i = 0; i < h; ++i) {
    if (orient(poly[i], poly[(i + 1) % h], p) == 0) {
      // In line with an edge: between its ends is on the boundary (points
      // in line are ordered along it by x, then y).
      const IPoint lo = std::min(poly[i], poly[(i + 1) % h]), hi = std::max(poly[i], poly[(i + 1) % h]);
      if (lo < p && p < hi) return false;
    }
    if (sees(i) && !sees((i + h - 1) % h)) start = i;
  }
  if (start == h) return false;  // sees no edge (inside), or every edge
  std::size_t end = start;       // the first edge after start p does not see
  while (sees(end % h)) ++end;
  // Keep poly[end] .. poly[start] (cyclic, counter-clockwise), then p.
  scratch.clear();
  for (std::size_t i = end % h;; i = (i + 1) % h) {
    scratch.push_back(poly[i]);
    if (i == start) break;
  }
  scratch.push_back(p);
  poly.swap(scratch);
  return true;
}

}  // namespace

bool chain_round_hull(std::span<const IPoint> hull, IPoint a, IPoint b, bool clockwise, double* length,
                      std::vector<IPoint>& poly, std::vector<IPoint>& scratch) {
  poly.assign(hull.begin(), hull.end());
  if (poly.size() < 3 || !insert_into_convex(poly, a, scratch) || !insert_into_convex(poly, b, scratch))
    return false;
  const auto ia = std::find(poly.begin(), poly.end(), a);
  if (ia == poly.end()) return false;  // inside hull(polygon + b)
  const std::size_t h = poly.size();
  double sum = 0.0;
  for (std::size_t i = static_cast<std::size_t>(ia - poly.begin()); poly[i] != b;) {
    const std::size_t next = clockwise ? (i + h - 1) % h : (i + 1) % h;
    sum += world_distance(poly[i], poly[next]);
    i = next;
  }
  *length = sum;
  return true;
}

}  // namespace detail

namespace detail {

void SlicedSearch::finish(StatusCode code, const char* message) {
  result_.status = code;
  if (message) result_.message = message;
  if (code == StatusCode::ok && result_.unsmoothed_length == 0.0) result_.unsmoothed_length = result_.length;
  result_.expanded = expanded_;
  finished_ = true;
}

void SlicedSearch::start_common(const Roadmap& roadmap, SearchWorkspace::Impl& workspace,
                                const OffMeshLinks* links) {
  result_ = PathResult{};
  result_.roadmap_version = roadmap.world_version();
  expanded_ = 0;
  finished_ = false;
  smoothing_next_ = false;
  rm_ = &roadmap.impl();
  fs_ = rm_->space.get();
  ws_ = &workspace;
  links_ = links && links->end_count() > 0 ? links : nullptr;
  reverse_links_ = false;
  direct_ = false;
  smooth_ = false;  // only begin() turns it on, after classifying both ends
  allow_partial_ = false;
  max_expansions_ = std::numeric_limits<std::uint64_t>::max();
  closest_distance_ = std::numeric_limits<double>::infinity();
  listener_ = nullptr;
  alt_ = nullptr;
  alt_used_ = 0;
  workspace.start_ends.clear();
  workspace.shortcuts.clear();
}

void SlicedSearch::begin(const Roadmap& roadmap, SearchWorkspace::Impl& workspace, const PathQuery& query,
                         const OffMeshLinks* links) {
  start_common(roadmap, workspace, links);
  result_.start_used = query.start;
  result_.goal_used = query.goal;
  allow_partial_ = query.allow_partial;
  max_expansions_ = query.max_expansions;
  astar_ = query.algorithm == SearchAlgorithm::astar;
  if (!valid_point(query.start))
    return finish(StatusCode::invalid_input, "start coordinate is not finite or beyond 1e9");
  if (!valid_point(query.goal))
    return finish(StatusCode::invalid_input, "goal coordinate is not finite or beyond 1e9");
  const FreeSpace& fs = *fs_;
  SearchWorkspace::Impl& ws = *ws_;

  s_ = to_fixed(query.start);
  t_ = to_fixed(query.goal);
  PointContext cs = fs.classify(s_), ct = fs.classify(t_);
  if (cs.kind == PointContext::Kind::blocked) {
    if (!query.snap_to_free || fs.edges().empty()) {
      return finish(StatusCode::start_blocked, "the start lies inside the blocked region");
    }
    s_ = snap_to_boundary(fs, s_);
    cs = fs.classify(s_);
  }
  if (ct.kind == PointContext::Kind::blocked) {
    if (!query.snap_to_free || fs.edges().empty()) {
      return finish(StatusCode::goal_blocked, "the goal lies inside the blocked region");
    }
    t_ = snap_to_boundary(fs, t_);
    ct = fs.classify(t_);
  }
  cs_ = cs;
  ct_ = ct;
  // Exact positions as the fixed-point grid holds them; equal to the input
  // unless it had detail below 2^-31 units or was snapped.
  result_.start_used = to_world(s_);
  result_.goal_used = to_world(t_);
  if (s_ == t_) {
    result_.path = {result_.start_used};
    return finish(StatusCode::ok, nullptr);
  }
  // Direct line of sight: the straight segment is the shortest path (unless
  // an off-mesh link is cheaper than walking: then it is one edge of the
  // search). Clearance roadmaps take it only when it keeps its ends' clearance.
  const PointNodeIndex* point_nodes = rm_->point_nodes.get();
  // Off-mesh links join the corner roadmaps (visibility, theta, yao);
  // find_path on a point-node roadmap (clearance, waypoints) ignores them.
  if (point_nodes) links_ = nullptr;
  const bool direct = fs.direction_free(cs, sub(t_, s_)) && fs.direction_free(ct, sub(s_, t_)) &&
                      fs.segment_interior_clear(s_, t_);
  if (direct && (!point_nodes || point_nodes->direct_first || direct_keeps_clearance(*point_nodes, s_, t_))) {
    if (!has_shortcut_links()) {
      result_.path = {result_.start_used, result_.goal_used};
      result_.length = world_distance(s_, t_);
      return finish(StatusCode::ok, nullptr);
    }
    direct_ = true;
  }

  const std::size_t n = rm_->node_world.size();
  ws.prepare(n + 2 * end_total());
  stamp_ = ws.stamp;
  S_ = static_cast<std::uint32_t>(n);
  G_ = static_cast<std::uint32_t>(n + 1);
  astar_ = query.algorithm == SearchAlgorithm::astar;
  if (point_nodes) {
    // Smoothing would pull a clearance path back to the walls: waypoint graphs only.
    smooth_ = query.smooth && point_nodes->direct_first;
    // Free-point nodes (point_roadmap.h): join the nearest visible ones. A
    // clearance roadmap also takes the straight segment when an end cannot join.
    join_point_nodes(*rm_, s_, ws.join_candidates, ws.start_edges);
    join_point_nodes(*rm_, t_, ws.join_candidates, ws.goal_edges);
    if (ws.start_edges.empty() || ws.goal_edges.empty()) {
      if (direct) {
        result_.path = {result_.start_used, result_.goal_used};
        result_.length = world_distance(s_, t_);
        return finish(StatusCode::ok, nullptr);
      }
      return finish(StatusCode::unreachable, "no path joins the start and the goal");
    }
    for (const auto& [node, len] : ws.goal_edges) {
      ws.goal_length[node] = len;
      ws.goal_stamp[node] = stamp_;
    }
    seed_source();
    return;
  }
  const auto locs = fs.locations();

  // The nodes a point sees: by triangular expansion when the free space has
  // its triangulation (cost of the visible region; not past a node a sight
  // line grazes, expansion.h says why that loses nothing), else by the sweep.
  auto visible_from = [&](IPoint q, const PointContext& cq) {
    ws.visible.clear();
    if (const VisibilityMesh* mesh = fs.mesh()) {
      mesh->visible_nodes_to_join(fs, q, rm_->location_node, ws.expansion, ws.visible, cq.mesh_triangle);
    } else {
      sweep_visible_nodes(fs, q, ws.sweep, ws.visible);
    }
  };
  // Whether a join edge between the query point and a node may end at the
  // node. Visibility graphs: tangent there (fact 2 of free_space.h; no
  // shortest path uses another). Spanners: arriving outside the node's hull
  // (cone_roadmap.h), so that the bend is valid.
  const bool taut = rm_->taut_pruning;
  auto joinable = [&](std::uint32_t loc, IPoint node_to_point) {
    return taut ? fs.passes_through(loc, node_to_point) : outside_hull(locs[loc], node_to_point);
  };
  // Join the start: the nodes it sees, left in a free direction, joinable.
  // For a spanner this is a superset of the start's own cone choices (those
  // are among these nodes), and the goal below is joined to every node that
  // sees it, which includes every node whose cone choice it would be. So the
  // query's graph contains the Θ / Yao graph of nodes + start + goal on every
  // edge a path towards the goal uses, and the stretch bound holds for this
  // query's own path (by the induction of cone_roadmap.h). Its first leg is
  // also the best over every node the start sees, which the smoothing then
  // has less to mend.
  // (An end in the open leaves in every direction: no test then.)
  const bool start_in_open = cs.kind == PointContext::Kind::free;
  visible_from(s_, cs);
  for (std::uint32_t loc : ws.visible) {
    if (rm_->location_node[loc] < 0) continue;
    const IPoint d = sub(locs[loc].p, s_);
    if ((!start_in_open && !fs.direction_free(cs, d)) || !joinable(loc, IPoint{-d.x, -d.y})) continue;
    ws.start_edges.emplace_back(static_cast<std::uint32_t>(rm_->location_node[loc]),
                                world_distance(s_, locs[loc].p));
  }
  // Join the goal the same way, as a per-node edge table.
  std::size_t goal_links = 0;
  visible_from(t_, ct);
  const LandmarkTable* alt = astar_ && !links_ ? rm_->landmarks.get() : nullptr;
  double alt_goal[kMaxLandmarks];
  if (alt) std::fill(alt_goal, alt_goal + alt->count, std::numeric_limits<double>::infinity());
  const bool goal_in_open = ct.kind == PointContext::Kind::free;
  for (std::uint32_t loc : ws.visible) {
    if (rm_->location_node[loc] < 0) continue;
    const IPoint d = sub(locs[loc].p, t_);
    if (!goal_in_open && !fs.direction_free(ct, d)) continue;
    const auto node = static_cast<std::uint32_t>(rm_->location_node[loc]);
    const bool joined = joinable(loc, IPoint{-d.x, -d.y});
    if (joined) {
      ws.goal_length[node] = world_distance(t_, locs[loc].p);
      ws.goal_stamp[node] = stamp_;
      ++goal_links;
    }
    if (alt && joined) {
      // The goal's landmark distances, over its join: the distances in the
      // query's own graph (landmarks.h).
      const double* from_landmarks = &alt->distance[static_cast<std::size_t>(node) * alt->count];
      const double length = world_distance(t_, locs[loc].p);
      for (unsigned k = 0; k < alt->count; ++k)
        alt_goal[k] = std::min(alt_goal[k], from_landmarks[k] + length);
    }
  }
  alt_ = nullptr;
  alt_used_ = 0;
  if (alt) {
    for (unsigned k = 0; k < alt->count; ++k) {
      if (!std::isfinite(alt_goal[k])) continue;  // the goal is not connected to that landmark
      alt_index_[alt_used_] = k;
      alt_goal_[alt_used_++] = alt_goal[k] * (1.0 - 1e-12);  // the margin of heuristic()
    }
    if (alt_used_ > 0) alt_ = alt;
  }
  if (links_) goal_links += begin_links(cs, ct);
  const bool start_joined = !ws.start_edges.empty() || !ws.start_ends.empty() || direct_;
  if ((!start_joined || (goal_links == 0 && !direct_)) && !allow_partial_) {
    return finish(StatusCode::unreachable, "no path joins the start and the goal");
  }
  smooth_ = query.smooth;
  closest_ = S_;
  seed_source();
}

void SlicedSearch::seed_source() {
  SearchWorkspace::Impl::VertexState& s = ws_->state[S_];
  s.g = 0.0;
  s.h = heuristic(S_);
  s.seen = stamp_;
  // Buckets of a 128th of the straight distance from the source's key on,
  // 1024 of them (then one for the rest): keys far beyond a path's length
  // stay unsorted. Without a distance (a tree search) there is one bucket.
  const double straight = world_distance(s_, t_);
  ws_->bucket_base = s.h;
  ws_->bucket_scale = straight > 0.0 ? 128.0 / straight : 0.0;
  if (ws_->bucket_head.size() < kOpenListBuckets) ws_->bucket_head.assign(kOpenListBuckets, kNoIndex);
  ws_->heap.push_back({s.h, 0.0, S_});
}

void SlicedSearch::queue_push(const SearchWorkspace::Impl::HeapItem& item) {
  SearchWorkspace::Impl& ws = *ws_;
  // The bucket of a key, monotone in the key (so every heaped key is below
  // every waiting one); NaN-free: keys are finite sums of finite lengths.
  const double at = (item.f - ws.bucket_base) * ws.bucket_scale;
  const std::size_t last = ws.bucket_head.size() - 1;
  // (Through int64: a conversion to unsigned costs a branch and a second one.)
  const std::size_t k = at <= 0.0 ? 0
                        : at >= static_cast<double>(last)
                            ? last
                            : static_cast<std::size_t>(static_cast<std::int64_t>(at));
  if (k <= ws.bucket_now) {
    ws.heap.push_back(item);
    std::push_heap(ws.heap.begin(), ws.heap.end(), HeapGreater{});
    return;
  }
  ws.waiting_next.push_back(ws.bucket_head[k]);
  ws.bucket_head[k] = static_cast<std::uint32_t>(ws.waiting.size());
  ws.waiting.push_back(item);
  ++ws.bucket_items;
  ws.buckets_touched = std::max(ws.buckets_touched, k + 1);
}

SearchWorkspace::Impl::HeapItem SlicedSearch::queue_pop() {
  SearchWorkspace::Impl& ws = *ws_;
  while (ws.heap.empty()) {  // the next bucket that holds keys: heap it
    const std::size_t k = ++ws.bucket_now;
    for (std::uint32_t i = ws.bucket_head[k]; i != kNoIndex; i = ws.waiting_next[i])
      ws.heap.push_back(ws.waiting[i]);
    ws.bucket_head[k] = kNoIndex;
    ws.bucket_items -= ws.heap.size();
    std::make_heap(ws.heap.begin(), ws.heap.end(), HeapGreater{});
  }
  std::pop_heap(ws.heap.begin(), ws.heap.end(), HeapGreater{});
  const SearchWorkspace::Impl::HeapItem item = ws.heap.back();
  ws.heap.pop_back();
  return item;
}

double SlicedSearch::heuristic(std::uint32_t v) const {
  if (!astar_ || v == G_ || v == S_) return 0.0;  // S is expanded first, G last
  // (A roadmap node's point without a call.)
  const Vec2 p = v < S_ ? rm_->node_world[v] : vertex_world(v);
  // sqrt of the sum of squares, not hypot: a tenth of the query time on the
  // maps, and no overflow is possible below |coordinate| = 1e9.
  auto distance = [](Vec2 a, Vec2 b) {
    return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y));
  };
  double h = distance(p, result_.goal_used);
  // Through a shortcut link a goal may be nearer than in the plane.
  for (const auto& sc : ws_->shortcuts) h = std::min(h, distance(p, sc.entry) + sc.to_goal);
  if (alt_ && v < S_) {
    // Landmark bounds dt - dv, less a relative 1e-12 of dt + dv for the
    // rounding of the summed lengths (so they never exceed the exact bound
    // the search's sums meet): dt (1 - 1e-12) - dv (1 + 1e-12), the first
    // factor applied once per query (alt_goal_).
    // A vertex not connected to a landmark (dv infinite) is not connected to
    // the goal either; its bound is then -inf (dt is finite): no test needed.
    const double* from_landmarks = &alt_->distance[static_cast<std::size_t>(v) * alt_->count];
    constexpr double kUp = 1.0 + 1e-12;
    if (alt_used_ == alt_->count) {  // every landmark reaches the goal: no index
      for (unsigned i = 0; i < alt_used_; ++i) h = std::max(h, alt_goal_[i] - from_landmarks[i] * kUp);
    } else {
      for (unsigned i = 0; i < alt_used_; ++i)
        h = std::max(h, alt_goal_[i] - from_landmarks[alt_index_[i]] * kUp);
    }
  }
  return h;
}

void SlicedSearch::relax(std::uint32_t from, std::uint32_t to, double len, std::int8_t side) {
  SearchWorkspace::Impl& ws = *ws_;
  SearchWorkspace::Impl::VertexState& t = ws.state[to];
  if (t.closed == stamp_) return;
  const double g = ws.state[from].g + len;
  if (t.seen == stamp_) {
    if (t.g <= g) return;
  } else {
    t.seen = stamp_;
    t.h = heuristic(to);
  }
  t.g = g;
  t.parent = from;
  t.arrive_side = side;
  queue_push({g + t.h, g, to});
}

std::uint64_t SlicedSearch::step(std::uint64_t max_expansions, bool pause_before_smoothing) {
  if (finished_) return 0;
  if (smoothing_next_) {
    smoothing_next_ = false;
    finish_found(false);
    return 0;
  }
  const Roadmap::Impl& rm = *rm_;
  SearchWorkspace::Impl& ws = *ws_;
  const auto locs = fs_->locations();
  std::uint64_t done = 0;
  while (done < max_expansions) {
    if (expanded_ >= max_expansions_) {
      if (allow_partial_) {
        finish_partial(StatusCode::out_of_budget);
      } else {
        finish(StatusCode::out_of_budget, "the search reached its expansion limit");
      }
      return done;
    }
    if (queue_empty()) {
      if (allow_partial_) {
        finish_partial(StatusCode::unreachable);
        return done;
      }
      // (A tree has no goal: closing every vertex is how it completes, and
      // no one reads a message, whose string would allocate in a tick.)
      finish(StatusCode::unreachable, listener_ ? nullptr : "no path joins the start and the goal");
      return done;
    }
    const auto item = queue_pop();
    const std::uint32_t u = item.node;
    SearchWorkspace::Impl::VertexState& us = ws.state[u];
    if (us.closed == stamp_ || item.g > us.g) continue;  // stale entry
    us.closed = stamp_;
    if (u == G_) {
      finish_found(pause_before_smoothing);
      return done;
    }
    ++done;
    ++expanded_;
    if (listener_ || allow_partial_) note_closed(u);
    if (u == S_) {
      for (const auto& [v, len] : ws.start_edges) {
        relax(S_, v, len,
              rm.point_nodes ? std::int8_t{0}
                             : static_cast<std::int8_t>(
                                   hull_side(locs[rm.node_location[v]], sub(rm.node_point[v], s_))));
      }
      if (links_ || direct_) relax_start_extras();
      continue;
    }
    if (u > G_) {  // an off-mesh link end: it may bend any way, like a start
      expand_link_end(u);
      continue;
    }
    if (!rm.taut_pruning) {
      for (std::uint32_t k = rm.offsets[u]; k < rm.offsets[u + 1]; ++k)
        relax(u, rm.targets[k], rm.lengths[k], 0);
      if (ws.goal_stamp[u] == stamp_) relax(u, G_, ws.goal_length[u], 0);
      if (links_) relax_node_ends(u);
      continue;
    }
    // Taut successors only (taut_successors in roadmap_impl.h says why).
    std::uint32_t b = 0, e = 0;
    taut_successors(rm, u, us.parent < S_ ? rm.node_point[us.parent] : vertex_point(us.parent),
                    us.arrive_side, &b, &e);
    for (std::uint32_t k = b; k < e; ++k) relax(u, rm.targets[k], rm.lengths[k], rm.arrive_side[k]);
    if (ws.goal_stamp[u] == stamp_) relax(u, G_, ws.goal_length[u], 0);
    if (links_) relax_node_ends(u);
  }
  return done;
}

void SlicedSearch::finish_found(bool pause_before_smoothing) {
  // A path of three or more points (the goal not reached from the start
  // itself) is smoothed. A pause leaves even reading it for the next step:
  // it allocates, and a tick that finishes nothing allocates nothing.
  const bool smooths = smooth_ && ws_->state[G_].parent != S_;
  if (smooths && pause_before_smoothing) {
    smoothing_next_ = true;
    return;
  }
  read_path(G_);
  result_.length = ws_->state[G_].g;
  result_.unsmoothed_length = result_.length;
  if (smooths) smooth_path();
  finish(StatusCode::ok, nullptr);
}

// Greedy shortcutting: from each kept point, jump to the farthest later point
// (at most kShortcutReach ahead) whose straight piece is valid and keeps both bends valid (the one at the
// kept point, arriving from the previous kept point, and the one at the
// target, leaving along the original path). The original next point always
// qualifies (the path so far ends with a validated bend there), so the
// result is valid and never longer (triangle inequality).
void SlicedSearch::smooth_path() {
  const std::size_t n = result_.path.size();
  std::vector<std::uint32_t> vertex(n);  // the search vertex of each point
  for (std::uint32_t v = G_, k = static_cast<std::uint32_t>(n);; v = ws_->state[v].parent) {
    vertex[--k] = v;
    if (v == S_) break;
  }
  smooth_vertex_path(result_, vertex, s_, cs_);
}

PointContext SlicedSearch::vertex_context(std::uint32_t v) const {
  if (v == S_) return cs_;
  if (v == G_) return ct_;
  const std::uint32_t e = end_of(v);
  return links_->links[e / 2].context[e % 2];
}

void SlicedSearch::smooth_vertex_path(PathResult& result, const std::vector<std::uint32_t>& vertex,
                                      IPoint first, const PointContext& first_at) {
  const std::size_t n = result.path.size();
  std::vector<IPoint> points(n);
  points[0] = first;
  for (std::size_t k = 1; k < n; ++k) points[k] = vertex_point(vertex[k]);
  // The contexts where walked stretches end: the path's ends and the ends of
  // every link piece (no piece from the first point takes a link: a start
  // walks to its first vertex).
  std::vector<PointContext> at(n);
  std::vector<std::int32_t> link_of_piece(n, -1);  // piece k -> k + 1: its link's index, or -1
  at[0] = first_at;
  at[n - 1] = vertex_context(vertex[n - 1]);
  for (const PathLinkPiece& piece : result.links) {
    // (Both ends of the piece name its link.)
    link_of_piece[piece.piece] = static_cast<std::int32_t>(end_of(vertex[piece.piece + 1]) / 2);
    at[piece.piece] = vertex_context(vertex[piece.piece]);
    at[piece.piece + 1] = vertex_context(vertex[piece.piece + 1]);
  }
  // The walked stretches, between the pieces that take off-mesh links, are
  // smoothed one by one: a link's ends stay where they are (its cost is not
  // its length, and nothing may bypass it).
  const std::vector<Vec2> raw = std::move(result.path);
  std::vector<Vec2> out;
  std::vector<PathLinkPiece> out_links;
  std::vector<IPoint> pts;
  double length = 0.0;
  for (std::size_t first_point = 0; first_point < n;) {
    std::size_t last = first_point;
    while (last + 1 < n && link_of_piece[last] < 0) ++last;
    pts.assign(points.begin() + static_cast<std::ptrdiff_t>(first_point),
               points.begin() + static_cast<std::ptrdiff_t>(last + 1));
    if (pts.size() > 2) smooth_stretch(pts, at[first_point], at[last]);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      // (The ends as the search had them: the start and goal used, a link's
      // own end.)
      out.push_back(k == 0 ? raw[first_point] : k + 1 == pts.size() ? raw[last] : to_world(pts[k]));
      if (k > 0) length += world_distance(pts[k - 1], pts[k]);
    }
    if (last + 1 == n) break;
    // The link from raw[last] to raw[last + 1].
    const OffMeshLinks::Link& link = links_->links[static_cast<std::size_t>(link_of_piece[last])];
    out_links.push_back({static_cast<std::uint32_t>(out.size() - 1), link.id});
    length += link.cost;
    first_point = last + 1;
  }
  result.path = std::move(out);
  result.links = std::move(out_links);
  result.length = length;
}

// One walked stretch pulled taut and shortcut (smooth_path): pts runs from
// one end (context first_at) to the other (last_at), its interior points
// roadmap nodes; on return it is the smoothed stretch, never longer.
void SlicedSearch::smooth_stretch(std::vector<IPoint>& pts, const PointContext& first_at,
                                  const PointContext& last_at) {
  const FreeSpace& fs = *fs_;
  const IPoint stretch_start = pts.front(), stretch_end = pts.back();
  const std::size_t raw_last = pts.size() - 1;
  auto length_of = [](const std::vector<IPoint>& p) {
    double length = 0.0;
    for (std::size_t k = 1; k < p.size(); ++k) length += world_distance(p[k - 1], p[k]);
    return length;
  };
  // Pulls pts taut through its corridor of triangles (funnel.cpp), kept only
  // when every piece and bend is valid and it is no longer.
  // Each point's context, classified once (every test below needs them).
  // The ends' contexts come from begin() (a free point costs a point
  // location; the corners between are found by bisection).
  auto context = [&](std::size_t k, std::size_t last, const std::vector<IPoint>& p) {
    if (k == 0) return first_at;
    if (k == last) return last_at;
    return fs.classify(p[k]);
  };
  std::vector<PointContext> at(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) at[k] = context(k, raw_last, pts);
  const VisibilityMesh* mesh = fs.mesh();
  std::vector<IPoint> taut;
  std::vector<PointContext> taut_at;
  bool taut_now = false;  // pts is the funnel's taut path
  // Every piece of p valid, and every bend between its ends.
  auto pieces_valid = [&](const std::vector<IPoint>& p, const std::vector<PointContext>& p_at) {
    for (std::size_t k = 0; k + 1 < p.size(); ++k) {
      if (!fs.segment_valid(p_at[k], p_at[k + 1])) return false;
      if (k > 0 && !bend_valid(fs, p[k - 1], p_at[k], p[k + 1])) return false;
    }
    return true;
  };
  auto pull = [&]() {
    if (!mesh || pts.size() < 3 || !mesh->taut_path(fs, pts, ws_->funnel, taut)) return;
    if (!(taut.front() == stretch_start) || !(taut.back() == stretch_end)) return;
    taut_at.resize(taut.size());
    for (std::size_t k = 0; k < taut.size(); ++k) taut_at[k] = context(k, taut.size() - 1, taut);
    if (!pieces_valid(taut, taut_at)) return;
    if (length_of(taut) <= length_of(pts)) {
      pts.swap(taut);
      at.swap(taut_at);
      taut_now = true;
    }
  };
  // Greedy farthest-first shortcuts, keeping both bends of each valid. After
  // the funnel they can still help: a shortcut may pass an obstacle on its
  // other side, which no path in the corridor does. True when one was taken.
  // A shortcut reaches at most kShortcutReach points ahead: over the whole
  // path the tests were quadratic in its length (a third of a Θ_12 query on
  // brc202d), and after the funnel a longer shortcut is rare (the smoothed
  // p99 stretch moves by under 0.0005 on the Moving AI maps, docs/benchmarks.md).
  // On a taut path a valid shortcut i -> j is not homotopic to the path
  // between (that is already the shortest such), so an obstacle lies between
  // the two: one the path wraps at a skipped bend (a taut path touches what
  // holds it), which can cross neither the path nor the chord, so it lies
  // inside the box of pts[i..j]. When no skipped bend has a ring that fits
  // that box, the shortcut is ruled out before any exact test (most bends
  // are on walls).
  constexpr std::size_t kShortcutReach = 8;
  // Per point of a taut path, what it may hold: unknown where the test does
  // not decide (not a corner the path bends at, or where more than two
  // boundary edges meet), else the boxes of the rings of its two edges.
  struct Hold {
    bool unknown = true;
    std::array<PointBox, 2> rings;
    bool fits(IPoint lo, IPoint hi) const {
      return unknown || rings[0].within(lo, hi) || rings[1].within(lo, hi);
    }
  };
  std::vector<Hold> holds;
  auto shortcut = [&]() {
    const std::size_t last = pts.size() - 1;
    if (taut_now) {
      holds.assign(pts.size(), Hold{});
      for (std::size_t k = 1; k < last; ++k) {
        // (A point the path runs straight through holds nothing the test
        // knows of: it stays unknown, and the exact tests decide.)
        if (at[k].kind != PointContext::Kind::on_location ||
            cross_sign(sub(pts[k], pts[k - 1]), sub(pts[k + 1], pts[k])) == 0)
          continue;
        holds[k].unknown = fs.ring_boxes_at(at[k].index, holds[k].rings) != holds[k].rings.size();
      }
    }
    std::vector<std::size_t> kept{0};
    std::size_t i = 0;
    IPoint lo[kShortcutReach + 1], hi[kShortcutReach + 1];  // box of pts[i..i+k]
    while (i < last) {
      std::size_t next = i + 1;
      const std::size_t reach = std::min(last, i + kShortcutReach);
      if (taut_now) {
        lo[0] = hi[0] = pts[i];
        for (std::size_t k = 1; k <= reach - i; ++k) {
          const IPoint p = pts[i + k];
          lo[k] = {std::min(lo[k - 1].x, p.x), std::min(lo[k - 1].y, p.y)};
          hi[k] = {std::max(hi[k - 1].x, p.x), std::max(hi[k - 1].y, p.y)};
        }
      }
      for (std::size_t j = reach; j > i + 1; --j) {
        if (taut_now) {
          bool island = false;
          for (std::size_t k = i + 1; k < j && !island; ++k) island = holds[k].fits(lo[j - i], hi[j - i]);
          if (!island) continue;
        }
        if (kept.size() >= 2 && !bend_valid(fs, pts[kept[kept.size() - 2]], at[i], pts[j])) continue;
        if (j < last && !bend_valid(fs, pts[i], at[j], pts[j + 1])) continue;
        if (!fs.segment_valid(at[i], at[j])) continue;
        next = j;
        break;
      }
      kept.push_back(next);
      i = next;
    }
    if (kept.size() == pts.size()) return false;
    std::vector<IPoint> cut;
    std::vector<PointContext> cut_at;
    cut.reserve(kept.size());
    cut_at.reserve(kept.size());
    for (std::size_t k : kept) {
      cut.push_back(pts[k]);
      cut_at.push_back(at[k]);
    }
    pts.swap(cut);
    at.swap(cut_at);
    return true;
  };
  // Other sides. The funnel keeps the path's homotopy, and a shortcut only
  // crosses to the other side of an obstacle it can pass in one straight
  // piece: where the search went round an island on one side and the other
  // side is shorter (a spanner's detours can make the wrong side the cheaper
  // one in the graph), neither finds it. So for each ring the taut path
  // wraps (bends at its corners, all turning one way), between A, the point
  // before its first such bend, and B, the one after its last:
  //  - the other side costs at least the shortest way from A to B with the
  //    ring's convex hull on that side: the chain of hull(ring + A + B) from
  //    A to B on that side (further obstacles only add). Unless that is
  //    shorter than the path from A to B, the side is kept (most rings: a
  //    wall, or an island wrapped the short way);
  //  - else the path is walked round the ring's other side along its
  //    boundary (valid: every piece runs on a boundary edge, every bend has
  //    the ring on one side) and pulled taut through that corridor, which
  //    finds the way past whatever else is there; kept when valid and shorter.
  // The pull runs between the points around A and B, so it may also drop A
  // or B (corners that hold the path up on this side only). The bound with A
  // and B fixed can then skip a side that would pay: one from those outer
  // points is sound for the step too, but lets more walks through than it
  // mends (Θ_12: instructions +6 % on Caldera and +16 % on arena2 for a p99
  // of 1.0088 instead of 1.0092), so the cheaper test stays.
  // At most kOtherSideRounds replacements (each one restarts the scan), and
  // no walk over more than kMaxRingWalk boundary vertices (on Aurora such
  // walks were a third of all, half of the step's work, and replaced 9 of
  // 2,990 paths).
  constexpr int kOtherSideRounds = 4;
  constexpr std::uint32_t kMaxRingWalk = 256;
  std::vector<IPoint> hull, walk, pulled;
  std::vector<PointContext> pulled_at;
  std::vector<std::uint32_t> rings_tried, bend_ring;
  std::vector<std::int8_t> bend_turn;
  auto pass_other_side = [&]() {
    if (!mesh || pts.size() < 3) return false;
    const std::size_t last = pts.size() - 1;
    // Per point, the ring whose corner it is and the path's turn there: a
    // bend at a location with two boundary edges, both of one ring (else
    // kNoIndex).
    bend_ring.assign(pts.size(), kNoIndex);
    bend_turn.assign(pts.size(), 0);
    for (std::size_t k = 1; k < last; ++k) {
      if (at[k].kind != PointContext::Kind::on_location) continue;
      const auto edges = fs.incident_edges(at[k].index);
      if (edges.size() != 2) continue;
      const std::uint32_t r = fs.ring_of_edge(edges[0]);
      const int turn = cross_sign(sub(pts[k], pts[k - 1]), sub(pts[k + 1], pts[k]));
      if (fs.ring_of_edge(edges[1]) != r || turn == 0) continue;
      bend_ring[k] = r;
      bend_turn[k] = static_cast<std::int8_t>(turn);
    }
    rings_tried.clear();
    for (std::size_t first = 1; first < last; ++first) {
      const std::uint32_t r = bend_ring[first];
      const int turn = bend_turn[first];
      if (r == kNoIndex || std::find(rings_tried.begin(), rings_tried.end(), r) != rings_tried.end())
        continue;
      rings_tried.push_back(r);
      std::size_t final = first;
      bool one_way = true;
      for (std::size_t k = first + 1; k < last; ++k) {
        if (bend_ring[k] != r) continue;
        one_way = one_way && bend_turn[k] == turn;
        final = k;
      }
      if (!one_way) continue;
      const std::size_t a = first - 1, b = final + 1;
      // The lower bound. Turning left (turn > 0) the path has the ring on its
      // left; the other side has it on the right, so the chain runs from A to
      // B clockwise round hull(ring + A + B), i.e. backwards in its
      // counter-clockwise order (forwards when turn < 0).
      double bound = 0.0;
      // (walk and hull: scratch here; the walk below is made after.)
      if (!chain_round_hull(fs.ring_hull(r), pts[a], pts[b], turn > 0, &bound, walk, hull)) continue;
      double now = 0.0;
      for (std::size_t k = a + 1; k <= b; ++k) now += world_distance(pts[k - 1], pts[k]);
      if (!(bound < now)) continue;
      // The walk: pts[first] and pts[final] are vertices of ring r; edge
      // e0 + i leaves its vertex i, with the blocked side on its left, so
      // the ring's edge order keeps it on the left (the side a path turning
      // left has it on): the other side walks against that order.
      const std::uint32_t e0 = fs.ring_edge_range(r).first, e1 = fs.ring_edge_range(r).second;
      auto vertex_of = [&](std::size_t k) {
        for (std::uint32_t e : fs.incident_edges(at[k].index))
          if (fs.edges()[e].a == at[k].index) return e - e0;
        return std::uint32_t{0};  // (unreached: one of the two edges leaves the corner)
      };
      const std::uint32_t n = e1 - e0, from = vertex_of(first), to = vertex_of(final);
      const bool forward = turn < 0;
      // (One corner: the other side is the whole ring, round to it again.)
      const std::uint32_t arc = forward ? (to + n - from) % n : (from + n - to) % n;
      const std::uint32_t steps = arc == 0 ? n : arc;
      if (steps > kMaxRingWalk) continue;
      // Pulled between the points around A and B (pts[lo], pts[hi]), so that
      // the funnel also moves A and B; the rest of the path stays as it is.
      const std::size_t lo = a > 0 ? a - 1 : 0, hi = b < last ? b + 1 : last;
      walk.assign(pts.begin() + static_cast<std::ptrdiff_t>(lo),
                  pts.begin() + static_cast<std::ptrdiff_t>(first));
      for (std::uint32_t step = 0; step <= steps; ++step)
        walk.push_back(fs.edge_from(e0 + (forward ? (from + step) % n : (from + n - step) % n)));
      walk.insert(walk.end(), pts.begin() + static_cast<std::ptrdiff_t>(b),
                  pts.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
      if (!mesh->taut_path(fs, walk, ws_->funnel, pulled) || !(pulled.front() == pts[lo]) ||
          !(pulled.back() == pts[hi]))
        continue;
      double before = 0.0;
      for (std::size_t k = lo + 1; k <= hi; ++k) before += world_distance(pts[k - 1], pts[k]);
      if (!(length_of(pulled) < before)) continue;
      pulled_at.resize(pulled.size());
      pulled_at.front() = at[lo];
      pulled_at.back() = at[hi];
      for (std::size_t k = 1; k + 1 < pulled.size(); ++k) pulled_at[k] = fs.classify(pulled[k]);
      // Valid in itself, and where it joins the rest of the path.
      const bool valid = (lo == 0 || bend_valid(fs, pts[lo - 1], at[lo], pulled[1])) &&
                         (hi == last || bend_valid(fs, pulled[pulled.size() - 2], at[hi], pts[hi + 1])) &&
                         pieces_valid(pulled, pulled_at);
      if (!valid) continue;
      // pts[..lo) + pulled + pts(hi..]: taut, but perhaps at pts[lo] and
      // pts[hi] (the island filter of the shortcuts below only skips
      // candidates, so that costs nothing but a rare shortcut).
      walk.assign(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(lo));
      walk.insert(walk.end(), pulled.begin(), pulled.end());
      walk.insert(walk.end(), pts.begin() + static_cast<std::ptrdiff_t>(hi) + 1, pts.end());
      pts.swap(walk);
      at.erase(at.begin() + static_cast<std::ptrdiff_t>(lo),
               at.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
      at.insert(at.begin() + static_cast<std::ptrdiff_t>(lo), pulled_at.begin(), pulled_at.end());
      return true;
    }
    return false;
  };
  pull();
  for (int round = 0; round < kOtherSideRounds && taut_now && pass_other_side(); ++round) {
  }
  if (shortcut()) pull();  // taut again in the shortcut's corridor
}

}  // namespace detail

PathResult find_path(const Roadmap& roadmap, SearchWorkspace& workspace, const PathQuery& query) {
  return find_path(roadmap, nullptr, workspace, query);
}

PathResult find_path(const Roadmap& roadmap, const OffMeshLinks* links, SearchWorkspace& workspace,
                     const PathQuery& query) {
  if (links && links->roadmap != &roadmap) {
    PathResult r;
    r.status = StatusCode::invalid_input;
    r.message = "the off-mesh links were joined to another roadmap";
    return r;
  }
  detail::SlicedSearch search;
  search.begin(roadmap, workspace.impl(), query, links);
  while (!search.finished()) search.step(std::numeric_limits<std::uint64_t>::max());
  return search.take_result();
}

}  // namespace navcore
