// waypoint_roadmap.cpp: Gabriel and RNG graphs over designer-placed waypoints
// (GraphKind::gabriel, GraphKind::rng). The proximity graph is computed over
// all waypoints as points in the plane (delaunay.h, O(n log n)); obstacles
// then remove the edges that are not valid path pieces. RNG ⊆ GG therefore
// carries over to the roadmaps.
#include <chrono>
#include <string>

#include "navcore/delaunay.h"
#include "navcore/scene.h"
#include "point_roadmap.h"

namespace navcore::detail {

Status build_waypoint_roadmap(std::shared_ptr<const FreeSpace> space, const RoadmapOptions& options,
                              std::uint64_t world_version, std::span<const Vec2> waypoints,
                              std::unique_ptr<Roadmap::Impl>* out) {
  if (Status s = validate_waypoints(waypoints); !s) return s;
  const auto t0 = std::chrono::steady_clock::now();
  auto impl = std::make_unique<Roadmap::Impl>();
  impl->options = options;
  impl->world_version = world_version;
  impl->space = space;
  const FreeSpace& fs = *space;
  for (const Vec2 w : waypoints) {
    impl->node_point.push_back(to_fixed(w));
    impl->node_world.push_back(to_world(impl->node_point.back()));
  }
  std::vector<PointIndexPair> graph;
  if (waypoints.size() >= 2) {
    // Distinct waypoints may still meet on the fixed-point grid (closer than
    // 2^-31): triangulate the snapped positions, where the edges are tested.
    if (Status s = options.graph.kind == GraphKind::rng ? rng_edges(impl->node_world, &graph)
                                                        : gabriel_edges(impl->node_world, &graph);
        !s)
      return Status::invalid("waypoints: " + s.message);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> kept;
  for (const auto& [a, b] : graph) {
    if (fs.segment_valid(impl->node_point[a], impl->node_point[b])) kept.emplace_back(a, b);
  }
  const auto t1 = std::chrono::steady_clock::now();
  auto index = std::make_shared<PointNodeIndex>();
  // Waypoints are sparse: join every visible one among the nearest.
  index->max_links = 16;
  index->max_tests = 1024;
  index->direct_first = true;
  finish_point_roadmap(*impl, std::move(kept), std::move(index));
  impl->stats.graph_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  *out = std::move(impl);
  return Status::success();
}

}  // namespace navcore::detail
