// bench_query_service: many agents asking for paths at once, served by the
// budgeted query service tick by tick, as a game frame would.
//
// On one large Moving AI map (default sc1/Aurora), N agents (default 1,000)
// request paths in the first tick and the service runs with a per-tick time
// budget (default 1 ms) until every request is served. Three workloads:
//   scenarios  the map's .scen pairs (spread over all buckets), A* each
//   crowd      every agent (the scenario starts) to one rally point, A* each
//   shared     the same crowd with shared_goal: one Dijkstra tree serves all
// The service is prepared first (QueryService::prepare), as a game would at
// level load. Reported per workload: ticks until all are served, tick time p50 / p99 /
// max (wall, the service's own clock), the largest overrun of the budget,
// expansions per second of tick time, and the ticks from request to answer
// (p50 / p99). The service's clock (for the budget and the tick times) is
// wall time by default; --clock cpu makes it this thread's CPU time, which on
// a loaded machine leaves out the time the scheduler gives other processes
// (a tick then overruns only by its own work). --graph picks the roadmap (visibility, theta:M, yao:M); a
// roadmap this build cannot make is reported and the run exits with 2.
// --smooth asks every request for a smoothed path (RequestOptions::smooth;
// a shared-goal tree smooths each path as it hands it out). Besides the
// largest overrun, the count of ticks that overran by more than 50 us.
//
//   bench_query_service [--map FILE.map] [--graph SPEC] [--agents N] [--budget-us U] [--max-active K]
//                       [--workloads scenarios,crowd,shared] [--lattice] [--clock wall|cpu] [--smooth]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_support.h"
#include "navcore/io/movingai.h"
#include "navcore/query_service.h"
#include "navcore/world.h"

namespace {

using namespace navcore;
using navcore::bench::percentile;
using navcore::bench::thread_cpu_us;

struct Figures {
  std::string workload;
  std::size_t agents = 0, found = 0;
  std::uint64_t ticks = 0, expansions = 0, over50 = 0;
  double p50 = 0, p99 = 0, max = 0, overrun = 0, total_ms = 0, expansions_per_s = 0;
  double wait_p50 = 0, wait_p99 = 0;
};

Figures serve(NavWorld& world, const std::string& workload,
              const std::vector<std::pair<Vec2, Vec2>>& requests, const RoadmapOptions& roadmap, bool shared,
              double budget_us, unsigned max_active, bool cpu_clock, bool smooth) {
  QueryServiceDef def;
  def.max_active = max_active;
  if (cpu_clock) def.clock = thread_cpu_us;
  QueryService service(world, def);
  // As at level load: the slots' and trees' memory is sized before the first
  // tick (without it each slot's first search pays about 2 ms for it here).
  if (Status st = service.prepare(roadmap); !st) std::fprintf(stderr, "prepare: %s\n", st.message.c_str());
  std::uint64_t tick = 0;
  std::vector<double> waited;
  std::size_t found = 0;
  for (const auto& [start, goal] : requests) {
    RequestOptions o;
    o.roadmap = roadmap;
    o.shared_goal = shared;
    o.smooth = smooth;
    o.on_done = [&](RequestId, const PathResult& r) {
      waited.push_back(static_cast<double>(tick + 1));
      found += r.status == StatusCode::ok ? 1 : 0;
    };
    service.request(start, goal, std::move(o));
  }
  Figures f;
  f.workload = workload;
  f.agents = requests.size();
  std::vector<double> tick_us;
  TickBudget budget;
  budget.micros = budget_us;
  while (service.pending() > 0) {
    const TickReport rep = service.tick(budget);
    tick_us.push_back(rep.micros);
    f.expansions += rep.expansions;
    f.overrun = std::max(f.overrun, rep.micros - budget_us);
    f.over50 += rep.micros > budget_us + 50.0 ? 1 : 0;
    ++tick;
  }
  f.ticks = tick;
  f.found = found;
  f.p50 = percentile(tick_us, 0.5);
  f.p99 = percentile(tick_us, 0.99);
  f.max = tick_us.empty() ? 0 : *std::max_element(tick_us.begin(), tick_us.end());
  for (double t : tick_us) f.total_ms += t / 1000.0;
  f.expansions_per_s = f.total_ms > 0 ? static_cast<double>(f.expansions) / (f.total_ms / 1000.0) : 0;
  f.wait_p50 = percentile(waited, 0.5);
  f.wait_p99 = percentile(waited, 0.99);
  return f;
}

// The largest step the clock shows between two readings in a loop that does
// nothing else, over `seconds`: what the machine alone (interrupts, the
// hypervisor) adds to a tick, which no budget can prevent.
double clock_skip_us(bool cpu_clock, double seconds) {
  auto now = [&] {
    return cpu_clock ? thread_cpu_us()
                     : std::chrono::duration<double, std::micro>(
                           std::chrono::steady_clock::now().time_since_epoch())
                           .count();
  };
  const double t0 = now();
  double last = t0, largest = 0.0;
  while (last - t0 < seconds * 1e6) {
    const double t = now();
    largest = std::max(largest, t - last);
    last = t;
  }
  return largest;
}

}  // namespace

int main(int argc, char** argv) {
  std::string map = navcore::bench::movingai_dir() + "/sc1/Aurora.map";
  std::string graph = "visibility";
  std::string workloads = "scenarios,crowd,shared";
  std::size_t agents = 1000;
  double budget_us = 1000.0;
  unsigned max_active = 8;
  bool lattice = false;
  bool cpu_clock = false;
  bool smooth = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--map") {
      map = next();
    } else if (a == "--graph") {
      graph = next();
    } else if (a == "--agents") {
      agents = std::stoul(next());
    } else if (a == "--budget-us") {
      budget_us = std::stod(next());
    } else if (a == "--max-active") {
      max_active = static_cast<unsigned>(std::stoul(next()));
    } else if (a == "--workloads") {
      workloads = next();
    } else if (a == "--lattice") {
      lattice = true;
    } else if (a == "--clock" && i + 1 < argc &&
               (std::string(argv[i + 1]) == "cpu" || std::string(argv[i + 1]) == "wall")) {
      cpu_clock = next() == "cpu";
    } else if (a == "--smooth") {
      smooth = true;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--map FILE.map] [--graph SPEC] [--agents N] [--budget-us U] [--max-active K] "
                   "[--workloads scenarios,crowd,shared] [--lattice] [--clock wall|cpu] [--smooth]\n",
                   argv[0]);
      return 2;
    }
  }
  RoadmapOptions options;
  if (Status st = parse_graph_spec(graph, &options.graph); !st) {
    std::fprintf(stderr, "--graph: %s\n", st.message.c_str());
    return 2;
  }
  GridMap grid;
  std::vector<io::Scenario> scen;
  if (Status st = io::load_movingai_map(map, &grid); !st) {
    std::fprintf(stderr, "%s\n", st.message.c_str());
    return 2;
  }
  if (Status st = io::load_movingai_scen(map + ".scen", &scen); !st || scen.empty()) {
    std::fprintf(stderr, "%s\n", st ? (map + ".scen: no scenarios").c_str() : st.message.c_str());
    return 2;
  }
  NavWorld world;
  if (Status st = world.set_grid(std::move(grid)); !st) {
    std::fprintf(stderr, "%s: %s\n", map.c_str(), st.message.c_str());
    return 2;
  }
  const auto b0 = std::chrono::steady_clock::now();
  std::shared_ptr<const Roadmap> roadmap;
  if (Status st = world.roadmap(options, &roadmap); !st) {
    std::fprintf(stderr, "graph %s: no roadmap: %s\n", graph.c_str(), st.message.c_str());
    return 2;
  }
  const double build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - b0).count();
  // The agents: scenarios spread evenly over the file (all buckets).
  std::vector<std::pair<Vec2, Vec2>> pairs;
  for (std::size_t i = 0; i < agents; ++i) {
    const io::Scenario& s = scen[i * scen.size() / agents];
    pairs.push_back({io::scenario_start(s, lattice), io::scenario_goal(s, lattice)});
  }
  // The crowd's rally point: the goal of the longest scenario (far from most starts).
  const Vec2 rally = io::scenario_goal(scen.back(), lattice);
  std::vector<std::pair<Vec2, Vec2>> crowd;
  for (const auto& p : pairs) crowd.push_back({p.first, rally});

  std::printf(
      "map %s, graph %s: %zu nodes, %zu edges, roadmap %.0f ms; %zu agents, budget %.0f us/tick (%s clock), "
      "%u active searches%s\n\n",
      map.c_str(), graph.c_str(), roadmap->stats().nodes, roadmap->stats().edges, build_ms, agents, budget_us,
      cpu_clock ? "thread CPU" : "wall", max_active, smooth ? ", paths smoothed" : "");
  std::printf("The clock alone, read in an empty loop for 2 s, skips up to %.0f us at once.\n\n",
              clock_skip_us(cpu_clock, 2.0));
  std::printf(
      "| workload | found | ticks | tick p50 us | tick p99 us | tick max us | largest overrun us | "
      "ticks over by > 50 us | expansions | expansions/s | answer after ticks p50 / p99 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string w : {"scenarios", "crowd", "shared"}) {
    if (("," + workloads + ",").find("," + w + ",") == std::string::npos) continue;
    const Figures f = serve(world, w, w == "scenarios" ? pairs : crowd, options, w == "shared", budget_us,
                            max_active, cpu_clock, smooth);
    std::printf("| %s | %zu/%zu | %llu | %.1f | %.1f | %.1f | %.1f | %llu | %llu | %.3g | %.0f / %.0f |\n",
                f.workload.c_str(), f.found, f.agents, static_cast<unsigned long long>(f.ticks), f.p50, f.p99,
                f.max, std::max(0.0, f.overrun), static_cast<unsigned long long>(f.over50),
                static_cast<unsigned long long>(f.expansions), f.expansions_per_s, f.wait_p50, f.wait_p99);
    std::fflush(stdout);
  }
  return 0;
}
