// search.h (internal): the search workspace and the A* / Dijkstra engine.
#pragma once

#include <cstdint>
#include <vector>

#include "expansion.h"
#include "free_space.h"
#include "navcore/world.h"
#include "roadmap_impl.h"
#include "visibility.h"

namespace navcore {

struct SearchWorkspace::Impl {
  struct HeapItem {
    double f;
    double g;
    std::uint32_t node;
  };
  detail::SweepScratch sweep;
  detail::VisibilityMesh::Scratch expansion;
  std::vector<std::uint32_t> visible;
  // Per node (roadmap nodes, then the virtual start and goal), valid when the
  // node's stamp equals the current query's: no clearing between queries.
  std::vector<double> g;
  std::vector<std::uint32_t> parent;
  std::vector<std::int8_t> arrive_side;  // side of the node's hull on the line it was reached along
  std::vector<std::uint32_t> seen_stamp;
  std::vector<std::uint32_t> closed_stamp;
  std::vector<double> goal_length;  // length of the edge node -> goal, when goal_stamp matches
  std::vector<std::uint32_t> goal_stamp;
  std::vector<std::pair<std::uint32_t, double>> start_edges;
  std::vector<HeapItem> heap;
  std::uint32_t stamp = 0;

  /// Makes room for a roadmap of n nodes and starts a new query stamp.
  void prepare(std::size_t n);
};

}  // namespace navcore
