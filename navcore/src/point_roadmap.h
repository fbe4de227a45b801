// point_roadmap.h (internal): roadmaps whose nodes are free points instead of
// convex corners of the free space: the maximum-clearance roadmap along the
// medial axis (clearance_roadmap.cpp) and the Gabriel / RNG graphs over
// designer-placed waypoints (waypoint_roadmap.cpp).
//
// Their edges are exact valid path pieces (FreeSpace::segment_valid), and
// their nodes are free points, so every path through them passes the
// contract's checks (Roadmap::path_valid): no bend ever lies on the boundary.
// A query point joins the nodes it sees (exact segment tests, nearest first),
// and the search over them is plain A* (the Euclidean heuristic stays
// consistent: every edge costs its Euclidean length).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "free_space.h"
#include "navcore/status.h"
#include "navcore/types.h"
#include "navcore/world.h"
#include "roadmap_impl.h"

namespace navcore::detail {

/// Distance from p to the segment ab (world units, doubles).
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);
/// Distance between the closed segments ab and cd (0 when they meet).
double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Distances to a fixed set of segments through a uniform grid: each segment
/// is registered in every cell it passes through and their neighbours, so a
/// search in rings of cells around a point can stop once the ring is farther
/// than the best distance found. Read-only after build (thread-safe queries).
class SegmentDistance {
 public:
  void build(std::vector<std::pair<Vec2, Vec2>> segments, double cell);
  /// Distance from p to the nearest segment; +infinity without segments.
  double point_distance(Vec2 p) const;
  /// Distance from the segment ab to the nearest segment, when it is below
  /// `bound`; otherwise some value >= bound (the search stops there).
  /// `skip_touching`: ignore the segments with an end equal to a or b (for ab
  /// one of the set: the distance to the non-adjacent rest).
  double segment_distance(Vec2 a, Vec2 b, double bound, bool skip_touching = false) const;
  std::size_t memory_bytes() const;

 private:
  int col(double x) const;
  int row(double y) const;

  std::vector<std::pair<Vec2, Vec2>> segments_;
  Vec2 origin_;
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> items_;
};

/// The nodes of a point roadmap in a uniform grid, for nearest-first joins,
/// and how a query point joins them.
struct PointNodeIndex {
  /// At most this many nodes are joined to a query point (the nearest it sees).
  std::uint32_t max_links = 8;
  /// At most this many candidates are tested, nearest first.
  std::uint32_t max_tests = 512;
  /// True: a start that sees its goal takes the straight segment (waypoint
  /// graphs). False (clearance): only when the segment keeps the clearance of
  /// its ends (direct_keeps_clearance), or as the fallback when an end joins
  /// no node; otherwise the path goes through the roadmap.
  bool direct_first = true;
  /// Clearance roadmaps: distances to the free space's boundary.
  std::shared_ptr<const SegmentDistance> walls;

  void build(std::span<const Vec2> points);
  std::size_t memory_bytes() const {
    return offsets.capacity() * 4 + items.capacity() * 4 + (walls ? walls->memory_bytes() : 0);
  }

  Vec2 origin;
  double cell = 1.0;
  int nx = 0, ny = 0;
  std::vector<std::uint32_t> offsets;  // per cell, CSR into items
  std::vector<std::uint32_t> items;    // node indices
};

/// True when the segment st stays at least as far from the boundary as the
/// nearer of s and t (so no path from s to t has more clearance, and the
/// straight one is also the shortest). False without `walls`.
bool direct_keeps_clearance(const PointNodeIndex& index, IPoint s, IPoint t);

/// Scratch of one join (candidates with their squared distance).
using JoinScratch = std::vector<std::pair<double, std::uint32_t>>;

/// The nodes q joins: up to max_links nodes, nearest first, each with an
/// exactly valid segment from q (q must not be blocked), with their distance.
void join_point_nodes(const Roadmap::Impl& rm, IPoint q, JoinScratch& scratch,
                      std::vector<std::pair<std::uint32_t, double>>& out);

/// Fills the roadmap's compressed adjacency and node index from node_world /
/// node_point and an undirected edge list (u != v, any order, duplicates
/// allowed), and the node, edge and memory stats.
void finish_point_roadmap(Roadmap::Impl& impl, std::vector<std::pair<std::uint32_t, std::uint32_t>> edges,
                          std::shared_ptr<PointNodeIndex> index);

/// The maximum-clearance roadmap (GraphKind::clearance) of a free space:
/// the medial axis of `axis_space` (the free space of radius 0, or `space`
/// itself when the radius is 0) where it is valid in `space` (the free space
/// of the agent radius) and clearer than its boundary: the axis of the
/// inflated region is the original's where the clearance exceeds the radius,
/// and sampling the original boundary avoids the inflated corners' chords.
/// `spacing` as WorldDef::clearance_spacing (0 = automatic).
Status build_clearance_roadmap(std::shared_ptr<const FreeSpace> space,
                               std::shared_ptr<const FreeSpace> axis_space, const RoadmapOptions& options,
                               std::uint64_t world_version, double spacing,
                               std::unique_ptr<Roadmap::Impl>* out);

/// The Gabriel or RNG waypoint roadmap (GraphKind::gabriel / rng): node i is
/// waypoints[i]; an edge of the proximity graph of all waypoints is kept when
/// it is a valid path piece (so blocked waypoints have no edges).
Status build_waypoint_roadmap(std::shared_ptr<const FreeSpace> space, const RoadmapOptions& options,
                              std::uint64_t world_version, std::span<const Vec2> waypoints,
                              std::unique_ptr<Roadmap::Impl>* out);

}  // namespace navcore::detail
