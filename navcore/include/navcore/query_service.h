// navcore/query_service.h: path requests for many agents, sliced across
// frames by a per-tick budget.
//
// request() queues a search and returns a handle; tick(budget) advances the
// searches by at most the budget (node expansions and/or microseconds of an
// injectable clock); a handle is polled with status() / result() or reports
// through a callback. Searches are resumable A* or Dijkstra (SlicedSearch):
// slicing never changes a result. Memory is bounded: at most
// `max_active` searches hold a workspace at once; the others wait.
//
// Fairness: weighted round-robin with ageing. Each tick the active searches
// are served in order of effective priority (priority + ticks waited /
// ageing_ticks, then age), each given an equal share of what is left of the
// budget, until the budget or the work runs out; waiting requests are
// admitted in the same order. A request's effective priority grows with
// every tick it waits, so no request starves behind a stream of
// higher-priority ones. The order is a total order on integers and request
// sequence numbers: the same requests and budgets give the same results in
// the same ticks.
//
// Shared goals: requests with `shared_goal` set that head for the same goal
// (same point, graph, radius and snapping) attach to one Dijkstra tree grown
// from that goal (a crowd to a rally point). The tree is one unit of
// scheduling (its rank is its best request's), budgeted like any search; it
// grows only while an attached start is undecided and is kept afterwards, so
// later requests to that goal are often answered by their join alone. Each
// path is read off the tree as soon as its start is settled, with the length
// the request's own exact search gives.
//
// World changes: a search (or tree) that started on a roadmap older than the
// world's current version, or before an off-mesh link changed, is restarted
// on the new roadmap when it is next served, so no result is ever computed
// on a superseded roadmap or link table.
//
// Thread safety: none; call from the game thread (or one thread at a time).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "navcore/world.h"

namespace navcore {

/// Opaque, generational request handle; zero is null.
struct RequestId {
  std::uint64_t value = 0;
  bool is_null() const { return value == 0; }
  friend bool operator==(const RequestId&, const RequestId&) = default;
};

struct RequestOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::astar;
  bool snap_to_free = false;
  /// Larger is served first. [Limit: any int]
  int priority = 0;
  /// Roadmap (graph kind, agent radius) the request searches.
  RoadmapOptions roadmap{};
  /// Share one Dijkstra tree with every request to the same goal (same
  /// roadmap options and snapping). Ignored with allow_partial (a partial
  /// path needs the request's own search).
  bool shared_goal = false;
  /// Smooth the path found (PathQuery::smooth), for spanner roadmaps'
  /// zigzags (the visibility graph's paths are already taut). A shared-goal
  /// tree smooths each path as it hands it out.
  bool smooth = false;
  /// Answer `partial` (the path to the reached point closest to the goal)
  /// when the goal is unreachable or `max_expansions` runs out.
  bool allow_partial = false;
  /// The request's own expansion limit over all ticks (PathQuery::max_expansions).
  std::uint64_t max_expansions = std::numeric_limits<std::uint64_t>::max();
  /// Called once from tick() when the request finishes (not when cancelled).
  std::function<void(RequestId, const PathResult&)> on_done;
};

struct QueryServiceDef {
  /// Searches holding a workspace at once (memory: one per roadmap node each). [Limit: >= 1]
  unsigned max_active = 8;
  /// A waiting or running request gains one priority level per this many ticks. [Limit: >= 1]
  unsigned ageing_ticks = 16;
  /// Shared-goal trees kept at once (memory: one workspace each). [Limit: >= 1]
  unsigned max_shared_goals = 4;
  /// Microsecond clock for time budgets; steady_clock when empty (tests inject one).
  std::function<double()> clock;
};

/// What one tick may spend. Either limit may be left unbounded.
struct TickBudget {
  std::uint64_t expansions = std::numeric_limits<std::uint64_t>::max();
  double micros = std::numeric_limits<double>::infinity();
};

/// A pending request as a debug view sees it (see draw_pending in navcore/debug_draw.h).
struct PendingRequestView {
  RequestId id;
  Vec2 start;
  Vec2 goal;
  bool active = false;         ///< holds a workspace (being searched); false while waiting
  std::uint64_t expanded = 0;  ///< node expansions of its current search so far
};

struct TickReport {
  std::uint64_t expansions = 0;  ///< node expansions done in this tick
  double micros = 0.0;           ///< clock time spent in this tick
  std::uint32_t finished = 0;    ///< requests that finished in this tick
  std::uint32_t pending = 0;     ///< requests still pending after it
};

class QueryService {
 public:
  /// The service keeps a reference to the world, which must outlive it.
  explicit QueryService(NavWorld& world, QueryServiceDef def = {});
  ~QueryService();
  QueryService(const QueryService&) = delete;
  QueryService& operator=(const QueryService&) = delete;

  /// Queues a request. Never fails: a bad request finishes in the next tick
  /// with invalid_input (or start_blocked, ...).
  RequestId request(Vec2 start, Vec2 goal, RequestOptions options = {});
  /// in_progress while pending; then the result's status (ok = found, ...)
  /// or cancelled; not_found for a released or unknown handle.
  StatusCode status(RequestId id) const;
  /// The finished result (valid until release), or null while pending.
  const PathResult* result(RequestId id) const;
  /// Forgets a finished or cancelled request (its handle becomes invalid).
  Status release(RequestId id);
  Status cancel(RequestId id);
  Status set_priority(RequestId id, int priority);
  std::size_t pending() const;
  /// Every pending request, in handle-index order. Read-only, for debug views.
  std::vector<PendingRequestView> pending_requests() const;

  /// Gets the service ready for requests with these roadmap options, outside
  /// any tick (at level load, or after a world change that grows the
  /// roadmap): builds the roadmap if the world has none for them yet, and
  /// sizes and writes the memory of every search slot and shared-goal tree
  /// for it (SearchWorkspace::reserve). Without it the first tick that
  /// serves each slot pays for that once: on a 17,000-node map, about
  /// 2 ms per slot on this project's test machine. Safe between ticks with
  /// requests pending (memory only grows; searches in progress go on
  /// unchanged). Fails with the status of the roadmap build.
  Status prepare(const RoadmapOptions& options = {});

  /// Advances the pending searches within the budget. A tick never exceeds
  /// its expansion budget; it stops on the time budget between units of work
  /// (one expansion, or starting a request: joining its start and goal, and
  /// building its roadmap if the world has none for its options yet), so it
  /// overruns it by at most one unit. prepare() keeps the first ticks'
  /// units that small too. The large units (a join of a request's ends or of
  /// a start to a shared-goal tree, smoothing a path) start only when the
  /// service expects them to fit in what is left of the time budget (the
  /// largest such cost it measured lately); otherwise they wait for a later
  /// tick, where they run first if need be.
  TickReport tick(const TickBudget& budget);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace navcore
