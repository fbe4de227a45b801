// roadmap_impl.h (internal): what a Roadmap holds.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "free_space.h"
#include "navcore/world.h"

namespace navcore {
namespace detail {
class ConeFrame;
struct PointNodeIndex;
struct LandmarkTable;
}  // namespace detail

struct Roadmap::Impl {
  RoadmapOptions options;
  Stats stats;
  std::uint64_t world_version = 0;
  std::shared_ptr<const detail::FreeSpace> space;
  // Nodes are the convex locations, in location order.
  std::vector<std::uint32_t> node_location;
  std::vector<std::int32_t> location_node;  // -1 where the location is no node
  std::vector<detail::IPoint> node_point;
  std::vector<Vec2> node_world;
  // Symmetric adjacency in compressed rows, neighbours sorted by index.
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> targets;
  std::vector<double> lengths;
  // Per adjacency entry u -> w: the side (+1 left, -1 right) of the directed
  // line u -> w on which u's hull lies, and on which w's hull lies. A shortest
  // path arriving at u and leaving it wraps around u's hull, so it keeps the
  // hull on the same side and turns towards it (search.cpp prunes the rest).
  std::vector<std::int8_t> depart_side;
  std::vector<std::int8_t> arrive_side;
  // Visibility graphs only: shortest paths are taut, so the search expands
  // only taut successors. Spanner paths need not be: every neighbour counts.
  bool taut_pruning = true;
  // Θ / Yao: per node and cone, the chosen node (kNoConeNeighbor when the
  // cone is empty); the edges are their undirected union.
  int cones = 0;
  std::vector<std::uint32_t> cone_choice;
  std::shared_ptr<const detail::ConeFrame> cone_frame;  // the cones' exact directions
  // Θ / Yao: per node, the squared distance (fixed-point units, rounded far
  // up) beyond which a change box cannot alter any of its choices
  // (cone_reach2 in incremental.h); +infinity when an empty cone opens away
  // from its hull. Updates skip the nodes farther than that from every box.
  std::vector<double> cone_reach2;
  // Set for roadmaps whose nodes are free points rather than convex
  // locations (clearance, gabriel, rng; point_roadmap.h): start and goal join
  // them by exact segment tests, taut_pruning is off (every neighbour counts),
  // and node_location, location_node and the side arrays stay empty.
  std::shared_ptr<const detail::PointNodeIndex> point_nodes;
  // Graph distances from a few landmark nodes, for A*'s lower bounds
  // (landmarks.h); null when the world's WorldDef::landmarks is 0.
  std::shared_ptr<const detail::LandmarkTable> landmarks;
  // After an incremental update (stats.incremental): the nodes whose rows it
  // rebuilt, increasing. Every other row holds the same edges as the previous
  // roadmap's row of the node at the same point (renumbered), so only these
  // rows can hold an edge the previous roadmap did not have.
  std::vector<std::uint32_t> rebuilt_rows;
  // After an incremental update that knows them (added_edges_known): a list
  // holding every edge the previous roadmap did not have, as (node, node),
  // possibly with some it did have. Only these can break the landmark
  // potentials' bound along an edge (landmarks.cpp).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> added_edges;
  bool added_edges_known = false;
  // How many updates in a row, up to this roadmap, found their box-sight
  // search too wide and gave up (box_sight_budget in incremental.h).
  std::uint32_t box_sight_misses = 0;
};

namespace detail {

/// Is the bend at p, arriving from prev and leaving to next, valid under
/// CONTRACT.md §3 (one side free)? Always true away from the boundary.
bool bend_valid(const FreeSpace& fs, IPoint prev, IPoint p, IPoint next);
/// The same, with the bend point already classified (at.p is the point).
bool bend_valid(const FreeSpace& fs, IPoint prev, const PointContext& at, IPoint next);

/// Builds a roadmap of the given kind over a free space.
Status build_roadmap(std::shared_ptr<const FreeSpace> space, const RoadmapOptions& options,
                     std::uint64_t world_version, unsigned threads, std::unique_ptr<Roadmap::Impl>* out);

/// Orders one node's neighbours (node indices) as build_roadmap lays out a
/// row: by the side of the node's hull (right, then left), each side
/// counter-clockwise from the start of its tangent range, ties by distance.
/// `sorted`: the first that many are known to be in that order already
/// (0: found out).
void order_adjacency_row(const Location& node, const std::vector<IPoint>& node_point,
                         std::vector<std::uint32_t>& row, std::size_t sorted = 0);

/// The taut successors of node u on a path that arrives along from -> u with
/// u's hull on `side` (+1 left, -1 right): a contiguous range [*first, *last)
/// of u's adjacency row. A shortest path bends at u around u's hull, so it
/// leaves with the hull on the side it arrived with, turning towards it. A
/// successor w failing this has d(w) < g(u) + |uw| (the bend at u can be
/// cut), so it is never on a shortest path through u, whichever of u's
/// optimal parents was recorded: pruning it keeps a search exact.
inline void taut_successors(const Roadmap::Impl& rm, std::uint32_t u, IPoint from, int side,
                            std::uint32_t* first, std::uint32_t* last) {
  const IPoint at = rm.node_point[u];
  // The neighbours of the arrival side form one group, and in it the taut
  // ones a prefix or a suffix (roadmap.cpp): find its bounds by bisection.
  std::uint32_t b = rm.offsets[u], e = rm.offsets[u + 1];
  // The right group comes first (depart_side < 0, then 0, then > 0): its
  // bound by bisection too, rows being long on open maps.
  const std::int8_t* sides = rm.depart_side.data();
  if (side > 0) {
    b = static_cast<std::uint32_t>(
        std::partition_point(sides + b, sides + e, [](std::int8_t x) { return x < 0; }) - sides);
  } else {
    e = static_cast<std::uint32_t>(
        std::partition_point(sides + b, sides + e, [](std::int8_t x) { return x <= 0; }) - sides);
  }
  auto taut = [&](std::uint32_t k) { return orient(from, at, rm.node_point[rm.targets[k]]) * side >= 0; };
  if (b < e) {
    const bool head = taut(b), tail = taut(e - 1);
    if (!head && !tail) {
      b = e;
    } else if (head != tail) {
      std::uint32_t lo = b, hi = e - 1;  // taut(lo) == head, taut(hi) == tail
      while (hi - lo > 1) {
        const std::uint32_t mid = lo + (hi - lo) / 2;
        (taut(mid) == head ? lo : hi) = mid;
      }
      if (head) {
        e = hi;
      } else {
        b = hi;
      }
    }
  }
  *first = b;
  *last = e;
}

}  // namespace detail
}  // namespace navcore
