// cone_roadmap.h (internal): constrained Θ_m and Yao_m roadmaps over the free
// space (Clarkson 1987; Bose & Keil's constrained Θ-graph).
//
// The vertices are the visibility graph's nodes (the convex locations). Node
// v competes in node u's cones when the pair is *cone-visible*:
//   * the open segment uv is clear (FreeSpace::segment_interior_clear), and
//   * it leaves u, and arrives at v, outside the node's hull (the sector of
//     its wedges, under 180°; the hull's own boundary rays count as outside).
// The second condition makes every bend of a spanner path valid under
// CONTRACT.md §3: at a bend the incoming and outgoing pieces both lie outside
// the hull, so all the blocked wedges there are on one side of the path. (The
// visibility graph's tangency is stronger and would break the spanner proof,
// which needs the closest competitor in each cone, tangent or not.)
//
// In each cone (the convention of cone_exact.h and CONTRACT.md §6) u keeps the
// competitor with the smallest projection onto the bisector (Θ) or the
// Euclidean nearest (Yao), with the point-set builders' exact tie-breaks. The
// roadmap is the undirected union of these choices. For M >= 7 every pair of
// mutually visible points is joined by a path at most 1 / (1 - 2 sin(π/M))
// times as long as the shortest path, by induction on the geodesic distance:
// the shortest path only bends at nodes, and each of its straight pieces is a
// cone-visible pair.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cone_exact.h"
#include "free_space.h"
#include "navcore/world.h"

namespace navcore::detail {

/// True when direction d (from L's point) does not point strictly into L's
/// hull: a piece of path leaving L that way keeps all of L's wedges on one side.
bool outside_hull(const Location& L, IPoint d);

/// Is the roadmap node pair (u, v), given by location indices, cone-visible?
/// Uses the naive segment test: the tests' reference.
bool cone_visible_naive(const FreeSpace& fs, std::uint32_t u, std::uint32_t v);

/// Exact choice inside cone `cone` of `apex`: is candidate a preferred to b?
bool cone_prefers(const ConeFrame& frame, GraphKind kind, int cone, IPoint apex, IPoint a, IPoint b);

/// Per node u (index into `node_location`) and cone i, the chosen node index
/// at out[u * cones + i], or kNoConeNeighbor for an empty cone.
///  - BuildMethod::expansion: a best-first triangular expansion from each node
///    that stops looking through a window once every cone it spans already has
///    a choice nearer than anything beyond it (cost of the nearby visible
///    region per node, not of all of it);
///  - BuildMethod::sweep: the rotational sweep's full visible set per node;
///  - BuildMethod::naive: every pair against every edge (the tests' reference).
void build_cone_choices(const FreeSpace& fs, std::span<const std::uint32_t> node_location,
                        std::span<const std::int32_t> location_node, int cones, GraphKind kind,
                        BuildMethod method, unsigned threads, std::vector<std::uint32_t>* out);

}  // namespace navcore::detail
