// shared_goal.cpp: the shared-goal Dijkstra tree (shared_goal.h).
#include "shared_goal.h"

#include <algorithm>
#include <limits>

namespace navcore::detail {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

void SharedGoalTree::begin(const Roadmap& roadmap, const OffMeshLinks* links, Vec2 goal, bool snap_to_free) {
  roadmap_ = &roadmap;
  links_ = links && links->end_count() > 0 ? links : nullptr;
  search_.begin_tree(roadmap, workspace_.impl(), goal, snap_to_free, links_, this);
  failed_ = search_.finished();
  starts_.clear();
  offers_.clear();
  heap_.clear();
  settled_.clear();
  settled_taken_ = 0;
  open_offers_ = 0;
  unsettled_ = 0;
  frontier_ = -kInfinity;
  const std::size_t vertices = roadmap.node_count() + 2 + 2 * search_.end_total();
  waiting_.assign(vertices, -1);
}

void SharedGoalTree::reserve(const Roadmap& roadmap, const OffMeshLinks* links, std::size_t starts) {
  workspace_.reserve(roadmap, links);
  const std::size_t ends = links ? links->end_count() : 0;
  const std::size_t vertices = roadmap.node_count() + 2 + 2 * ends;
  if (waiting_.size() < vertices) waiting_.resize(vertices, -1);
  offers_.reserve(1);  // a first block
  starts_.reserve(starts);
  heap_.reserve(starts);
  settled_.reserve(starts);
}

void SharedGoalTree::reserve_offers(std::size_t more) {
  // Offers take whole blocks (never moved); a start is on the heap at most
  // once and settles once, so room for every start keeps expansions free of
  // allocation.
  offers_.reserve(offers_.size() + more);
  if (heap_.capacity() < starts_.size()) heap_.reserve(std::max(starts_.size(), 2 * heap_.capacity()));
  if (settled_.capacity() < starts_.size())
    settled_.reserve(std::max(starts_.size(), 2 * settled_.capacity()));
}

std::uint32_t SharedGoalTree::attach(Vec2 start, bool snap_to_free) {
  const auto k = static_cast<std::uint32_t>(starts_.size());
  starts_.push_back(Start{});
  starts_[k].best = kInfinity;
  starts_[k].world = start;
  ++unsettled_;
  reserve_offers(0);
  if (failed_) {
    const PathResult& failure = search_.result();
    settle_failed(k, failure.status, failure.message.c_str());
    return k;
  }
  if (!is_valid_coordinate(start.x) || !is_valid_coordinate(start.y)) {
    settle_failed(k, StatusCode::invalid_input, "start coordinate is not finite or beyond 1e9");
    return k;
  }
  const FreeSpace& fs = *roadmap_->impl().space;
  IPoint p = to_fixed(start);
  PointContext cp = fs.classify(p);
  if (cp.kind == PointContext::Kind::blocked) {
    if (!snap_to_free || fs.edges().empty()) {
      settle_failed(k, StatusCode::start_blocked, "the start lies inside the blocked region");
      return k;
    }
    p = snap_point_to_free(fs, p);
    cp = fs.classify(p);
  }
  Start& st = starts_[k];
  st.p = p;
  st.world = to_world(p);
  const std::uint32_t source = search_.source_vertex();
  const IPoint goal = search_.vertex_point(source);
  if (p == goal) {
    st.best = 0.0;
    st.via = source;
    settle(k);
    return k;
  }
  // Join the start: the nodes it sees, the link ends and the goal it sees directly.
  SearchWorkspace::Impl& ws = workspace_.impl();
  ws.joined.clear();
  join_point(roadmap_->impl(), ws, p, cp, ws.joined);
  const std::size_t ends = links_ ? links_->end_count() : 0;
  reserve_offers(ws.joined.size() + ends + 1);
  for (const JoinEdge& j : ws.joined) offer(k, j.to, j.length);
  for (std::uint32_t e = 0; e < ends; ++e) {
    const OffMeshLinks::Link& link = links_->links[e / 2];
    if (!link.usable[e % 2]) continue;
    if (!sees_directly(fs, p, cp, link.end[e % 2], link.context[e % 2])) continue;
    // Walk to the end, then on by its link (the tree reached the end by the
    // link), or on foot through it when it lies in the open.
    offer(k, search_.link_vertex(e), world_distance(p, link.end[e % 2]));
    if (search_.end_in_open(e)) offer(k, search_.walk_vertex(e), world_distance(p, link.end[e % 2]));
  }
  if (sees_directly(fs, p, cp, goal, fs.classify(goal))) offer(k, source, world_distance(p, goal));
  // Decided already: the tree is complete, or the offer is within what it has closed.
  if (search_.finished() || starts_[k].best <= frontier_) settle(k);
  return k;
}

void SharedGoalTree::offer(std::uint32_t start, std::uint32_t vertex, double length) {
  if (search_.is_closed(vertex)) {
    improve(start, search_.cost(vertex) + length, vertex);
    return;
  }
  offers_.push_back({length, start, waiting_[vertex]});
  waiting_[vertex] = static_cast<std::int32_t>(offers_.size() - 1);
  ++open_offers_;
}

void SharedGoalTree::improve(std::uint32_t start, double cost, std::uint32_t vertex) {
  Start& st = starts_[start];
  if (st.settled || cost >= st.best) return;
  st.best = cost;
  st.via = vertex;
  if (st.heap_slot == kNotQueued) {
    heap_.push_back(start);  // room: reserve_offers
    st.heap_slot = static_cast<std::uint32_t>(heap_.size() - 1);
  }
  heap_sift_up(st.heap_slot);  // its key only went down
}

void SharedGoalTree::heap_sift_up(std::size_t slot) {
  const std::uint32_t start = heap_[slot];
  while (slot > 0) {
    const std::size_t parent = (slot - 1) / 2;
    if (!heap_before(start, heap_[parent])) break;
    heap_place(slot, heap_[parent]);
    slot = parent;
  }
  heap_place(slot, start);
}

void SharedGoalTree::heap_sift_down(std::size_t slot) {
  const std::uint32_t start = heap_[slot];
  const std::size_t n = heap_.size();
  while (true) {
    std::size_t child = 2 * slot + 1;
    if (child >= n) break;
    if (child + 1 < n && heap_before(heap_[child + 1], heap_[child])) ++child;
    if (!heap_before(heap_[child], start)) break;
    heap_place(slot, heap_[child]);
    slot = child;
  }
  heap_place(slot, start);
}

std::uint32_t SharedGoalTree::heap_pop() {
  const std::uint32_t top = heap_.front();
  starts_[top].heap_slot = kNotQueued;
  const std::uint32_t last = heap_.back();
  heap_.pop_back();
  if (!heap_.empty() && last != top) {
    heap_place(0, last);
    heap_sift_down(0);
  }
  return top;
}

void SharedGoalTree::closed(std::uint32_t vertex, double g) {
  frontier_ = g;
  for (std::int32_t i = waiting_[vertex]; i >= 0; i = offers_[static_cast<std::size_t>(i)].next) {
    const Offer& o = offers_[static_cast<std::size_t>(i)];
    improve(o.start, g + o.length, vertex);
    --open_offers_;
  }
  waiting_[vertex] = -1;
  settle_decided(g);
}

void SharedGoalTree::settle_decided(double frontier) {
  while (!heap_.empty() && starts_[heap_.front()].best <= frontier) {
    const std::uint32_t start = heap_pop();
    if (!starts_[start].settled) settle(start);  // (settled already when the tree completed)
  }
}

std::uint64_t SharedGoalTree::step(std::uint64_t max_expansions) {
  std::uint64_t done = 0;
  while (done < max_expansions && unsettled_ > 0 && !search_.finished()) done += search_.step(1);
  if (search_.finished() && unsettled_ > 0) {
    // Complete: every vertex joined to the goal is closed; the rest is decided.
    for (std::uint32_t k = 0; k < starts_.size(); ++k) {
      if (!starts_[k].settled) settle(k);
    }
  }
  return done;
}

void SharedGoalTree::settle_failed(std::uint32_t start, StatusCode code, const char* message) {
  Start& st = starts_[start];
  st.settled = true;
  --unsettled_;
  settled_.push_back(start);
  st.result = PathResult{};
  st.result.status = code;
  st.result.message = message;
  st.result.start_used = st.world;
  st.result.roadmap_version = roadmap_->world_version();
}

void SharedGoalTree::settle(std::uint32_t start) {
  Start& st = starts_[start];
  if (st.best == kInfinity)
    return settle_failed(start, StatusCode::unreachable, "no path joins the start and the goal");
  st.settled = true;
  --unsettled_;
  settled_.push_back(start);
  st.result.status = StatusCode::in_progress;  // read off the tree when taken
}

bool SharedGoalTree::next_settled(std::uint32_t* start) {
  if (!has_settled()) return false;
  *start = settled_[settled_taken_++];
  if (settled_taken_ == settled_.size()) {  // all handed out: reuse the room
    settled_.clear();
    settled_taken_ = 0;
  }
  return true;
}

PathResult SharedGoalTree::take_result(std::uint32_t start, bool smooth) {
  Start& st = starts_[start];
  if (st.result.status == StatusCode::in_progress) {
    read_path(st, st.result);
    if (smooth && st.result.path.size() > 2) smooth_path(st, st.result);
  }
  return std::move(st.result);
}

void SharedGoalTree::smooth_path(const Start& st, PathResult& r) {
  // The path's vertices again, as read_path read them off: the start (no
  // vertex), via, its parents up to the goal.
  const std::uint32_t source = search_.source_vertex();
  std::vector<std::uint32_t> vertex{source};  // (the start's entry is never read)
  for (std::uint32_t v = st.via;; v = search_.parent(v)) {
    vertex.push_back(v);
    if (v == source) break;
  }
  search_.smooth_vertex_path(r, vertex, st.p, roadmap_->impl().space->classify(st.p));
}

void SharedGoalTree::read_path(Start& st, PathResult& r) const {
  r = PathResult{};
  r.status = StatusCode::ok;
  r.roadmap_version = roadmap_->world_version();
  r.expanded = search_.expanded();
  const std::uint32_t source = search_.source_vertex();
  r.start_used = st.world;
  r.goal_used = search_.vertex_world(source);
  r.path.push_back(st.world);
  if (st.via == source && st.p == search_.vertex_point(source)) return;  // the start is the goal
  // Read the path off the tree: start, via, its parents up to the goal. The
  // length is summed from the start in path order, as a search from the
  // start sums it, so the same path gives the same length to the last bit.
  IPoint previous = st.p;
  bool previous_by_link = false;  // the piece ending at the current vertex is the previous vertex's link
  std::uint32_t previous_vertex = source;
  for (std::uint32_t v = st.via;; v = search_.parent(v)) {
    const IPoint q = search_.vertex_point(v);
    if (previous_by_link) {
      r.length += links_->links[search_.end_of(previous_vertex) / 2].cost;
      r.links.push_back({static_cast<std::uint32_t>(r.path.size() - 1), search_.link_of(previous_vertex)});
    } else {
      r.length += world_distance(previous, q);
    }
    r.path.push_back(search_.vertex_world(v));
    if (v == source) break;
    // In the tree v was reached from its parent by the link: towards the goal
    // the piece v -> parent(v) takes it.
    previous_by_link = search_.arrived_by_link(v);
    previous = q;
    previous_vertex = v;
  }
  r.unsmoothed_length = r.length;
}

}  // namespace navcore::detail
