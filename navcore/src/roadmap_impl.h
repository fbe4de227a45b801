// roadmap_impl.h (internal): what a Roadmap holds.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "free_space.h"
#include "navcore/world.h"

namespace navcore {
namespace detail {
class ConeFrame;
struct PointNodeIndex;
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
  // Set for roadmaps whose nodes are free points rather than convex
  // locations (clearance, gabriel, rng; point_roadmap.h): start and goal join
  // them by exact segment tests, taut_pruning is off (every neighbour counts),
  // and node_location, location_node and the side arrays stay empty.
  std::shared_ptr<const detail::PointNodeIndex> point_nodes;
};

namespace detail {

/// Is the bend at p, arriving from prev and leaving to next, valid under
/// CONTRACT.md §3 (one side free)? Always true away from the boundary.
bool bend_valid(const FreeSpace& fs, IPoint prev, IPoint p, IPoint next);

/// Builds a roadmap of the given kind over a free space.
Status build_roadmap(std::shared_ptr<const FreeSpace> space, const RoadmapOptions& options,
                     std::uint64_t world_version, unsigned threads, std::unique_ptr<Roadmap::Impl>* out);

/// Orders one node's neighbours (node indices) as build_roadmap lays out a
/// row: by the side of the node's hull (right, then left), each side
/// counter-clockwise from the start of its tangent range, ties by distance.
void order_adjacency_row(const Location& node, const std::vector<IPoint>& node_point,
                         std::vector<std::uint32_t>& row);

}  // namespace detail
}  // namespace navcore
