// shared_goal.h (internal): one Dijkstra tree grown from a goal that serves
// every agent heading there (a crowd to a rally point).
//
// The tree is a SlicedSearch from the goal over the graph with one-way links
// reversed (begin_tree), so a vertex's cost is its exact cost *to* the goal.
// A start is joined to the graph like a query start (the nodes it sees, the
// link ends and the goal it sees directly); each joined vertex v offers the
// start the cost d(v) + |start v| once v is closed. The start is settled as
// soon as its best offer is no larger than the cost of the vertex the tree
// closes: every vertex not yet closed costs at least that much, so no later
// offer can be cheaper (Dijkstra's own argument, with the start as one more
// vertex). The tree only grows while some attached start is unsettled, a
// budgeted number of expansions at a time, and keeps what it has grown for
// later starts. No heap allocation per expansion: offer lists and the offer
// heap get their room when a start attaches.
//
// A unit of work stays small as a crowd attaches: the starts and their
// offers (most of a tree's memory: with a thousand starts the offers alone
// are megabytes, and one doubling of them copied all of them within a
// single attach) live in blocks that are never moved, so growing adds a
// block, not a copy of everything so far. The offer heap holds each
// unsettled start once (its best offer), so it is as long as the starts,
// not as the offers made; it and the other per-start lists still double,
// at 4 bytes a start.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "search.h"

namespace navcore::detail {

/// A growable array in blocks of kBlock elements that never move; clear()
/// keeps the blocks (and the elements in them, overwritten by later pushes).
template <class T, std::size_t kBlock>
class BlockArray {
 public:
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return blocks_[i / kBlock][i % kBlock]; }
  const T& operator[](std::size_t i) const { return blocks_[i / kBlock][i % kBlock]; }
  void push_back(T value) {
    if (size_ == blocks_.size() * kBlock) blocks_.push_back(std::make_unique<T[]>(kBlock));
    (*this)[size_++] = std::move(value);
  }
  void clear() { size_ = 0; }
  /// Room for n elements without allocating.
  void reserve(std::size_t n) {
    while (blocks_.size() * kBlock < n) blocks_.push_back(std::make_unique<T[]>(kBlock));
  }

 private:
  std::vector<std::unique_ptr<T[]>> blocks_;
  std::size_t size_ = 0;
};

class SharedGoalTree final : public ClosedListener {
 public:
  /// (Re)starts the tree towards `goal`: one unit of work (the goal's join).
  /// Forgets every attached start.
  void begin(const Roadmap& roadmap, const OffMeshLinks* links, Vec2 goal, bool snap_to_free);
  /// Attaches a start (one unit of work: its join) and returns its index.
  /// It may be settled at once (a blocked start, a failed goal, a start the
  /// tree already decides).
  std::uint32_t attach(Vec2 start, bool snap_to_free);
  /// Expands at most `max_expansions` vertices while some start is unsettled.
  std::uint64_t step(std::uint64_t max_expansions);
  /// Some attached start is unsettled.
  bool needs_work() const { return unsettled_ > 0; }
  /// The next start settled and not yet taken, in the order they were
  /// settled; false when there is none.
  bool next_settled(std::uint32_t* start);
  bool has_settled() const { return settled_taken_ < settled_.size(); }
  /// The start next_settled() gives next (when has_settled()).
  std::uint32_t peek_settled() const { return settled_[settled_taken_]; }
  /// A settled start's path, not taken yet, bends (has three or more
  /// points): the paths that take_result() smooths when asked.
  bool path_bends(std::uint32_t start) const {
    const Start& st = starts_[start];
    return st.result.status == StatusCode::in_progress && st.via != search_.source_vertex();
  }
  /// A settled start's result, its path read off the tree now (call once,
  /// before the tree is begun again), and smoothed if asked (as
  /// PathQuery::smooth would smooth a search's own). Settling only marks a
  /// start, so that one expansion that settles many starts stays one cheap
  /// unit of work; reading each path is a unit of its own.
  PathResult take_result(std::uint32_t start, bool smooth = false);
  std::uint64_t expanded() const { return search_.expanded(); }
  /// Starts attached since the tree was begun (their records are kept until then).
  std::size_t start_count() const { return starts_.size(); }
  /// Sizes the tree's memory for `roadmap` (and its links) and a crowd of
  /// `starts`, so that growing a tree on it does not allocate per vertex
  /// (QueryService::prepare). Only grows: a tree in progress goes on unharmed.
  void reserve(const Roadmap& roadmap, const OffMeshLinks* links, std::size_t starts);

 private:
  struct Start {
    IPoint p;
    Vec2 world;
    double best = 0.0;      // cheapest offer so far
    std::uint32_t via = 0;  // the vertex that made it
    bool settled = false;
    std::uint32_t heap_slot = kNotQueued;  // its place in heap_, while queued
    PathResult result;
  };
  static constexpr std::uint32_t kNotQueued = 0xffffffffu;
  struct Offer {    // (16 bytes: the double first)
    double length;  // |start v|
    std::uint32_t start;
    std::int32_t next;  // next offer waiting on the same vertex, or -1
  };
  void closed(std::uint32_t vertex, double g) override;
  void offer(std::uint32_t start, std::uint32_t vertex, double length);
  void improve(std::uint32_t start, double cost, std::uint32_t vertex);
  void settle(std::uint32_t start);
  void read_path(Start& st, PathResult& r) const;
  void smooth_path(const Start& st, PathResult& r);
  void settle_failed(std::uint32_t start, StatusCode code, const char* message);
  void settle_decided(double frontier);
  void reserve_offers(std::size_t more);
  // The offer heap: unsettled starts with an offer, least best offer first,
  // ties to the earlier start (a total order: the order starts settle in
  // does not depend on the heap).
  bool heap_before(std::uint32_t a, std::uint32_t b) const {
    const double ca = starts_[a].best, cb = starts_[b].best;
    return ca < cb || (ca == cb && a < b);
  }
  void heap_place(std::size_t slot, std::uint32_t start) {
    heap_[slot] = start;
    starts_[start].heap_slot = static_cast<std::uint32_t>(slot);
  }
  void heap_sift_up(std::size_t slot);
  void heap_sift_down(std::size_t slot);
  std::uint32_t heap_pop();

  const Roadmap* roadmap_ = nullptr;
  const OffMeshLinks* links_ = nullptr;
  SearchWorkspace workspace_;
  SlicedSearch search_;
  BlockArray<Start, 128> starts_;
  std::vector<std::int32_t> waiting_;  // per vertex: first offer waiting for it to close, or -1
  BlockArray<Offer, 4096> offers_;
  std::vector<std::uint32_t> heap_;  // the offer heap (heap_before), of start indices
  std::vector<std::uint32_t> settled_;
  std::size_t settled_taken_ = 0;  // settled_ before it have been handed out
  std::size_t open_offers_ = 0;    // offers waiting on a vertex
  std::uint32_t unsettled_ = 0;
  double frontier_ = 0.0;  // cost of the last vertex closed
  bool failed_ = false;    // the goal itself failed (blocked, invalid)
};

}  // namespace navcore::detail
