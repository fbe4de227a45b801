// bench_clearance: the maximum-clearance roadmap (GraphKind::clearance)
// against the exact shortest paths (visibility) on the Moving AI maps.
//
// For each map, a subsample of its scenarios (every k-th, about --queries of
// them; cell-centre convention, so that every start and goal is at least half
// a cell from the walls): the clearance roadmap's size and build time, the
// length ratio clearance / shortest (mean, max), and the clearance of the
// paths, i.e. the smallest distance from the path to the blocked region:
//   - "vis": the shortest path's (0 whenever it bends around a corner);
//   - "full": the clearance path's, joining pieces included (bounded by the
//     clearance of the start and the goal themselves);
//   - "axis": the clearance path without its first and last piece (the part
//     on the medial axis).
// "axis" is over the paths with more than one bend. "roadmap clear" is the
// roadmap's own smallest edge clearance (Roadmap::Stats::min_clearance).
// Means are over the scenarios both roadmaps solve; "missed" counts those the
// clearance roadmap reports unreachable although a path exists.
//
//   bench_clearance [--movingai DIR] [--maps a,b,...] [--queries N] [--radius R] [--spacing H]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "navcore/io/movingai.h"
#include "navcore/world.h"
#include "point_roadmap.h"

namespace {

using namespace navcore;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Smallest distance from path pieces [first, last) to the walls.
double clearance(const detail::SegmentDistance& walls, const std::vector<Vec2>& path, std::size_t first,
                 std::size_t last) {
  double best = INFINITY;
  for (std::size_t i = first; i < last && i + 1 < path.size(); ++i) {
    best = std::min(best, walls.segment_distance(path[i], path[i + 1], best));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = navcore::bench::movingai_dir();
  std::string maps = navcore::bench::kAllMaps;
  std::size_t wanted = 100;
  double radius = 0.0, spacing = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--movingai") {
      dir = next();
    } else if (a == "--maps") {
      maps = next();
    } else if (a == "--queries") {
      wanted = std::stoul(next());
    } else if (a == "--radius") {
      radius = std::stod(next());
    } else if (a == "--spacing") {
      spacing = std::stod(next());
    } else {
      std::fprintf(stderr,
                   "usage: %s [--movingai DIR] [--maps a,b] [--queries N] [--radius R] [--spacing H]\n",
                   argv[0]);
      return 2;
    }
  }
  std::printf(
      "| map | queries | samples | nodes | edges | roadmap clear | build ms | MiB | missed | ratio mean | "
      "ratio max | vis clear "
      "mean | full clear mean | axis clear mean | axis clear min | vis us | clear us |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::stringstream ss(maps);
  std::string m;
  while (std::getline(ss, m, ',')) {
    GridMap grid;
    const std::string path = dir + "/" + m + ".map";
    std::vector<io::Scenario> scen;
    if (Status st = io::load_movingai_map(path, &grid); !st) {
      std::fprintf(stderr, "%s\n", st.message.c_str());
      continue;
    }
    if (Status st = io::load_movingai_scen(path + ".scen", &scen); !st) {
      std::fprintf(stderr, "%s\n", st.message.c_str());
      continue;
    }
    WorldDef def;
    def.clearance_spacing = spacing;
    NavWorld world(def);
    world.set_grid(grid);
    RoadmapOptions vis_options, clear_options;
    vis_options.radius = clear_options.radius = radius;
    clear_options.graph.kind = GraphKind::clearance;
    std::shared_ptr<const Roadmap> vis, clear;
    if (Status st = world.roadmap(vis_options, &vis); !st) {
      std::fprintf(stderr, "%s: %s\n", m.c_str(), st.message.c_str());
      continue;
    }
    const auto t0 = Clock::now();
    if (Status st = world.roadmap(clear_options, &clear); !st) {
      std::fprintf(stderr, "%s: %s\n", m.c_str(), st.message.c_str());
      continue;
    }
    const double build_ms = ms_since(t0);
    std::vector<std::pair<Vec2, Vec2>> walls;
    for (const Ring& r : clear->boundary_rings()) {
      for (std::size_t i = 0; i < r.size(); ++i) walls.emplace_back(r[i], r[(i + 1) % r.size()]);
    }
    detail::SegmentDistance wall_distance;
    wall_distance.build(std::move(walls), 2.0);

    const std::size_t stride = std::max<std::size_t>(1, scen.size() / wanted);
    SearchWorkspace ws;
    std::size_t queries = 0, both = 0, missed = 0, with_axis = 0;
    double ratio_sum = 0, ratio_max = 0, vis_clear_sum = 0, full_sum = 0, axis_sum = 0, axis_min = INFINITY;
    double vis_us = 0, clear_us = 0;
    for (std::size_t i = 0; i < scen.size(); i += stride) {
      const PathQuery q{io::scenario_start(scen[i], false), io::scenario_goal(scen[i], false)};
      ++queries;
      auto a = Clock::now();
      const PathResult shortest = find_path(*vis, ws, q);
      vis_us += ms_since(a) * 1e3;
      a = Clock::now();
      const PathResult r = find_path(*clear, ws, q);
      clear_us += ms_since(a) * 1e3;
      if (shortest.status != StatusCode::ok) continue;
      if (r.status != StatusCode::ok) {
        ++missed;
        continue;
      }
      if (!clear->path_valid(r.path)) {
        std::fprintf(stderr, "%s: scenario %zu: invalid clearance path\n", m.c_str(), i);
        return 1;
      }
      if (shortest.length <= 0) continue;
      ++both;
      const double ratio = r.length / shortest.length;
      ratio_sum += ratio;
      ratio_max = std::max(ratio_max, ratio);
      vis_clear_sum += clearance(wall_distance, shortest.path, 0, shortest.path.size());
      full_sum += clearance(wall_distance, r.path, 0, r.path.size());
      if (r.path.size() > 3) {
        const double axis = clearance(wall_distance, r.path, 1, r.path.size() - 2);
        axis_sum += axis;
        ++with_axis;
        axis_min = std::min(axis_min, axis);
      }
    }
    const auto& s = clear->stats();
    const double n = std::max<double>(1.0, static_cast<double>(both));
    const std::string name = m.substr(m.find('/') + 1);
    std::printf(
        "| %s | %zu | %zu | %zu | %zu | %.3f | %.0f | %.1f | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | "
        "%.0f | "
        "%.0f |\n",
        name.c_str(), queries, s.boundary_samples, s.nodes, s.edges, s.min_clearance, build_ms,
        static_cast<double>(s.memory_bytes) / (1024.0 * 1024.0), missed, ratio_sum / n, ratio_max,
        vis_clear_sum / n, full_sum / n, axis_sum / std::max<double>(1.0, static_cast<double>(with_axis)),
        axis_min, vis_us / static_cast<double>(queries), clear_us / static_cast<double>(queries));
    std::fflush(stdout);
  }
  return 0;
}
