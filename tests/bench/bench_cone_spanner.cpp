// Θ- and Yao-graph construction on bare point sets (navcore only).
//
//   bench_cone_spanner [--benchmark_filter=...]
//
// Arguments of each benchmark: {distribution (0 uniform, 1 clustered), n, M}.
// Points are snapped to the fixed-point grid up front so that the timing is
// the construction alone (validation and snapping included, they are O(n log n)).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "bench_support.h"
#include "navcore/cone_spanner.h"

namespace {

using navcore::Vec2;

using navcore::bench::make_points;

void run(benchmark::State& state, bool theta) {
  const auto pts =
      make_points(static_cast<int>(state.range(0)), static_cast<std::size_t>(state.range(1)), 42);
  const int cones = static_cast<int>(state.range(2));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (auto _ : state) {
    const navcore::Status s =
        theta ? navcore::theta_graph_edges(pts, cones, &edges) : navcore::yao_graph_edges(pts, cones, &edges);
    if (!s) state.SkipWithError(s.message.c_str());
    benchmark::DoNotOptimize(edges.data());
  }
  state.counters["edges"] = static_cast<double>(edges.size());
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(pts.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Theta(benchmark::State& state) { run(state, true); }
void BM_Yao(benchmark::State& state) { run(state, false); }

void arguments(benchmark::internal::Benchmark* b) {
  for (int dist : {0, 1})
    for (int n : {10000, 100000})
      for (int m : {8, 12}) b->Args({dist, n, m});
  b->ArgNames({"dist", "n", "M"})->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Theta)->Apply(arguments);
BENCHMARK(BM_Yao)->Apply(arguments);

}  // namespace

BENCHMARK_MAIN();
