// bench_incremental: the cost of one small obstacle added, moved and removed,
// as a ratio to a full rebuild of the roadmap.
//
// Scenes: the largest Moving AI maps as a grid layer (plus the small polygon
// obstacle that changes), and generated scenes of growing size (random
// rectangles and triangles in a square). For each scene a full build is timed
// (free space + graph, best of --repeat), then --trials times a 0.4 x 0.4
// square is added at a random free spot, moved by about a cell, and removed,
// each followed by the roadmap update; per edit kind the median wall time is
// printed, split into the free space (union, inflation, triangulation) and the
// graph update, and as a ratio to the full build. Every update is checked to
// have been incremental. Prints a Markdown table. --graph takes a list of
// roadmap kinds (visibility, theta:12, yao:8, ...), one block of rows each.
//
//   bench_incremental [--movingai DIR] [--maps a,b] [--generated 200,800,3200] [--trials N]
//                     [--threads T] [--radius R] [--repeat N] [--graph visibility,theta:12]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "navcore/io/movingai.h"
#include "navcore/world.h"

namespace {

using namespace navcore;
using Clock = std::chrono::steady_clock;
using navcore::bench::percentile;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Timing {
  std::vector<double> total, space, graph;
  void add(double t, const Roadmap::Stats& s) {
    total.push_back(t);
    space.push_back(s.free_space_ms);
    graph.push_back(s.graph_ms);
  }
};

struct BenchScene {
  std::string name;
  std::optional<GridMap> grid;
  std::optional<Ring> boundary;
  std::vector<ObstacleDef> obstacles;
  double extent_x = 0.0, extent_y = 0.0;  // free spots are drawn from [0, extent_x) x [0, extent_y)
};

void fill(NavWorld& world, const BenchScene& scene) {
  if (scene.grid) world.set_grid(*scene.grid);
  if (scene.boundary) world.set_boundary(*scene.boundary);
  for (const auto& o : scene.obstacles) world.add_obstacle(o);
}

ObstacleDef square(Vec2 c, double half) {
  return ObstacleDef::make_polygon("crate", {{c.x - half, c.y - half},
                                             {c.x + half, c.y - half},
                                             {c.x + half, c.y + half},
                                             {c.x - half, c.y + half}});
}

BenchScene generated(int k, std::uint32_t seed) {
  BenchScene s;
  s.name = "gen-" + std::to_string(k);
  std::mt19937 rng(seed);
  const double L = 20.0 * std::sqrt(static_cast<double>(k));
  s.extent_x = s.extent_y = L;
  std::uniform_real_distribution<double> pos(0.0, L), size(1.0, 6.0), ang(0.0, 6.283185307179586);
  s.boundary = Ring{{0, 0}, {L, 0}, {L, L}, {0, L}};
  for (int i = 0; i < k; ++i) {
    const double x = pos(rng), y = pos(rng), w = size(rng), h = size(rng);
    if (i % 3 == 2) {
      const double a = ang(rng);
      s.obstacles.push_back(ObstacleDef::make_polygon(
          "t",
          {{x, y}, {x + w * std::cos(a), y + w * std::sin(a)}, {x - h * std::sin(a), y + h * std::cos(a)}}));
    } else {
      s.obstacles.push_back(ObstacleDef::make_polygon("r", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}));
    }
  }
  return s;
}

void run(const BenchScene& scene, const WorldDef& def, const RoadmapOptions& options, int trials,
         int repeat) {
  // Full build: a fresh world each time, best of `repeat`.
  double full = 1e300, full_space = 0, full_graph = 0;
  std::size_t corners = 0, nodes = 0, edges = 0;
  for (int r = 0; r < repeat; ++r) {
    NavWorld world(def);
    fill(world, scene);
    std::shared_ptr<const Roadmap> rm;
    const auto t0 = Clock::now();
    if (Status st = world.roadmap(options, &rm); !st) {
      std::fprintf(stderr, "%s: %s\n", scene.name.c_str(), st.message.c_str());
      return;
    }
    const double t = ms_since(t0);
    if (t < full) {
      full = t;
      full_space = rm->stats().free_space_ms;
      full_graph = rm->stats().graph_ms;
    }
    corners = rm->stats().ring_vertices;
    nodes = rm->stats().nodes;
    edges = rm->stats().edges;
  }
  NavWorld world(def);
  fill(world, scene);
  std::shared_ptr<const Roadmap> rm;
  world.roadmap(options, &rm);
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> pos_x(0.0, scene.extent_x), pos_y(0.0, scene.extent_y);
  Timing add, move, remove;
  std::size_t not_incremental = 0;
  auto update = [&](Timing& timing) {
    const auto t0 = Clock::now();
    world.roadmap(options, &rm);
    timing.add(ms_since(t0), rm->stats());
    if (!rm->stats().incremental) ++not_incremental;
  };
  for (int t = 0; t < trials; ++t) {
    // A free spot with room for the crate and its move.
    Vec2 c;
    do {
      c = {pos_x(rng), pos_y(rng)};
    } while (rm->is_blocked(c) || !rm->segment_valid({c.x - 1.2, c.y - 1.2}, {c.x + 1.2, c.y + 1.2}) ||
             !rm->segment_valid({c.x - 1.2, c.y + 1.2}, {c.x + 1.2, c.y - 1.2}));
    ObstacleId id;
    world.add_obstacle(square(c, 0.2), &id);
    update(add);
    world.move_obstacle(id, square({c.x + 0.7, c.y + 0.5}, 0.2));
    update(move);
    world.remove_obstacle(id);
    update(remove);
  }
  auto cell = [&](const char* kind, const Timing& tm) {
    const double med = percentile(tm.total, 0.5);
    std::printf("| %s | %s | %zu | %zu | %zu | %.1f (%.1f + %.1f) | %s | %.2f (%.2f + %.2f) | %.2f %% |\n",
                scene.name.c_str(), to_string(options.graph).c_str(), corners, nodes, edges, full, full_space,
                full_graph, kind, med, percentile(tm.space, 0.5), percentile(tm.graph, 0.5),
                100.0 * med / full);
  };
  cell("add", add);
  cell("move", move);
  cell("remove", remove);
  if (not_incremental)
    std::printf("| %s: %zu updates were full rebuilds |\n", scene.name.c_str(), not_incremental);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = navcore::bench::movingai_dir();
  std::string maps = "dao/orz100d,sc1/Aurora";
  std::string gen = "200,800,3200";
  std::string graphs = "visibility";
  int trials = 9, repeat = 2;
  double radius = 0.0;
  WorldDef def;
  def.build_threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--movingai")
      dir = next();
    else if (a == "--maps")
      maps = next();
    else if (a == "--generated")
      gen = next();
    else if (a == "--trials")
      trials = std::max(1, std::stoi(next()));
    else if (a == "--repeat")
      repeat = std::max(1, std::stoi(next()));
    else if (a == "--threads")
      def.build_threads = static_cast<unsigned>(std::stoi(next()));
    else if (a == "--radius")
      radius = std::stod(next());
    else if (a == "--graph")
      graphs = next();
    else {
      std::fprintf(stderr,
                   "usage: %s [--movingai DIR] [--maps a,b] [--generated 200,800] [--trials N] [--repeat N] "
                   "[--threads T] [--radius R] [--graph visibility,theta:12]\n",
                   argv[0]);
      return 2;
    }
  }
  std::printf("radius %.2f, %u build thread(s), median of %d trials; times in ms (free space + graph)\n\n",
              radius, def.build_threads, trials);
  std::vector<RoadmapOptions> kinds;
  std::stringstream ks(graphs);
  for (std::string k; std::getline(ks, k, ',');) {
    RoadmapOptions o;
    o.radius = radius;
    if (Status st = parse_graph_spec(k, &o.graph); !st) {
      std::fprintf(stderr, "--graph: %s\n", st.message.c_str());
      return 2;
    }
    kinds.push_back(o);
  }
  std::printf("| scene | graph | corners | nodes | edges | full build | edit | update | share of full |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::stringstream ms(maps);
  for (std::string m; std::getline(ms, m, ',');) {
    if (m.empty()) continue;
    BenchScene s;
    s.name = m.substr(m.find('/') + 1);
    GridMap grid;
    if (Status st = io::load_movingai_map(dir + "/" + m + ".map", &grid); !st) {
      std::fprintf(stderr, "%s\n", st.message.c_str());
      continue;
    }
    s.extent_x = grid.width * grid.cell_size;
    s.extent_y = grid.height * grid.cell_size;
    s.grid = std::move(grid);
    // A small polygon obstacle in a free cell (3 x 3 free around it, from the
    // middle row on), so that the free space is the union of the grid and
    // polygons both before and after each edit.
    const GridMap& g = *s.grid;
    auto open_around = [&](int x, int y) {
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (g.is_blocked(x + dx, y + dy)) return false;
      return true;
    };
    for (int k = 0; k < g.height && s.obstacles.empty(); ++k) {
      const int y = (g.height / 2 + k) % g.height;
      for (int x = 0; x < g.width && s.obstacles.empty(); ++x) {
        if (open_around(x, y))
          s.obstacles.push_back(
              square({g.origin.x + (x + 0.5) * g.cell_size, g.origin.y + (y + 0.5) * g.cell_size}, 0.25));
      }
    }
    for (const RoadmapOptions& o : kinds) run(s, def, o, trials, repeat);
  }
  std::stringstream gs(gen);
  for (std::string k; std::getline(gs, k, ',');) {
    if (k.empty()) continue;
    const BenchScene s = generated(std::stoi(k), 1234u + static_cast<std::uint32_t>(std::stoi(k)));
    for (const RoadmapOptions& o : kinds) run(s, def, o, trials, repeat);
  }
  return 0;
}
