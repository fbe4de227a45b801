// incremental.h (internal): a visibility roadmap carried over to a changed
// free space without rebuilding it.
//
// Whether an edge (u, w) between two nodes exists depends on three things
// only: the hulls of u and w (tangency), and the boundary edges that touch
// the closed segment uw, together with the locations at their ends (fact 1
// of free_space.h: FreeSpace::segment_interior_clear). So when a free space
// changes, every *changed item* (a boundary edge present in only one of the
// two spaces, a location whose wedges differ) lies in a few closed boxes, and
//  - an edge between two unchanged nodes whose segment misses every box keeps
//    its old status (kept when it was there, still absent when it was not);
//  - an edge whose segment touches a box is decided afresh, by triangular
//    expansion from its ends in the new space, looking only into the cone of
//    directions towards that box;
//  - a new or changed node gets its whole row by a full expansion.
// The result is exactly the roadmap build_roadmap gives on the new space
// (tests/unit/test_incremental.cpp holds them equal over random edit runs).
// Θ / Yao roadmaps are carried over by the same boxes and the same fact,
// cone by cone (update_cone_roadmap, incremental_cone.cpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "navcore/delaunay.h"
#include "roadmap_impl.h"

namespace navcore::detail {

/// A closed axis-aligned box of the fixed-point plane.
struct ChangeBox {
  i64 x0, y0, x1, y1;
  void add(IPoint p) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  void add(const ChangeBox& b) {
    add(IPoint{b.x0, b.y0});
    add(IPoint{b.x1, b.y1});
  }
  bool overlaps(const ChangeBox& b) const { return x0 <= b.x1 && b.x0 <= x1 && y0 <= b.y1 && b.y0 <= y1; }
  bool contains(IPoint p) const { return x0 <= p.x && p.x <= x1 && y0 <= p.y && p.y <= y1; }
  ChangeBox padded(i64 d) const { return {x0 - d, y0 - d, x1 + d, y1 + d}; }
};

/// Exact: the closed segment ab meets the closed box.
bool segment_touches_box(IPoint a, IPoint b, const ChangeBox& box);

/// Boxes that overlap merged into one, until none do; more than 16 become
/// their one bounding box.
std::vector<ChangeBox> merge_overlapping_boxes(std::vector<ChangeBox> boxes);

/// Per change box, which nodes may see a point of it along a sight line, in
/// the new space or in the old one (a superset, by
/// VisibilityMesh::mark_locations_seeing_box; every location where a mesh
/// cannot tell). A node seeing a box in neither space has no edge, and no
/// cone competitor, whose segment touches it. With a single box the old
/// space need not be searched: the open segment from a node to the first
/// point of the box on a sight line touches no changed item (they all lie
/// in the box), so it is a sight line in both spaces or in neither.
class BoxSight {
 public:
  /// `max_steps`: per box, give up (every location may see it) beyond that
  /// many triangle steps of the search, where looking at every node is
  /// cheaper; 0: no search at all (every location may see every box).
  BoxSight(const FreeSpace& fs0, const FreeSpace& fs1, const std::vector<ChangeBox>& boxes,
           std::size_t max_steps = SIZE_MAX);
  /// May the location loc1 of the new space, which was location loc0 of the
  /// old one (kNoIndex for a new location), see box b in either space?
  bool may_see(std::size_t b, std::uint32_t loc1, std::uint32_t loc0) const {
    return blind_ || now_[b][loc1] || (loc0 != kNoIndex && !before_.empty() && before_[b][loc0]);
  }
  /// Whether the search gave up for some box (every location may see it).
  bool gave_up() const { return gave_up_; }

 private:
  std::vector<std::vector<std::uint8_t>> now_, before_;
  bool gave_up_ = false;
  bool blind_ = false;  // no search (a budget of 0): every location may see every box
};

/// The step budget of an update's BoxSight over `nodes` nodes, after
/// `misses` updates in a row whose search gave up. The search pays where a
/// change is seen from few places (closed maps); in an open scene it runs
/// out of steps whatever the box, and that search is wasted. So after a
/// miss, seven updates do not search (0) and the eighth searches with the
/// full budget: an open scene pays an eighth of a full search per update,
/// and one whose changes are seen from few places again finds out within
/// eight updates. (A smaller budget in between does not pay: on the Moving
/// AI maps the searches that end take 190 to 900 steps.) Only the cost
/// depends on it, never the roadmap.
inline std::size_t box_sight_budget(std::uint32_t misses, std::size_t nodes) {
  const std::size_t full = std::max<std::size_t>(1024, nodes / 16);
  return misses % 8 == 0 ? full : 0;
}

/// What differs between an old and a new free space: the locations matched
/// (same point, same wedges), and the changed items (the other locations,
/// with their incident boundary edges) grouped into disjoint closed boxes.
struct FreeSpaceDiff {
  std::vector<std::int32_t> loc_new_of_old;  ///< per old location: the same location in the new space, or -1
  std::vector<std::uint8_t> loc1_unchanged;  ///< per new location: 1 when matched
  std::vector<ChangeBox> boxes;
  std::size_t changed_items = 0;
};
/// When fs1 was patched from fs0 (FreeSpace::patched_from), from what the
/// patch recorded; else by diff_free_spaces_by_points. The two agree.
FreeSpaceDiff diff_free_spaces(const FreeSpace& fs0, const FreeSpace& fs1);
/// By merging the two spaces' locations in point order and comparing every
/// pair at one point (the brute-force twin).
FreeSpaceDiff diff_free_spaces_by_points(const FreeSpace& fs0, const FreeSpace& fs1);

/// Starts the carried-over roadmap `impl` over fs1: options and version,
/// the nodes (the convex locations, in location order) and, both ways, which
/// old node each unchanged one was (-1 for new or removed nodes).
void carry_nodes(const Roadmap::Impl& old, const FreeSpace& fs1, const FreeSpaceDiff& diff,
                 std::uint64_t world_version, Roadmap::Impl* impl, std::vector<std::int32_t>* new_node_of_old,
                 std::vector<std::int32_t>* old_node_of_new);

/// Sizes the carried roadmap's adjacency arrays (targets, lengths, and the
/// side arrays when `sides`) to `entries`, in memory of a roadmap dropped
/// before when some fits (array_pool.h).
void size_adjacency(Roadmap::Impl* impl, std::size_t entries, bool sides);

/// Copies the rows that did not change (rebuilt[u] == 0) from `old` into the
/// sized arrays of `impl` (targets renumbered; lengths, and the sides when
/// `sides`, as they were), a run of consecutive nodes at a time.
void copy_kept_rows(const Roadmap::Impl& old, const std::vector<std::int32_t>& new_node_of_old,
                    const std::vector<std::int32_t>& old_node_of_new,
                    const std::vector<std::uint8_t>& rebuilt, bool sides, Roadmap::Impl* impl);

/// Gives the adjacency arrays and the cone choices of a roadmap being
/// dropped (Roadmap's destructor) to the array pool, for the next update.
void recycle_adjacency(Roadmap::Impl& impl);

/// The bytes a roadmap holds (as build_roadmap counts them).
std::size_t roadmap_memory_bytes(const Roadmap::Impl& impl);

struct IncrementalReport {
  std::size_t changed_items = 0;  ///< boundary edges and locations that differ
  std::size_t boxes = 0;          ///< boxes the changed items were grouped into
  std::size_t changed_nodes = 0;  ///< nodes new or with other wedges (full expansion)
  std::size_t looked_nodes = 0;   ///< unchanged nodes that looked towards a box
  std::size_t rebuilt_rows = 0;   ///< adjacency rows rebuilt (the others are copied)
  double match_ms = 0.0;          ///< matching locations, boxing the changed items
  double rows_ms = 0.0;           ///< expansions: the rows that change
  double assemble_ms = 0.0;       ///< compressed rows, copied or rebuilt
};

/// Completes a carried-over roadmap whose nodes and rows are filled: its
/// statistics (timed from t0, the assembly from t_rows), its space, marked
/// incremental, handed out with the report.
void finish_carried_roadmap(std::unique_ptr<Roadmap::Impl> impl, std::shared_ptr<const FreeSpace> space,
                            std::chrono::steady_clock::time_point t0,
                            std::chrono::steady_clock::time_point t_rows, IncrementalReport rep,
                            IncrementalReport* report, std::unique_ptr<Roadmap::Impl>* out);

/// True when `update_roadmap` can carry `old` over to `space`: a visibility,
/// Θ or Yao roadmap, and both spaces have a triangulation.
bool can_update_incrementally(const Roadmap::Impl& old, const FreeSpace& space);

/// What the caller knows of where the free region may have grown since the
/// old roadmap's space. `known`: the blocked region is the exact union of the
/// obstacles (agent radius 0), and `boxes` holds a closed box around every
/// obstacle removed since, and around every moved one's old shape; the new
/// free region then lies within the old one and these boxes. A segment clear
/// now but not before meets the interior of the old blocked region, or passes
/// a location the old one blocked, only where a removed shape was: so every
/// sight line gained crosses a box. Known with no boxes: only additions, the
/// free region only shrank, and visibility is only lost.
struct SpaceGrowth {
  bool known = false;
  std::vector<ChangeBox> boxes;
};

/// update_visibility_roadmap or update_cone_roadmap, by old.options.graph.kind.
Status update_roadmap(const Roadmap::Impl& old, std::shared_ptr<const FreeSpace> space,
                      std::uint64_t world_version, unsigned threads, std::unique_ptr<Roadmap::Impl>* out,
                      const SpaceGrowth& growth = {});

/// The roadmap of `old.options` over `space`, equal to build_roadmap(space, ...),
/// made by changing only what the difference between old.space and `space` touches.
/// Requires can_update_incrementally(old, *space) and a visibility roadmap.
/// With a known growth, an old edge between unchanged nodes stays unless a
/// new boundary edge blocks it, and an unchanged node looks only towards the
/// growth boxes, for edges it did not have (after additions only, it looks
/// nowhere). The rows whose edges miss every box are found by bisecting the
/// angularly ordered old rows.
Status update_visibility_roadmap(const Roadmap::Impl& old, std::shared_ptr<const FreeSpace> space,
                                 std::uint64_t world_version, unsigned threads,
                                 std::unique_ptr<Roadmap::Impl>* out, IncrementalReport* report = nullptr,
                                 const SpaceGrowth& growth = {});

/// Per node of a Θ / Yao roadmap (its nodes, cone_choice and cone_frame
/// set, over `fs`), Roadmap::Impl::cone_reach2: the largest over its cones
/// of the squared distance from the node within which a box can meet the
/// cone's region R (incremental_cone.cpp): |uw|² / cos²(π/M) for a choice w,
/// 0 for an empty cone that no candidate can leave the node in (it never
/// fills while the node is unchanged), +infinity for another empty cone and
/// for M = 2 (a Θ region is then a strip).
void compute_cone_reach(const FreeSpace& fs, Roadmap::Impl& impl);

/// The same for a Θ / Yao roadmap (incremental_cone.cpp): only the nodes
/// whose cone choices a change can reach look again, and only the rows those
/// choices enter or leave are rebuilt. After additions only (a known growth
/// with no boxes) a node whose old choices all still see it needs no look:
/// only the new nodes can beat them. Requires can_update_incrementally(old,
/// *space) and a theta or yao roadmap.
Status update_cone_roadmap(const Roadmap::Impl& old, std::shared_ptr<const FreeSpace> space,
                           std::uint64_t world_version, unsigned threads, std::unique_ptr<Roadmap::Impl>* out,
                           IncrementalReport* report = nullptr, const SpaceGrowth& growth = {});

}  // namespace navcore::detail
