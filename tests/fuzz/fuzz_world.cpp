// libFuzzer target: the geometry pipeline behind a query, not a parser. The
// bytes become a small world (an optional rectangular boundary, up to six
// polygons, polygons with a hole and circles, mostly on a half-unit lattice so
// that edges overlap, touch and meet corners exactly; an agent radius; up to
// two off-mesh links), its exact visibility roadmap and its theta:8 spanner,
// four queries on both, then one edit of the first obstacle (moved or
// removed) and the same again.
//
// For any input, besides no crash, hang or sanitizer report:
//  - every refused call says why (a non-empty message);
//  - both roadmaps answer each query with the same status: a constrained
//    Θ_m graph with m >= 7 joins exactly what the visibility graph joins;
//  - a found path runs from the start used to the goal used, each walked
//    stretch between off-mesh links is valid (Roadmap::path_valid), and its
//    length is the walked pieces plus the links' costs;
//  - the exact length is no longer than the spanner's, raw or smoothed, and
//    the spanner's raw length is within its stretch bound 1 / (1 - 2 sin(π/8))
//    of the exact one;
//  - after the edit, each roadmap the world carried over equals (nodes and
//    edges as point sets) the one a fresh world with the same obstacles builds.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <utility>
#include <vector>

#include "navcore/world.h"

namespace {

using namespace navcore;

// A coordinate in [-2, 35): on the half-unit lattice three times in four, else
// with a fraction of 1/64 (corners nearly but not exactly in line).
double coordinate(FuzzedDataProvider& in) {
  const int cell = in.ConsumeIntegralInRange<int>(-4, 68);
  if (in.ConsumeIntegralInRange<int>(0, 3) != 0) return 0.5 * cell;
  return 0.5 * cell + in.ConsumeIntegralInRange<int>(0, 63) / 64.0;
}

ObstacleDef obstacle(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 4)) {
    case 0: {  // a circle
      const Vec2 c{coordinate(in), coordinate(in)};
      return ObstacleDef::make_circle("disc", c, in.ConsumeIntegralInRange<int>(0, 16) / 4.0);
    }
    case 1: {  // a square with a square hole (which validation may refuse)
      const double x = coordinate(in), y = coordinate(in), w = 1.0 + in.ConsumeIntegralInRange<int>(1, 16);
      const double inset = in.ConsumeIntegralInRange<int>(0, 8) / 4.0;
      ObstacleDef d = ObstacleDef::make_polygon("ring", {{x, y}, {x + w, y}, {x + w, y + w}, {x, y + w}});
      d.holes.push_back({{x + inset, y + inset},
                         {x + inset, y + w - inset},
                         {x + w - inset, y + w - inset},
                         {x + w - inset, y + inset}});
      return d;
    }
    default: {  // any ring of 3 to 7 vertices: simple or not, either orientation
      Ring ring;
      const int n = in.ConsumeIntegralInRange<int>(3, 7);
      for (int k = 0; k < n; ++k) ring.push_back({coordinate(in), coordinate(in)});
      return ObstacleDef::make_polygon("poly", std::move(ring));
    }
  }
}

void require(bool holds) {
  if (!holds) std::abort();
}

// Nodes and edges of a roadmap as point sets, comparable across builds.
using Segment = std::pair<std::pair<double, double>, std::pair<double, double>>;
std::vector<Segment> edge_points(const Roadmap& rm) {
  std::vector<Segment> out;
  for (const auto& [u, v] : rm.edge_list()) {
    std::pair<double, double> a{rm.node_position(u).x, rm.node_position(u).y};
    std::pair<double, double> b{rm.node_position(v).x, rm.node_position(v).y};
    if (b < a) std::swap(a, b);
    out.push_back({a, b});
  }
  std::sort(out.begin(), out.end());
  return out;
}
std::vector<std::pair<double, double>> node_points(const Roadmap& rm) {
  std::vector<std::pair<double, double>> out;
  for (std::uint32_t v = 0; v < rm.node_count(); ++v)
    out.push_back({rm.node_position(v).x, rm.node_position(v).y});
  std::sort(out.begin(), out.end());
  return out;
}

double piece_sum(const std::vector<Vec2>& path) {
  double sum = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
    sum += std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y);
  return sum;
}

bool close(double a, double b) { return std::fabs(a - b) <= 1e-9 * (1.0 + std::max(a, b)); }

// A found path: from the start used to the goal used; each walked stretch
// (between the pieces that take off-mesh links) a valid path; the length the
// walked pieces plus the links' costs.
void check_found_path(const NavWorld& world, const Roadmap& rm, const PathResult& r) {
  require(!r.path.empty());
  require(r.path.front() == r.start_used && r.path.back() == r.goal_used);
  double length = 0.0;
  std::size_t first = 0, next_link = 0;
  for (std::size_t k = 0; k + 1 <= r.path.size(); ++k) {
    const bool link = next_link < r.links.size() && r.links[next_link].piece == k;
    if (!link && k + 1 < r.path.size()) continue;
    const std::vector<Vec2> stretch(r.path.begin() + static_cast<std::ptrdiff_t>(first),
                                    r.path.begin() + static_cast<std::ptrdiff_t>(k) + 1);
    require(rm.path_valid(stretch));
    length += piece_sum(stretch);
    if (link) {
      const OffMeshLinkDef* def = world.offmesh_link(r.links[next_link].link);
      require(def != nullptr);
      length += def->cost;
      ++next_link;
    }
    first = k + 1;
  }
  require(next_link == r.links.size());
  require(close(r.length, length));
}

struct Roadmaps {
  std::shared_ptr<const Roadmap> exact, spanner;
};

// Both roadmaps of the world, or false when the world refused to build one
// (with a message).
bool roadmaps_of(NavWorld& world, const RoadmapOptions& exact, const RoadmapOptions& spanner, Roadmaps* out) {
  for (auto [options, slot] : {std::pair{&exact, &out->exact}, std::pair{&spanner, &out->spanner}}) {
    const Status s = world.roadmap(*options, slot);
    if (!s.is_ok()) {
      require(!s.message.empty());
      return false;
    }
  }
  return true;
}

void check_queries(NavWorld& world, const Roadmaps& rms, const RoadmapOptions& exact_options,
                   const RoadmapOptions& spanner_options, const std::vector<PathQuery>& queries) {
  // Every walked piece of a spanner path is within the stretch bound of the
  // shortest walk between its ends, and a link costs the same on both.
  constexpr double kStretch = 1.0 / (1.0 - 2.0 * 0.38268343236508984);  // 1 / (1 - 2 sin(π/8))
  for (PathQuery q : queries) {
    q.smooth = false;
    const PathResult exact = world.find_path(q, exact_options);
    q.smooth = true;
    const PathResult spanner = world.find_path(q, spanner_options);
    require(exact.status == spanner.status);
    if (exact.status != StatusCode::ok) {
      require(!exact.message.empty() && !spanner.message.empty());
      continue;
    }
    check_found_path(world, *rms.exact, exact);
    check_found_path(world, *rms.spanner, spanner);
    const double slack = 1e-9 * (1.0 + exact.length);
    require(exact.length <= spanner.length + slack);
    require(spanner.length <= spanner.unsmoothed_length + slack);
    require(spanner.unsmoothed_length <= kStretch * exact.length + slack);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  static constexpr double kRadii[] = {0.0, 0.0, 0.25, 0.5, 1.0, 0.3};
  RoadmapOptions exact, spanner;
  exact.radius = spanner.radius = kRadii[in.ConsumeIntegralInRange<int>(0, 5)];
  exact.graph = {GraphKind::visibility, 0};
  spanner.graph = {GraphKind::theta, 8};

  WorldDef def;
  def.build_threads = 1;  // (threads cost more than they save on worlds this small, under the sanitizers)
  NavWorld world(def);
  const bool bounded = in.ConsumeBool();
  Ring boundary;
  if (bounded) {
    const double lo = -2.0 - in.ConsumeIntegralInRange<int>(0, 4),
                 hi = 20.0 + in.ConsumeIntegralInRange<int>(0, 16);
    boundary = {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
    require(world.set_boundary(boundary).is_ok());
  }
  const int count = in.ConsumeIntegralInRange<int>(0, 6);
  std::vector<ObstacleId> ids;
  for (int k = 0; k < count; ++k) {
    ObstacleId id;
    const Status s = world.add_obstacle(obstacle(in), &id);
    if (s.is_ok()) {
      ids.push_back(id);
    } else {
      require(!s.message.empty());
    }
  }
  // Up to two off-mesh links: doors, ladders and teleporters (a cost from
  // nothing to twice the straight distance).
  const int link_count = in.ConsumeIntegralInRange<int>(0, 2);
  for (int k = 0; k < link_count; ++k) {
    OffMeshLinkDef link;
    link.a = {coordinate(in), coordinate(in)};
    link.b = {coordinate(in), coordinate(in)};
    link.two_way = in.ConsumeBool();
    link.cost =
        std::hypot(link.b.x - link.a.x, link.b.y - link.a.y) * in.ConsumeIntegralInRange<int>(0, 8) / 4.0;
    const Status s = world.add_offmesh_link(link);
    if (!s.is_ok()) require(!s.message.empty());
  }
  std::vector<PathQuery> queries(4);
  for (PathQuery& q : queries) {
    q.start = {coordinate(in), coordinate(in)};
    q.goal = {coordinate(in), coordinate(in)};
    q.snap_to_free = in.ConsumeBool();
  }

  Roadmaps before;
  if (!roadmaps_of(world, exact, spanner, &before)) return 0;
  check_queries(world, before, exact, spanner, queries);

  // One edit of the first obstacle, then the carried-over roadmaps against a
  // fresh world's.
  if (ids.empty()) return 0;
  Status edit;
  if (in.ConsumeBool()) {
    edit = world.remove_obstacle(ids.front());
  } else {
    edit = world.move_obstacle(ids.front(), obstacle(in));
  }
  if (!edit.is_ok()) {
    require(!edit.message.empty());
    return 0;
  }
  Roadmaps after;
  if (!roadmaps_of(world, exact, spanner, &after)) return 0;
  check_queries(world, after, exact, spanner, queries);
  NavWorld fresh(def);
  if (bounded) require(fresh.set_boundary(boundary).is_ok());
  for (ObstacleId id : world.obstacle_ids()) require(fresh.add_obstacle(*world.obstacle(id)).is_ok());
  Roadmaps rebuilt;
  require(roadmaps_of(fresh, exact, spanner, &rebuilt));
  require(node_points(*after.exact) == node_points(*rebuilt.exact));
  require(edge_points(*after.exact) == edge_points(*rebuilt.exact));
  require(node_points(*after.spanner) == node_points(*rebuilt.spanner));
  require(edge_points(*after.spanner) == edge_points(*rebuilt.spanner));
  return 0;
}
