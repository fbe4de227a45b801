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
#pragma once

#include <cstdint>
#include <memory>

#include "roadmap_impl.h"

namespace navcore::detail {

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

/// True when `update_visibility_roadmap` can carry `old` over to `space`:
/// a visibility roadmap, and both spaces have a triangulation.
bool can_update_incrementally(const Roadmap::Impl& old, const FreeSpace& space);

/// The roadmap of `old.options` over `space`, equal to build_roadmap(space, ...),
/// made by changing only what the difference between old.space and `space` touches.
/// Requires can_update_incrementally(old, *space).
Status update_visibility_roadmap(const Roadmap::Impl& old, std::shared_ptr<const FreeSpace> space,
                                 std::uint64_t world_version, unsigned threads,
                                 std::unique_ptr<Roadmap::Impl>* out, IncrementalReport* report = nullptr);

}  // namespace navcore::detail
