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
#pragma once

#include <cstdint>
#include <vector>

#include "search.h"

namespace navcore::detail {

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
  /// A settled start's result, its path read off the tree now (call once,
  /// before the tree is begun again). Settling only marks a start, so that
  /// one expansion that settles many starts stays one cheap unit of work;
  /// reading each path is a unit of its own.
  PathResult take_result(std::uint32_t start);
  std::uint64_t expanded() const { return search_.expanded(); }
  /// Starts attached since the tree was begun (their records are kept until then).
  std::size_t start_count() const { return starts_.size(); }

 private:
  struct Start {
    IPoint p;
    Vec2 world;
    double best = 0.0;      // cheapest offer so far
    std::uint32_t via = 0;  // the vertex that made it
    bool settled = false;
    PathResult result;
  };
  struct Offer {
    std::uint32_t start;
    double length;      // |start v|
    std::int32_t next;  // next offer waiting on the same vertex, or -1
  };
  struct Candidate {
    double cost;
    std::uint32_t start;
  };
  void closed(std::uint32_t vertex, double g) override;
  void offer(std::uint32_t start, std::uint32_t vertex, double length);
  void improve(std::uint32_t start, double cost, std::uint32_t vertex);
  void settle(std::uint32_t start);
  void read_path(Start& st, PathResult& r) const;
  void settle_failed(std::uint32_t start, StatusCode code, const char* message);
  void settle_decided(double frontier);
  void reserve_offers(std::size_t more);

  const Roadmap* roadmap_ = nullptr;
  const OffMeshLinks* links_ = nullptr;
  SearchWorkspace workspace_;
  SlicedSearch search_;
  std::vector<Start> starts_;
  std::vector<std::int32_t> waiting_;  // per vertex: first offer waiting for it to close, or -1
  std::vector<Offer> offers_;
  std::vector<Candidate> candidates_;  // min-heap of offers made (stale ones skipped)
  std::vector<std::uint32_t> settled_;
  std::size_t settled_taken_ = 0;  // settled_ before it have been handed out
  std::size_t open_offers_ = 0;    // offers waiting on a vertex
  std::uint32_t unsettled_ = 0;
  double frontier_ = 0.0;  // cost of the last vertex closed
  bool failed_ = false;    // the goal itself failed (blocked, invalid)
};

}  // namespace navcore::detail
