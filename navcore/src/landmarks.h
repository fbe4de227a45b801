// landmarks.h (internal): landmark lower bounds for A* (the ALT heuristic of
// Goldberg and Harrelson, "Computing the shortest path: A* search meets graph
// theory", SODA 2005).
//
// A landmark L is a roadmap node with its graph distance D_L(v) to every node.
// In any metric d, the triangle inequality gives, for a node v and the goal t,
//   d(v, t) >= D_L(t) - D_L(v)   (a path L -> v -> t is no shorter than d(L, t))
//   d(v, t) >= D_L(v) - D_L(t)   (a path L -> t -> v is no shorter than d(L, v)).
// Both bounds are consistent on every edge (|D_L(u) - D_L(w)| <= |uw|), and so
// is their maximum with the Euclidean distance, so A* with the closed set stays
// exact. D_L(t) for the goal, which is no node, is the distance over the goal's
// join: min over the nodes w joined to t of D_L(w) + |wt| (and |Lt| when L sees
// t), computed per query.
//
// The second bound needs a path through t, so it holds only where roadmap
// distances are the free space's geodesic distances: the visibility graph.
// On a spanner roadmap t is not a vertex of the shared graph, and only the
// first bound (through the query's own goal edges) is used.
#pragma once

#include <cstdint>
#include <vector>

#include "roadmap_impl.h"

namespace navcore::detail {

/// The most landmarks a roadmap keeps (WorldDef::landmarks is clamped to it).
inline constexpr unsigned kMaxLandmarks = 16;

struct LandmarkTable {
  unsigned count = 0;
  std::vector<std::uint32_t> nodes;  ///< the landmark nodes
  /// distance[v * count + k]: roadmap distance from landmark k to node v, one
  /// node's values side by side (one cache line per heuristic evaluation);
  /// +infinity where v is not connected to the landmark.
  std::vector<double> distance;
  /// The roadmap distances are geodesic (visibility graph): both bounds hold.
  bool geodesic = false;
  std::size_t memory_bytes() const { return nodes.capacity() * 4 + distance.capacity() * 8; }
};

/// Chooses up to `count` landmarks on the roadmap's periphery (the extreme
/// nodes in `count` evenly spread directions around the nodes' centre, a good
/// choice for ALT on planar maps) and computes their distance tables, one
/// Dijkstra each, on up to `threads` threads. Leaves rm.landmarks null for
/// count == 0, for roadmaps without nodes, and for point-node roadmaps.
/// Returns the time taken in milliseconds.
double attach_landmarks(Roadmap::Impl& rm, unsigned count, unsigned threads);

/// One Dijkstra from node `source`'s point, joined to the nodes it sees like
/// a query start, then over the roadmap (taut successors only on a
/// visibility roadmap, which keeps it exact): fills dist[v] (+inf where
/// unreachable). On a visibility roadmap these are geodesic distances.
void roadmap_distances(const Roadmap::Impl& rm, std::uint32_t source, std::vector<double>& dist);

}  // namespace navcore::detail
