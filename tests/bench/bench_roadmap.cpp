// bench_roadmap: the baseline figures of the exact visibility graph.
//
// For each Moving AI map (every scenario, lattice convention) and for
// generated scenes of growing size: roadmap corners, edges, build time,
// memory, and query time p50 / p99 (find_path alone: start/goal joining plus
// the search). Prints a Markdown table, and with --csv FILE the raw per-query
// rows.
//
// Query times are wall time (p50, p99) and this thread's CPU time (cpu p50,
// cpu p99): on a loaded machine the wall-time tail shows the scheduler, the
// CPU time shows the query. Build times are wall time.
//
//   bench_roadmap [--movingai DIR] [--maps a,b,...] [--max-queries N] [--generated] [--csv FILE] [--threads
//   T]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>

#include "bench_support.h"
#include "navcore/io/movingai.h"
#include "navcore/world.h"

namespace {

using namespace navcore;
using Clock = std::chrono::steady_clock;

// This thread's CPU time in microseconds: immune to the time the scheduler
// gives other processes on a shared machine, unlike wall time.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
}

struct Row {
  std::string name;
  std::size_t ring_vertices = 0, nodes = 0, edges = 0, memory = 0, queries = 0, found = 0;
  double free_space_ms = 0, graph_ms = 0, p50 = 0, p99 = 0, mean = 0, mean_expanded = 0, cpu_p50 = 0,
         cpu_p99 = 0;
};

using navcore::bench::percentile;

Row run(const std::string& name, NavWorld& world, const std::vector<std::pair<Vec2, Vec2>>& queries,
        std::ofstream* csv) {
  Row row;
  row.name = name;
  std::shared_ptr<const Roadmap> rm;
  const auto t0 = Clock::now();
  const Status st = world.roadmap({}, &rm);
  const auto t1 = Clock::now();
  if (!st) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), st.message.c_str());
    return row;
  }
  (void)t0;
  (void)t1;
  const auto& s = rm->stats();
  row.ring_vertices = s.ring_vertices;
  row.nodes = s.nodes;
  row.edges = s.edges;
  row.memory = s.memory_bytes;
  row.free_space_ms = s.free_space_ms;
  row.graph_ms = s.graph_ms;
  SearchWorkspace ws;
  std::vector<double> micros, cpu;
  double expanded = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    PathQuery q{queries[i].first, queries[i].second};
    const double c0 = thread_cpu_us();
    const auto a = Clock::now();
    const PathResult r = find_path(*rm, ws, q);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - a).count();
    cpu.push_back(thread_cpu_us() - c0);
    micros.push_back(us);
    expanded += static_cast<double>(r.expanded);
    if (r.status == StatusCode::ok) ++row.found;
    if (csv)
      *csv << name << ',' << i << ',' << to_string(r.status) << ',' << r.length << ',' << r.expanded << ','
           << us << '\n';
  }
  row.queries = queries.size();
  row.p50 = percentile(micros, 0.5);
  row.p99 = percentile(micros, 0.99);
  row.cpu_p50 = percentile(cpu, 0.5);
  row.cpu_p99 = percentile(cpu, 0.99);
  double sum = 0;
  for (double m : micros) sum += m;
  row.mean = micros.empty() ? 0 : sum / static_cast<double>(micros.size());
  row.mean_expanded = queries.empty() ? 0 : expanded / static_cast<double>(queries.size());
  return row;
}

void print_row(const Row& r) {
  std::printf(
      "| %-12s | %7zu | %6zu | %9zu | %8.1f | %9.1f | %7.2f | %7zu | %8.1f | %8.1f | %8.1f | %8.1f | %8.0f "
      "|\n",
      r.name.c_str(), r.ring_vertices, r.nodes, r.edges, r.free_space_ms, r.graph_ms,
      static_cast<double>(r.memory) / (1024.0 * 1024.0), r.queries, r.p50, r.p99, r.cpu_p50, r.cpu_p99,
      r.mean_expanded);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = navcore::bench::movingai_dir();
  std::string maps = navcore::bench::kAllMaps;
  std::size_t max_queries = 1u << 30;
  bool generated = false, only_generated = false;
  std::string csv_path;
  unsigned threads = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--movingai")
      dir = next();
    else if (a == "--maps")
      maps = next();
    else if (a == "--max-queries")
      max_queries = std::stoul(next());
    else if (a == "--generated")
      generated = true;
    else if (a == "--only-generated")
      generated = only_generated = true;
    else if (a == "--csv")
      csv_path = next();
    else if (a == "--threads")
      threads = static_cast<unsigned>(std::stoul(next()));
    else {
      std::fprintf(stderr,
                   "usage: %s [--movingai DIR] [--maps a,b] [--max-queries N] [--generated|--only-generated] "
                   "[--csv FILE] [--threads T]\n",
                   argv[0]);
      return 2;
    }
  }
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "scene,query,status,length,expanded,micros\n";
  }
  std::printf(
      "| scene        | ring vx |  nodes |     edges | space ms |  graph ms | mem MiB | queries |   p50 us | "
      "  p99 us | cpu p50  | cpu p99  | expanded |\n");
  std::printf(
      "|--------------|---------|--------|-----------|----------|-----------|---------|---------|----------|-"
      "---------|----------|----------|----------|\n");
  WorldDef def;
  def.build_threads = threads;
  if (!only_generated) {
    std::stringstream ss(maps);
    std::string m;
    while (std::getline(ss, m, ',')) {
      GridMap grid;
      const std::string path = dir + "/" + m + ".map";
      if (Status st = io::load_movingai_map(path, &grid); !st) {
        std::fprintf(stderr, "%s\n", st.message.c_str());
        continue;
      }
      std::vector<io::Scenario> scen;
      if (Status st = io::load_movingai_scen(path + ".scen", &scen); !st) {
        std::fprintf(stderr, "%s\n", st.message.c_str());
        continue;
      }
      std::vector<std::pair<Vec2, Vec2>> queries;
      for (std::size_t i = 0; i < scen.size() && i < max_queries; ++i) {
        queries.emplace_back(io::scenario_start(scen[i], true), io::scenario_goal(scen[i], true));
      }
      NavWorld world(def);
      world.set_grid(grid);
      const std::string name = m.substr(m.find('/') + 1);
      print_row(run(name, world, queries, csv.is_open() ? &csv : nullptr));
    }
  }
  if (generated) {
    for (int k : {50, 200, 800, 3200}) {
      NavWorld world(def);
      std::vector<std::pair<Vec2, Vec2>> queries;
      navcore::bench::generated_scene(k, 1234u + static_cast<std::uint32_t>(k), world, queries);
      print_row(run("gen-" + std::to_string(k), world, queries, csv.is_open() ? &csv : nullptr));
    }
  }
  return 0;
}
