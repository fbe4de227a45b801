// bench_spanner: constrained Θ_M / Yao_M roadmaps against the exact
// visibility graph, on the Moving AI maps (lattice convention) and on
// generated scenes.
//
// Per scene and M: undirected edges and roadmap bytes (against the visibility
// graph's), graph build time (against the visibility graph's), query time
// (thread CPU time, p50), and the observed stretch (length / exact shortest
// length: max, mean, p99 over the queries) raw and smoothed, against the
// theorem's bound 1 / (1 - 2 sin(π/M)). Prints one Markdown table.
//
//   bench_spanner [--movingai DIR] [--maps a,b] [--cones 6,7,8,...] [--kind theta|yao]
//                 [--max-queries N] [--generated|--only-generated] [--threads T]
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "navcore/cone_spanner.h"
#include "navcore/io/movingai.h"
#include "navcore/world.h"

namespace {

using namespace navcore;
using Queries = std::vector<std::pair<Vec2, Vec2>>;

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
}

struct Measured {
  std::size_t edges = 0, bytes = 0;
  double graph_ms = 0, query_p50 = 0;
  std::vector<double> lengths, smoothed;
  bool ok = false;
};

Measured measure(NavWorld& world, GraphSpec graph, const Queries& queries, bool smooth_too) {
  Measured out;
  RoadmapOptions o;
  o.graph = graph;
  std::shared_ptr<const Roadmap> rm;
  if (Status st = world.roadmap(o, &rm); !st) {
    std::fprintf(stderr, "%s: %s\n", to_string(graph).c_str(), st.message.c_str());
    return out;
  }
  out.ok = true;
  out.edges = rm->stats().edges;
  out.bytes = rm->stats().memory_bytes;
  out.graph_ms = rm->stats().graph_ms;
  SearchWorkspace ws;
  std::vector<double> cpu;
  for (const auto& [a, b] : queries) {
    PathQuery q{a, b};
    const double c0 = thread_cpu_us();
    const PathResult r = find_path(*rm, ws, q);
    cpu.push_back(thread_cpu_us() - c0);
    out.lengths.push_back(r.status == StatusCode::ok ? r.length : -1.0);
    if (smooth_too) {
      q.smooth = true;
      const PathResult s = find_path(*rm, ws, q);
      out.smoothed.push_back(s.status == StatusCode::ok ? s.length : -1.0);
    }
  }
  out.query_p50 = bench::percentile(cpu, 0.5);
  return out;
}

struct Stretch {
  double max = 1, mean = 1, p99 = 1;
};

Stretch stretch_of(const std::vector<double>& lengths, const std::vector<double>& exact) {
  std::vector<double> ratios;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    if (exact[i] <= 0 || lengths[i] < 0) continue;  // unreachable, or start == goal
    ratios.push_back(lengths[i] / exact[i]);
  }
  Stretch s;
  if (ratios.empty()) return s;
  double sum = 0;
  for (double r : ratios) sum += r;
  s.max = *std::max_element(ratios.begin(), ratios.end());
  s.mean = sum / static_cast<double>(ratios.size());
  s.p99 = bench::percentile(ratios, 0.99);
  return s;
}

void run_scene(const std::string& name, NavWorld& world, const Queries& queries, GraphKind kind,
               const std::vector<int>& cones) {
  const Measured exact = measure(world, {}, queries, false);
  if (!exact.ok) return;
  std::printf("| %-10s | visibility | %9zu | %7.2f | %8.1f | %7.1f | 1 | 1 | 1 | 1 | 1 | 1 | 1 |\n",
              name.c_str(), exact.edges, static_cast<double>(exact.bytes) / (1024.0 * 1024.0), exact.graph_ms,
              exact.query_p50);
  for (int m : cones) {
    const GraphSpec spec{kind, m};
    const Measured sp = measure(world, spec, queries, true);
    if (!sp.ok) continue;
    const Stretch raw = stretch_of(sp.lengths, exact.lengths),
                  smooth = stretch_of(sp.smoothed, exact.lengths);
    const double bound = spanner_stretch_bound(m);
    char bound_text[32];
    if (std::isfinite(bound))
      std::snprintf(bound_text, sizeof bound_text, "%.3f", bound);
    else
      std::snprintf(bound_text, sizeof bound_text, "none");
    std::printf(
        "| %-10s | %-10s | %9zu (%4.1f%%) | %7.2f (%4.1f%%) | %8.1f (%5.1f%%) | %7.1f | %s | %.4f | %.4f | "
        "%.4f | "
        "%.4f | %.4f | %.4f |\n",
        name.c_str(), to_string(spec).c_str(), sp.edges,
        100.0 * static_cast<double>(sp.edges) / static_cast<double>(std::max<std::size_t>(1, exact.edges)),
        static_cast<double>(sp.bytes) / (1024.0 * 1024.0),
        100.0 * static_cast<double>(sp.bytes) / static_cast<double>(std::max<std::size_t>(1, exact.bytes)),
        sp.graph_ms, 100.0 * sp.graph_ms / std::max(1e-9, exact.graph_ms), sp.query_p50, bound_text, raw.max,
        raw.mean, raw.p99, smooth.max, smooth.mean, smooth.p99);
    std::fflush(stdout);
  }
}

std::vector<int> parse_list(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = navcore::bench::movingai_dir();
  std::string maps = navcore::bench::kAllMaps;
  std::vector<int> cones = {6, 7, 8, 10, 12, 16, 24, 32};
  navcore::GraphKind kind = navcore::GraphKind::theta;
  std::size_t max_queries = 1u << 30;
  bool generated = false, only_generated = false;
  unsigned threads = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--movingai") {
      dir = next();
    } else if (a == "--maps") {
      maps = next();
    } else if (a == "--cones") {
      cones = parse_list(next());
    } else if (a == "--kind") {
      kind = next() == "yao" ? navcore::GraphKind::yao : navcore::GraphKind::theta;
    } else if (a == "--max-queries") {
      max_queries = std::stoul(next());
    } else if (a == "--generated") {
      generated = true;
    } else if (a == "--only-generated") {
      generated = only_generated = true;
    } else if (a == "--threads") {
      threads = static_cast<unsigned>(std::stoul(next()));
    } else {
      std::fprintf(stderr,
                   "usage: %s [--movingai DIR] [--maps a,b] [--cones 6,7,...] [--kind theta|yao] "
                   "[--max-queries N] [--generated|--only-generated] [--threads T]\n",
                   argv[0]);
      return 2;
    }
  }
  std::printf(
      "| scene | graph | edges (of VG) | MiB (of VG) | build ms (of VG) | query p50 us | bound | max | mean "
      "| p99 | "
      "smoothed max | smoothed mean | smoothed p99 "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  navcore::WorldDef def;
  def.build_threads = threads;
  if (!only_generated) {
    std::stringstream ss(maps);
    std::string m;
    while (std::getline(ss, m, ',')) {
      navcore::GridMap grid;
      const std::string path = dir + "/" + m + ".map";
      std::vector<navcore::io::Scenario> scen;
      if (navcore::Status st = navcore::io::load_movingai_map(path, &grid); !st) {
        std::fprintf(stderr, "%s\n", st.message.c_str());
        continue;
      }
      if (navcore::Status st = navcore::io::load_movingai_scen(path + ".scen", &scen); !st) {
        std::fprintf(stderr, "%s\n", st.message.c_str());
        continue;
      }
      // An even subsample of the scenarios (they are sorted by length bucket).
      Queries queries;
      const std::size_t stride =
          std::max<std::size_t>(1, scen.size() / std::max<std::size_t>(1, max_queries));
      for (std::size_t i = 0; i < scen.size() && queries.size() < max_queries; i += stride)
        queries.emplace_back(navcore::io::scenario_start(scen[i], true),
                             navcore::io::scenario_goal(scen[i], true));
      navcore::NavWorld world(def);
      world.set_grid(grid);
      run_scene(m.substr(m.find('/') + 1), world, queries, kind, cones);
    }
  }
  if (generated) {
    for (int k : {50, 200, 800, 3200}) {
      navcore::NavWorld world(def);
      Queries queries;
      navcore::bench::generated_scene(k, 1234u + static_cast<std::uint32_t>(k), world, queries);
      run_scene("gen-" + std::to_string(k), world, queries, kind, cones);
    }
  }
  return 0;
}
