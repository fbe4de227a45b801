// navcore/world.h: the navigation world, its roadmaps and path queries.
//
// A NavWorld owns obstacles (polygons, circles, an optional grid layer and an
// optional outer boundary) and builds, per agent radius and graph kind, an
// immutable Roadmap on first use. Queries run against a Roadmap with a
// caller-owned SearchWorkspace, so any number of threads may query one
// roadmap at once (one workspace per thread). Mutating the world is not
// thread-safe against anything: do it between queries.
//
// Obstacle edits (add, remove, move, apply_changes batches) do not rebuild a
// visibility roadmap: the next roadmap() call carries the previous one over,
// touching only the rows whose edges the change can affect, and the result
// is exactly the roadmap a rebuild gives (Roadmap::Stats::incremental tells
// which happened). The previous Roadmap object is never modified, so queries
// holding it stay consistent; a new world version makes the query service
// restart its searches. Boundary and grid changes, and Θ / Yao roadmaps, are
// rebuilt. With a grid layer at radius 0 the union of the grid and the
// obstacles is local too (only the obstacle groups that changed are unioned
// again); otherwise the free space is rebuilt and the graph carried over.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "navcore/grid.h"
#include "navcore/scene.h"
#include "navcore/status.h"
#include "navcore/types.h"

namespace navcore {

/// The library's fixed-point scale: every coordinate is snapped to a multiple
/// of 1 / kFixedPointScale before any predicate runs. 2^31 keeps |1e9| * scale
/// below 2^61, so differences fit in int64 and cross products in int128 (exact).
inline constexpr double kFixedPointScale = 2147483648.0;

/// Which roadmap to build over the free space.
enum class GraphKind : std::uint8_t {
  visibility,  ///< exact visibility graph: shortest paths
  theta,       ///< constrained Θ_m graph (spanner)
  yao,         ///< constrained Yao_m graph (spanner)
  /// Maximum-clearance roadmap: the medial axis of the free space (Voronoi
  /// diagram of densely sampled boundary features, polygonal approximation).
  /// Paths keep away from walls; they are not shortest. See docs/delaunay.md.
  clearance,
  /// Gabriel graph over the world's waypoints (NavWorld::set_waypoints), its
  /// edges kept where they are valid path pieces.
  gabriel,
  /// Relative neighbourhood graph over the world's waypoints, likewise.
  rng,
};

struct GraphSpec {
  GraphKind kind = GraphKind::visibility;
  int cones = 0;  ///< m for theta / yao [Limit: >= 2], 0 for the other kinds
  friend bool operator==(const GraphSpec&, const GraphSpec&) = default;
};

/// True for the kinds that take a cone count (theta, yao).
inline bool uses_cones(GraphKind kind) { return kind == GraphKind::theta || kind == GraphKind::yao; }

/// Parses "visibility", "theta:M", "yao:M", "clearance", "gabriel" or "rng".
/// The message names the bad text.
Status parse_graph_spec(std::string_view text, GraphSpec* out);
std::string to_string(const GraphSpec& spec);

/// How a visibility roadmap is built; all three give the same edges
/// (randomized property tests hold them equal).
///  - `sweep`: the angular (rotational) sweep of the seed lecture from every
///    node, O(n^2 log n).
///  - `expansion` (the default): triangular expansion over a constrained
///    triangulation of the free space from every node, in the cost of each
///    node's visible region: on game maps two to three orders of magnitude
///    faster than the sweep (Aurora, 17k corners: about 1.3 s against many
///    minutes). Falls back to the sweep where the triangulation is
///    unavailable (fixed-point coordinates beyond 2^53, i.e. |world| > 4e6).
///  - `naive`: every pair against every edge, O(n^3): the tests' reference.
enum class BuildMethod : std::uint8_t { sweep, naive, expansion };

struct RoadmapOptions {
  GraphSpec graph{};
  double radius = 0.0;  ///< agent radius [Units: world] [Limit: 0 <= r <= 1e9]
  BuildMethod method = BuildMethod::expansion;
};

/// Settings of a world. Every field has a working default.
struct WorldDef {
  /// A circle obstacle becomes a circumscribed regular polygon whose edges lie
  /// at most this far outside the circle. [Units: world] [Limit: > 0]
  double circle_tolerance = 1e-3;
  /// Inflation by an agent radius approximates the round joins by chords; the
  /// inflated boundary lies outside the exact Minkowski sum by at most about
  /// this much, and never inside it (conservative). [Units: world] [Limit: > 0]
  double arc_tolerance = 1e-3;
  /// Threads used to build a roadmap; 0 = std::thread::hardware_concurrency().
  unsigned build_threads = 0;
  /// Clearance roadmaps: spacing of the samples placed along the free space's
  /// boundary edges; 0 chooses it from the boundary (docs/delaunay.md). A
  /// finer spacing follows the medial axis more closely through narrow gaps.
  /// [Units: world] [Limit: >= 0]
  double clearance_spacing = 0.0;
  /// Landmarks per corner roadmap (visibility, theta, yao) for A*'s
  /// heuristic: each is a node with its roadmap distance to every node (one
  /// Dijkstra at build, 8 bytes per node), giving lower bounds that cut the
  /// nodes A* expands where the straight line misleads. 0 = the Euclidean
  /// heuristic alone. Paths are the same either way. [Limit: 0..16; more is 16]
  unsigned landmarks = 8;
};

/// Opaque, generational obstacle handle. Zero is null. Stable while the
/// obstacle lives; a removed obstacle's handle stays invalid for ever.
struct ObstacleId {
  std::uint64_t value = 0;
  std::uint32_t index() const { return static_cast<std::uint32_t>(value & 0xffffffffu) - 1u; }
  std::uint32_t generation() const { return static_cast<std::uint32_t>(value >> 32); }
  bool is_null() const { return value == 0; }
  friend bool operator==(const ObstacleId&, const ObstacleId&) = default;
};

/// Opaque, generational off-mesh link handle (like ObstacleId). Zero is null.
struct OffMeshLinkId {
  std::uint64_t value = 0;
  std::uint32_t index() const { return static_cast<std::uint32_t>(value & 0xffffffffu) - 1u; }
  std::uint32_t generation() const { return static_cast<std::uint32_t>(value >> 32); }
  bool is_null() const { return value == 0; }
  friend bool operator==(const OffMeshLinkId&, const OffMeshLinkId&) = default;
};

class Roadmap;
class SearchWorkspace;
/// A world's off-mesh links joined to one roadmap (opaque; NavWorld::offmesh_links).
class OffMeshLinks;

/// One edit of a batch (NavWorld::apply_changes).
struct ObstacleChange {
  enum class Kind : std::uint8_t { add, remove, move };
  Kind kind = Kind::add;
  ObstacleId id;      ///< remove, move: the obstacle
  ObstacleDef shape;  ///< add, move: the (new) shape (move keeps the id string when empty)

  static ObstacleChange add(ObstacleDef shape) { return {Kind::add, {}, std::move(shape)}; }
  static ObstacleChange remove(ObstacleId id) { return {Kind::remove, id, {}}; }
  static ObstacleChange move(ObstacleId id, ObstacleDef shape) { return {Kind::move, id, std::move(shape)}; }
};

enum class SearchAlgorithm : std::uint8_t { astar, dijkstra };

/// One path request.
struct PathQuery {
  Vec2 start;
  Vec2 goal;
  SearchAlgorithm algorithm = SearchAlgorithm::astar;
  /// Move a blocked start or goal to the nearest free point (on the blocked
  /// region's boundary) instead of failing with start_blocked / goal_blocked.
  bool snap_to_free = false;
  /// Shortcut bends of the found path where the straight piece is valid
  /// (greedy, farthest first; every bend kept valid). Shortest paths on the
  /// visibility graph are already taut, so this serves the spanners (theta,
  /// yao). Off by default; the length before smoothing is reported. A path
  /// that takes off-mesh links is smoothed between them: every link piece
  /// stays, and its cost stays in the length.
  bool smooth = false;
  /// When the goal cannot be reached, or the search hits `max_expansions`,
  /// answer `partial` with the path to the reached point closest to the goal
  /// (Euclidean distance; a valid path by Roadmap::path_valid) instead of
  /// failing. Blocked starts and goals still fail.
  bool allow_partial = false;
  /// The search's own expansion limit: past it the search stops with
  /// out_of_budget (or a partial path when allowed).
  std::uint64_t max_expansions = std::numeric_limits<std::uint64_t>::max();
};

/// A piece of a path that takes an off-mesh link instead of walking.
struct PathLinkPiece {
  std::uint32_t piece = 0;  ///< path[piece] -> path[piece + 1] is the link's traversal
  OffMeshLinkId link;
};

/// The answer to a path request.
struct PathResult {
  /// ok ("found"), unreachable, start_blocked, goal_blocked, invalid_input.
  StatusCode status = StatusCode::invalid_input;
  std::string message;             ///< why, when status is not ok
  double length = 0.0;             ///< Euclidean length of `path` [Units: world]
  double unsmoothed_length = 0.0;  ///< the roadmap path's length before smoothing (== length unless smoothed)
  std::vector<Vec2> path;          ///< start, bends..., goal (start == goal: one point)
  std::uint64_t expanded = 0;      ///< search node expansions
  Vec2 start_used;                 ///< the start after snapping (== start otherwise)
  Vec2 goal_used;                  ///< the goal after snapping
  std::uint64_t roadmap_version = 0;  ///< the world version the roadmap was built from
  /// For a `partial` result: why the goal was not reached (unreachable or out_of_budget).
  StatusCode partial_cause = StatusCode::ok;
  /// The pieces of `path` that take off-mesh links (their cost is counted in
  /// `length` instead of their Euclidean length); every other piece is walked.
  std::vector<PathLinkPiece> links;
};

/// An immutable roadmap over the free space of one agent radius.
class Roadmap {
 public:
  struct Stats {
    std::size_t ring_vertices = 0;  ///< vertices of the blocked region's boundary
    std::size_t ring_edges = 0;     ///< edges of the blocked region's boundary
    std::size_t nodes = 0;          ///< roadmap vertices (convex corners)
    std::size_t edges = 0;          ///< undirected roadmap edges
    double free_space_ms = 0.0;     ///< union / inflation / indexing time
    double graph_ms = 0.0;          ///< roadmap edge construction time
    std::size_t memory_bytes = 0;   ///< geometry + index + graph
    /// Made by updating the previous roadmap for the obstacles that changed
    /// (NavWorld does so when only obstacles changed), not by a full build.
    bool incremental = false;
    /// Clearance roadmaps: boundary samples whose Voronoi diagram gave the
    /// medial axis (0 for the other kinds).
    std::size_t boundary_samples = 0;
    /// Clearance roadmaps: the smallest distance from a roadmap edge to the
    /// free space's boundary, i.e. beyond the agent radius (0 for the others).
    double min_clearance = 0.0;
    /// Landmarks kept for A* (WorldDef::landmarks) and the time their
    /// distance tables took (included in graph_ms).
    std::size_t landmarks = 0;
    double landmarks_ms = 0.0;
  };

  ~Roadmap();
  Roadmap(const Roadmap&) = delete;
  Roadmap& operator=(const Roadmap&) = delete;

  const RoadmapOptions& options() const;
  const Stats& stats() const;
  std::uint64_t world_version() const;

  std::size_t node_count() const;
  Vec2 node_position(std::uint32_t node) const;
  /// Neighbours of a node, and the matching edge lengths.
  std::span<const std::uint32_t> neighbors(std::uint32_t node) const;
  std::span<const double> neighbor_lengths(std::uint32_t node) const;
  /// Every undirected edge once, (i, j) with i < j, sorted.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edge_list() const;

  /// True when the point lies in the interior of the blocked region (or outside the boundary).
  bool is_blocked(Vec2 p) const;
  /// True when the segment is a valid path piece by CONTRACT.md §3 (exact).
  bool segment_valid(Vec2 a, Vec2 b) const;
  /// True when the whole polyline is valid (every piece, and every bend).
  bool path_valid(std::span<const Vec2> path) const;
  /// The blocked region's boundary rings (blocked on the left), for drawing and checks.
  std::vector<Ring> boundary_rings() const;

  /// Internal representation; defined in the library's sources.
  struct Impl;
  const Impl& impl() const { return *impl_; }
  explicit Roadmap(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

/// Per-thread search memory. Reused across queries: once warmed up on a
/// roadmap, a query does not allocate per node expansion.
class SearchWorkspace {
 public:
  SearchWorkspace();
  ~SearchWorkspace();
  SearchWorkspace(SearchWorkspace&&) noexcept;
  SearchWorkspace& operator=(SearchWorkspace&&) noexcept;
  /// Sizes the workspace for queries on `roadmap` (with `links`, its
  /// off-mesh links, if any) and writes the memory once, so that the first
  /// query does not pay for it: per node about 180 bytes (the search state,
  /// an open list with room for every node once, the join's scratch). Call
  /// it at level load; a query still grows what it needs beyond that.
  /// Arrays only grow and keep what they hold, so it may be called between
  /// the slices of a search in progress.
  void reserve(const Roadmap& roadmap, const OffMeshLinks* links = nullptr);
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Shortest (visibility) or spanner (theta/yao) path on a roadmap. Read-only on
/// the roadmap: safe from many threads with one workspace each.
PathResult find_path(const Roadmap& roadmap, SearchWorkspace& workspace, const PathQuery& query);
/// The same with off-mesh links joined to this roadmap (NavWorld::offmesh_links;
/// null: none). `length` then counts each link taken at its cost.
PathResult find_path(const Roadmap& roadmap, const OffMeshLinks* links, SearchWorkspace& workspace,
                     const PathQuery& query);

/// The navigation world.
class NavWorld {
 public:
  explicit NavWorld(WorldDef def = {});
  ~NavWorld();
  NavWorld(NavWorld&&) noexcept;
  NavWorld& operator=(NavWorld&&) noexcept;

  const WorldDef& def() const;

  /// Replaces the world's contents with a scene's boundary and obstacles (validated first;
  /// on error the world is unchanged). Obstacle handles are returned in scene order.
  Status load_scene(const Scene& scene, std::vector<ObstacleId>* ids = nullptr);

  /// The walkable region's outline (validated); without one the plane is unbounded.
  Status set_boundary(const Ring& boundary);
  void clear_boundary();
  const std::optional<Ring>& boundary() const;

  /// A static layer of blocked cells (e.g. a Moving AI map). Without an explicit
  /// boundary, the grid's rectangle bounds the walkable region.
  Status set_grid(GridMap grid);
  void clear_grid();

  /// Adds a validated obstacle. On error nothing is added and `out` is untouched.
  Status add_obstacle(ObstacleDef obstacle, ObstacleId* out = nullptr);
  Status remove_obstacle(ObstacleId id);
  /// Replaces an obstacle's shape (its id string is kept when the new one is empty).
  Status move_obstacle(ObstacleId id, ObstacleDef new_shape);
  /// Several edits as ONE change of the world: one version step, so queries
  /// restart once and the next roadmap follows them in one incremental
  /// update. Validated first, all or nothing: on error nothing changes and
  /// the message names the change ("change 2: ..."). An obstacle removed in
  /// the batch cannot be named again by a later change of it. Handles of the
  /// added obstacles go to `added`, in batch order.
  Status apply_changes(std::span<const ObstacleChange> changes, std::vector<ObstacleId>* added = nullptr);
  bool is_valid(ObstacleId id) const;
  const ObstacleDef* obstacle(ObstacleId id) const;
  /// The live obstacle with this id string (first added), or a null handle.
  ObstacleId find_obstacle(std::string_view id) const;
  std::size_t obstacle_count() const;
  /// Live obstacle handles in the order they were added.
  std::vector<ObstacleId> obstacle_ids() const;

  /// Counts changes to the world's geometry (boundary, grid, obstacles).
  std::uint64_t version() const;

  /// The roadmap for these options, built now if it is missing or out of date.
  Status roadmap(const RoadmapOptions& options, std::shared_ptr<const Roadmap>* out);

  /// Designer-placed waypoints, the nodes of the gabriel and rng roadmaps
  /// (node i is waypoint i). Validated: finite coordinates within 1e9, no two
  /// equal (the message names the indices); on error nothing changes.
  /// Changing them counts as a world change (version()).
  Status set_waypoints(std::vector<Vec2> waypoints);
  const std::vector<Vec2>& waypoints() const;

  /// Convenience: roadmap(options) then find_path with the world's own
  /// workspace and its off-mesh links.
  PathResult find_path(const PathQuery& query, const RoadmapOptions& options = {});

  /// Off-mesh links: kept outside the immutable roadmaps, in a small table
  /// whose ends are joined to each roadmap on first use (a visibility query
  /// per end, no roadmap rebuild). Adding or removing a link re-joins the
  /// table; enabling or disabling one is a flag flip. None of them changes
  /// version(); each changes links_version().
  Status add_offmesh_link(OffMeshLinkDef link, OffMeshLinkId* out = nullptr);
  Status remove_offmesh_link(OffMeshLinkId id);
  Status set_offmesh_link_enabled(OffMeshLinkId id, bool enabled);
  bool is_valid(OffMeshLinkId id) const;
  const OffMeshLinkDef* offmesh_link(OffMeshLinkId id) const;
  /// The live link with this id string (first added), or a null handle.
  OffMeshLinkId find_offmesh_link(std::string_view id) const;
  std::size_t offmesh_link_count() const;
  /// Counts changes to the off-mesh links (add, remove, enable, disable).
  std::uint64_t links_version() const;
  /// The world's links joined to this roadmap (one of this world's), or
  /// null when the world has no links. Cached per roadmap.
  Status offmesh_links(const std::shared_ptr<const Roadmap>& roadmap,
                       std::shared_ptr<const OffMeshLinks>* out);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace navcore
