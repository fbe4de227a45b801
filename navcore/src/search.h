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
  std::vector<std::pair<std::uint32_t, double>> goal_edges;       // point-node roadmaps' goal joins
  std::vector<std::pair<double, std::uint32_t>> join_candidates;  // scratch of join_point_nodes
  std::vector<HeapItem> heap;
  std::uint32_t stamp = 0;

  /// Makes room for a roadmap of n nodes and starts a new query stamp.
  void prepare(std::size_t n);
};

namespace detail {

/// A path search that can stop and resume: begin() does the checks and joins
/// start and goal (one unit of work, bounded by the visible regions), then
/// each step() expands at most the given number of nodes. The search state
/// lives in the workspace, which must not serve another search until this
/// one has finished. Stepping with any budget sequence gives exactly the
/// result of one unbounded step: the expansion order is the same total order.
class SlicedSearch {
 public:
  void begin(const Roadmap& roadmap, SearchWorkspace::Impl& workspace, const PathQuery& query);
  /// Expands at most `max_expansions` nodes; returns how many it expanded.
  std::uint64_t step(std::uint64_t max_expansions);
  bool finished() const { return finished_; }
  std::uint64_t expanded() const { return expanded_; }
  const PathResult& result() const { return result_; }
  PathResult take_result() { return std::move(result_); }

 private:
  static bool heap_greater(const SearchWorkspace::Impl::HeapItem& a,
                           const SearchWorkspace::Impl::HeapItem& b);
  double heuristic(std::uint32_t v) const;
  void relax(std::uint32_t from, std::uint32_t to, double len, std::int8_t side);
  void finish(StatusCode code, const char* message);
  void finish_found();
  void smooth_path();

  const Roadmap::Impl* rm_ = nullptr;
  const FreeSpace* fs_ = nullptr;
  SearchWorkspace::Impl* ws_ = nullptr;
  IPoint s_, t_;
  std::uint32_t S_ = 0, G_ = 0, stamp_ = 0;
  bool astar_ = true;
  bool smooth_ = false;
  bool finished_ = true;
  std::uint64_t expanded_ = 0;
  PathResult result_;
};

}  // namespace detail
}  // namespace navcore
