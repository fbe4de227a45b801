// landmarks.h (internal): landmark lower bounds for A* (the ALT heuristic of
// Goldberg and Harrelson, "Computing the shortest path: A* search meets graph
// theory", SODA 2005).
//
// A landmark L is a roadmap node with its distance D_L(v) to every node (from
// L's point, joined like a query start, then over the roadmap's edges). What
// the search needs of D_L is less than being a distance: any potential P on
// the nodes with |P(u) - P(w)| <= |uw| on every roadmap edge (1-Lipschitz)
// gives, with P(t) := min over the goal's joined nodes w of P(w) + |wt|,
//   h(v) = P(t) - P(v),
// which is admissible (along v's best path v -> ... -> w' -> t, P(w') <= P(v)
// + the path's length to w', so P(t) <= P(v) + d(v, t)) and consistent
// (h(u) - h(w) = P(w) - P(u) <= |uw|). Its maximum with the Euclidean
// distance is both too, so A* with the closed set stays exact.
//
// The reverse bound D_L(v) - D_L(t) is not used: it needs a path L -> t -> v
// bending at the goal, and D_L(v) is a roadmap distance (v reached as a bend,
// tangent), which can exceed that path.
//
// After an incremental update the old potentials are repaired, not
// recomputed: carried over to the surviving nodes and lowered, by a Dijkstra
// seeded at the violated edges, to the largest potential below them that is
// 1-Lipschitz on the new roadmap (new nodes start at +infinity). A removed
// obstacle lowers the potentials near it; an added one leaves them (still
// valid lower bounds, if weaker, until the next full build).
#pragma once

#include <cstdint>
#include <vector>

#include "roadmap_impl.h"

namespace navcore::detail {

/// The most landmarks a roadmap keeps (WorldDef::landmarks is clamped to it).
inline constexpr unsigned kMaxLandmarks = 16;

struct LandmarkTable {
  unsigned count = 0;
  /// The landmark nodes of the build the table was computed on (indices of
  /// that roadmap: after repairs they describe where the potentials came from).
  std::vector<std::uint32_t> nodes;
  /// distance[v * count + k]: potential k of node v (at a full build, the
  /// roadmap distance from landmark k to v), one node's values side by side
  /// (one cache line per heuristic evaluation); +infinity where v is not
  /// connected to the landmark.
  std::vector<double> distance;
  /// Incremental updates repaired since the table was computed (0: exact distances).
  std::uint32_t repairs = 0;
  std::size_t memory_bytes() const { return nodes.capacity() * 4 + distance.capacity() * 8; }
  ~LandmarkTable();  // gives the distances to the array pool (array_pool.h) for the next repair
};

/// Chooses up to `count` landmarks on the periphery of the roadmap's largest
/// connected part (its extreme nodes in `count` evenly spread directions
/// around its centre, a good choice for ALT on planar maps) and computes their distance tables, one
/// Dijkstra each, on up to `threads` threads. Leaves rm.landmarks null for
/// count == 0, for roadmaps without nodes, and for point-node roadmaps.
/// Returns the time taken in milliseconds.
double attach_landmarks(Roadmap::Impl& rm, unsigned count, unsigned threads);

/// After an incremental update from `old` to `rm`: rm.landmarks becomes old's
/// potentials repaired for rm (see above), or null when old had none. Nodes
/// are matched by their points; only rm.added_edges (when known), else the
/// edges of rm.rebuilt_rows, are looked at for violations (the other rows
/// are old's). Returns the time taken in milliseconds.
double repair_landmarks(const Roadmap::Impl& old, Roadmap::Impl& rm);

/// One Dijkstra from node `source`'s point, joined to the nodes it sees like
/// a query start, then over the roadmap (taut successors only on a
/// visibility roadmap, which keeps it exact): fills dist[v] (+inf where
/// unreachable). On a visibility roadmap these are geodesic distances.
void roadmap_distances(const Roadmap::Impl& rm, std::uint32_t source, std::vector<double>& dist);

}  // namespace navcore::detail
