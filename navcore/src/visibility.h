// visibility.h (internal): which locations a point sees, by the angular
// (rotational) sweep of the seed lecture, and the visibility-graph builders.
#pragma once

#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "free_space.h"

namespace navcore::detail {

/// Reusable memory of one sweep (one per thread).
struct SweepScratch {
  std::vector<std::pair<double, std::uint32_t>> keyed;
  std::vector<std::uint32_t> order;
  std::vector<std::uint8_t> in_status;
  std::vector<std::uint32_t> status;  // edge indices, nearest first
  std::vector<std::uint32_t> starting;
};

/// A closed range of directions, counter-clockwise from `from` to `to`.
/// `full` means every direction (from/to are ignored).
struct DirectionRange {
  IPoint from{1, 0};
  IPoint to{1, 0};
  bool full = true;
};

/// Every roadmap node w (a convex location) such that the open segment (p, w)
/// is clear (FreeSpace::segment_interior_clear), in counter-clockwise order
/// from +x. The ends' own conditions (tangency, leaving into free space) are
/// the caller's. O(n log n) for n locations.
///
/// The sweep turns a ray around p. The *status* holds the boundary edges whose
/// open angular span (seen from p) strictly contains the ray's direction,
/// ordered by where the ray meets them; those edges never cross one another
/// (they bound a union of interiors), so that order does not change while
/// they stay in the status and needs no angle to compare (see the comparator).
/// Locations on the ray are handled in order of distance: the first one is
/// clear unless the nearest status edge is closer; each further one also
/// needs every closer one on the ray to let the ray pass (fact 1 of free_space.h).
void sweep_visible_nodes(const FreeSpace& fs, IPoint p, SweepScratch& scratch,
                         std::vector<std::uint32_t>& out);

/// The same, only for nodes whose direction from p lies in `range` (the
/// sweep then only turns through that range). Appends to `out`.
void sweep_visible_nodes_in(const FreeSpace& fs, IPoint p, const DirectionRange& range, SweepScratch& scratch,
                            std::vector<std::uint32_t>& out);

/// The directions in which an edge may leave node `loc` with its line tangent
/// to the node's hull: two closed ranges of 180 degrees minus the hull's angle.
void tangent_ranges(const FreeSpace& fs, std::uint32_t loc, DirectionRange out[2]);

/// Visibility-graph edges (location index pairs, first < second, sorted):
/// nodes u, v with a clear open segment, tangent at both ends.
std::vector<std::pair<std::uint32_t, std::uint32_t>> build_visibility_edges_sweep(const FreeSpace& fs,
                                                                                  unsigned threads);
/// The same by triangular expansion from every node (expansion.h).
std::vector<std::pair<std::uint32_t, std::uint32_t>> build_visibility_edges_expansion(const FreeSpace& fs,
                                                                                      unsigned threads);
/// The same by testing every pair against every edge: O(n^3), the tests' reference.
std::vector<std::pair<std::uint32_t, std::uint32_t>> build_visibility_edges_naive(const FreeSpace& fs);

}  // namespace navcore::detail
