// search.h (internal): the search workspace and the A* / Dijkstra engine.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cone_roadmap.h"
#include "expansion.h"
#include "free_space.h"
#include "landmarks.h"
#include "navcore/world.h"
#include "offmesh.h"
#include "roadmap_impl.h"
#include "visibility.h"

namespace navcore {

/// The open list's buckets (SearchWorkspace::Impl::heap; SlicedSearch::seed_source).
inline constexpr std::size_t kOpenListBuckets = 1025;

struct SearchWorkspace::Impl {
  struct HeapItem {
    double f;
    double g;
    std::uint32_t node;
  };
  detail::SweepScratch sweep;
  detail::VisibilityMesh::Scratch expansion;
  std::vector<std::uint32_t> visible;
  // Per search vertex (roadmap nodes, then the virtual start and goal, then
  // link ends), valid when its stamp equals the current query's: no clearing
  // between queries. One record per vertex, so that relaxing an edge touches
  // one cache line of the workspace, not five.
  struct VertexState {
    double g;                 // best known cost, valid when seen == stamp
    double h;                 // the A* heuristic, computed once per query, valid when seen == stamp
    std::uint32_t seen;       // stamp of the query that reached the vertex
    std::uint32_t closed;     // stamp of the query that expanded it
    std::uint32_t parent;     // predecessor on the best known path
    std::int8_t arrive_side;  // side of the node's hull on the line it was reached along
  };
  std::vector<VertexState> state;
  std::vector<double> goal_length;  // length of the edge node -> goal, when goal_stamp matches
  std::vector<std::uint32_t> goal_stamp;
  std::vector<std::pair<std::uint32_t, double>> start_edges;
  std::vector<std::pair<std::uint32_t, double>> goal_edges;       // point-node roadmaps' goal joins
  std::vector<std::pair<double, std::uint32_t>> join_candidates;  // scratch of join_point_nodes
  detail::VisibilityMesh::FunnelScratch funnel;                   // smoothing
  // The open list: `heap`, a binary heap (SlicedSearch::HeapGreater), holds
  // every queued key of bucket `bucket_now` or below; keys of later buckets
  // wait unsorted (bucket k: keys from bucket_base + k / bucket_scale on, the
  // last one everything beyond). A* takes keys out in increasing
  // order, so a bucket is heaped only when the search reaches it, and most
  // far keys are never sorted at all. The order out is exactly one heap's.
  // (A bucket is a list through `waiting`: its newest entry is
  // waiting[bucket_head[k]], the next older one waiting_next[] of that. One
  // flat array, so that a warm workspace queues without allocating.)
  std::vector<HeapItem> heap;
  std::vector<HeapItem> waiting;
  std::vector<std::uint32_t> waiting_next;
  std::vector<std::uint32_t> bucket_head;
  std::size_t bucket_now = 0, bucket_items = 0, buckets_touched = 0;
  double bucket_base = 0.0, bucket_scale = 0.0;
  std::uint32_t stamp = 0;
  // Off-mesh links, per query: the ends the start sees directly, and the
  // shortcut links' entries with a lower bound of the cost from there to the
  // goal (the A* heuristic, offmesh.h).
  std::vector<detail::JoinEdge> start_ends;
  std::vector<detail::JoinEdge> joined;  // scratch of join_point
  struct Shortcut {
    Vec2 entry, exit;
    double cost;
    double to_goal;  // lower bound of the cost from `entry` to the goal
    bool final;
  };
  std::vector<Shortcut> shortcuts;

  /// Makes room for a roadmap of n nodes and starts a new query stamp.
  void prepare(std::size_t n);
  /// Grows the per-vertex arrays to `total` vertices, keeping what they hold.
  void grow_state(std::size_t total);
};

namespace detail {

/// Joins a free point to the roadmap the way a query start is joined: the
/// nodes it sees, left in a free direction, the line tangent at the node.
/// Appends (node, length, side of the node's hull) to `out`.
void join_point(const Roadmap::Impl& rm, SearchWorkspace::Impl& ws, IPoint q, const PointContext& cq,
                std::vector<JoinEdge>& out);

/// The length of the chain from a to b round the convex polygon `hull`
/// (counter-clockwise, strictly convex, at least three corners), clockwise
/// (the polygon on the right of the way) or counter-clockwise: the chain of
/// hull(polygon + a + b) on that side, the shortest way from a to b with the
/// polygon on that side. Linear in the corners (a and b are inserted into
/// the polygon), no sort. False when a or b is no corner of hull(polygon +
/// a + b) (inside the polygon or on its boundary between corners, or inside
/// the hull of the polygon and the other point). `poly` and `scratch` are
/// working room (left holding anything).
bool chain_round_hull(std::span<const IPoint> hull, IPoint a, IPoint b, bool clockwise, double* length,
                      std::vector<IPoint>& poly, std::vector<IPoint>& scratch);

/// A blocked point moved to the nearest point of the blocked region's
/// boundary (PathQuery::snap_to_free).
IPoint snap_point_to_free(const FreeSpace& fs, IPoint p);

/// Told about every vertex a search closes, with its final cost (shared-goal trees).
class ClosedListener {
 public:
  virtual void closed(std::uint32_t vertex, double g) = 0;

 protected:
  ~ClosedListener() = default;
};

/// A path search that can stop and resume: begin() does the checks and joins
/// start and goal (one unit of work, bounded by the visible regions), then
/// each step() expands at most the given number of nodes. The search state
/// lives in the workspace, which must not serve another search until this
/// one has finished. Stepping with any budget sequence gives exactly the
/// result of one unbounded step: the expansion order is the same total order.
class SlicedSearch {
 public:
  void begin(const Roadmap& roadmap, SearchWorkspace::Impl& workspace, const PathQuery& query,
             const OffMeshLinks* links = nullptr);
  /// A shared-goal tree: Dijkstra from `source` with no goal, over the graph
  /// with every one-way link reversed (the costs *to* the source), telling
  /// `listener` every vertex it closes. It finishes (status unreachable) when
  /// every vertex connected to the source is closed; begin's checks apply to
  /// the source as to a goal (goal_blocked, snapping).
  void begin_tree(const Roadmap& roadmap, SearchWorkspace::Impl& workspace, Vec2 source, bool snap_to_free,
                  const OffMeshLinks* links, ClosedListener* listener);
  /// Expands at most `max_expansions` nodes; returns how many it expanded.
  /// With `pause_before_smoothing`, a search that reaches its goal with a
  /// path to smooth stops there: smoothing_next() turns true and the next
  /// step() does the smoothing (and expands nothing). The smoothing is the
  /// largest indivisible unit of a query, so a caller on a time budget can
  /// leave it for a later tick (QueryService). The result is the same.
  std::uint64_t step(std::uint64_t max_expansions, bool pause_before_smoothing = false);
  bool finished() const { return finished_; }
  /// The goal is reached and the next step() smooths the path.
  bool smoothing_next() const { return smoothing_next_; }
  /// Smooths a path read off this search's graph as PathQuery::smooth
  /// smooths a search's own (used for the paths of a shared-goal tree):
  /// vertex[k] is the search vertex of result.path[k] for k >= 1, and point
  /// 0 is `first` with context `first_at` (a tree's start is no vertex).
  /// Replaces result.path, links and length.
  void smooth_vertex_path(PathResult& result, const std::vector<std::uint32_t>& vertex, detail::IPoint first,
                          const PointContext& first_at);
  std::uint64_t expanded() const { return expanded_; }
  const PathResult& result() const { return result_; }
  PathResult take_result() { return std::move(result_); }

  // The search graph, for reading paths off a tree: vertices are roadmap
  // nodes 0..n-1, the start (or tree source) n, the goal n + 1, then each
  // off-mesh link end e (offmesh.h) twice: reached by walking (n + 2 + e)
  // and reached by its link (n + 2 + E + e, E ends). An end on the blocked
  // region's boundary may not be walked through (the bend there could pinch),
  // so reached by walking it may only take its link; an end in the open may
  // bend any way.
  std::uint32_t source_vertex() const { return S_; }
  bool is_closed(std::uint32_t v) const { return ws_->state[v].closed == stamp_; }
  double cost(std::uint32_t v) const { return ws_->state[v].g; }
  std::uint32_t parent(std::uint32_t v) const { return ws_->state[v].parent; }
  /// Reached from its parent by taking an off-mesh link (v is a link end).
  bool arrived_by_link(std::uint32_t v) const { return v >= G_ + 1 + end_total(); }
  std::uint32_t end_total() const { return links_ ? static_cast<std::uint32_t>(links_->end_count()) : 0; }
  std::uint32_t walk_vertex(std::uint32_t end) const { return G_ + 1 + end; }
  std::uint32_t link_vertex(std::uint32_t end) const { return G_ + 1 + end_total() + end; }
  std::uint32_t end_of(std::uint32_t v) const { return (v - G_ - 1) % end_total(); }
  /// The end lies in the open free space (not on the blocked region's boundary).
  bool end_in_open(std::uint32_t end) const {
    return links_->links[end / 2].context[end % 2].kind == PointContext::Kind::free;
  }
  detail::IPoint vertex_point(std::uint32_t v) const;
  Vec2 vertex_world(std::uint32_t v) const;
  const OffMeshLinks* links() const { return links_; }
  /// The off-mesh link of an end vertex.
  OffMeshLinkId link_of(std::uint32_t v) const { return links_->links[end_of(v) / 2].id; }

 private:
  void start_common(const Roadmap& roadmap, SearchWorkspace::Impl& workspace, const OffMeshLinks* links);
  bool has_shortcut_links() const;
  /// Joins the link ends to the query's start and goal; returns how many ends see the goal.
  std::size_t begin_links(const PointContext& cs, const PointContext& ct);
  void relax_start_extras();
  void expand_link_end(std::uint32_t u);
  void relax_node_ends(std::uint32_t u);
  void finish_partial(StatusCode cause);
  void note_closed(std::uint32_t u);
  void read_path(std::uint32_t last);
  // Min-heap on f, ties to the larger g (deeper first), then the smaller node
  // index: a total order, so results do not depend on the heap's internals.
  // A function object, so that the heap algorithms inline it.
  struct HeapGreater {
    bool operator()(const SearchWorkspace::Impl::HeapItem& a,
                    const SearchWorkspace::Impl::HeapItem& b) const {
      if (a.f != b.f) return a.f > b.f;
      if (a.g != b.g) return a.g < b.g;
      return a.node > b.node;
    }
  };
  double heuristic(std::uint32_t v) const;
  void relax(std::uint32_t from, std::uint32_t to, double len, std::int8_t side);
  /// Marks the source vertex reached at cost 0 and queues it.
  void seed_source();
  /// The open list (SearchWorkspace::Impl::heap and buckets).
  void queue_push(const SearchWorkspace::Impl::HeapItem& item);
  bool queue_empty() const { return ws_->heap.empty() && ws_->bucket_items == 0; }
  SearchWorkspace::Impl::HeapItem queue_pop();  // not empty
  void finish(StatusCode code, const char* message);
  void finish_found(bool pause_before_smoothing);
  void smooth_path();
  /// The context of a path's end at vertex v: the start's or goal's (a
  /// tree's source is its start), or an off-mesh link end's.
  PointContext vertex_context(std::uint32_t v) const;
  void smooth_stretch(std::vector<detail::IPoint>& pts, const PointContext& first_at,
                      const PointContext& last_at);

  const Roadmap::Impl* rm_ = nullptr;
  const FreeSpace* fs_ = nullptr;
  SearchWorkspace::Impl* ws_ = nullptr;
  IPoint s_, t_;
  // s_'s and t_'s contexts, as begin() classified them (smoothing reuses them).
  PointContext cs_, ct_;
  std::uint32_t S_ = 0, G_ = 0, stamp_ = 0;
  bool astar_ = true;
  bool smooth_ = false;
  bool finished_ = true;
  bool smoothing_next_ = false;  // found; reading the path off and smoothing it left for the next step()
  const OffMeshLinks* links_ = nullptr;
  bool reverse_links_ = false;  // a tree: links are taken backwards
  bool direct_ = false;         // the start sees the goal (kept only when a shortcut link may beat it)
  bool allow_partial_ = false;
  std::uint64_t max_expansions_ = 0;
  std::uint32_t closest_ = 0;  // partial results: the closed vertex nearest the goal
  double closest_distance_ = 0.0;
  ClosedListener* listener_ = nullptr;
  // Landmark bounds (landmarks.h), when the roadmap has them and the search is
  // an A* without off-mesh links: the landmarks whose distance to the goal is
  // finite, and that distance times (1 - 1e-12) (heuristic() says why).
  const LandmarkTable* alt_ = nullptr;
  unsigned alt_used_ = 0;
  unsigned alt_index_[kMaxLandmarks] = {};
  double alt_goal_[kMaxLandmarks] = {};
  std::uint64_t expanded_ = 0;
  PathResult result_;
};

}  // namespace detail
}  // namespace navcore
