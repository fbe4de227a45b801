// bench_support.h: what the benchmark drivers share: where the Moving AI maps
// are, the default map list, and the point-set generators.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <time.h>

#include "movingai_bench.h"
#include "navcore/types.h"
#include "navcore/world.h"

namespace navcore::bench {

/// This thread's CPU time in microseconds: immune to the time the scheduler
/// gives other processes on a shared machine, unlike wall time.
inline double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
}

/// The Moving AI folder: NAVCORE_MOVINGAI_DIR from the environment, else the configured one.
inline std::string movingai_dir() {
  if (const char* env = std::getenv("NAVCORE_MOVINGAI_DIR"); env && *env) return env;
  return NAVCORE_MOVINGAI_DIR;
}

/// Every shared map, smallest suites first.
inline constexpr const char* kAllMaps = movingai_bench::kAllMaps;

/// A coordinate on navcore's fixed-point grid (2^-31), so that every system
/// sees exactly the same points.
inline double snap_to_grid(double v) { return std::nearbyint(v * 0x1p31) * 0x1p-31; }

/// Point sets: distribution 0 uniform in [0, 1000]^2, 1 Gaussian clusters
/// (sigma = 2) of about 100 points each; coordinates on navcore's grid.
inline std::vector<Vec2> make_points(int distribution, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1000.0);
  std::normal_distribution<double> g(0.0, 2.0);
  std::vector<Vec2> centres(n / 100 + 1);
  for (auto& c : centres) c = {u(rng), u(rng)};
  std::vector<Vec2> pts(n);
  for (auto& p : pts) {
    if (distribution == 0) {
      p = {snap_to_grid(u(rng)), snap_to_grid(u(rng))};
    } else {
      const Vec2 c = centres[rng() % centres.size()];
      p = {snap_to_grid(c.x + g(rng)), snap_to_grid(c.y + g(rng))};
    }
  }
  return pts;
}

using movingai_bench::percentile;

// A square world of side L with k random axis-aligned rectangles and rotated
// triangles (overlaps allowed: they are merged), queries between random free points.
inline void generated_scene(int k, std::uint32_t seed, NavWorld& world,
                            std::vector<std::pair<Vec2, Vec2>>& queries) {
  std::mt19937 rng(seed);
  const double L = 20.0 * std::sqrt(static_cast<double>(k));
  std::uniform_real_distribution<double> pos(0.0, L), size(1.0, 6.0), ang(0.0, 6.283185307179586);
  world.set_boundary({{0, 0}, {L, 0}, {L, L}, {0, L}});
  for (int i = 0; i < k; ++i) {
    const double x = pos(rng), y = pos(rng), w = size(rng), h = size(rng);
    if (i % 3 == 2) {
      const double a = ang(rng);
      world.add_obstacle(ObstacleDef::make_polygon(
          "t",
          {{x, y}, {x + w * std::cos(a), y + w * std::sin(a)}, {x - h * std::sin(a), y + h * std::cos(a)}}));
    } else {
      world.add_obstacle(ObstacleDef::make_polygon("r", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}));
    }
  }
  std::shared_ptr<const Roadmap> rm;
  world.roadmap({}, &rm);
  while (queries.size() < 500) {
    const Vec2 a{pos(rng), pos(rng)}, b{pos(rng), pos(rng)};
    if (!rm->is_blocked(a) && !rm->is_blocked(b)) queries.emplace_back(a, b);
  }
}

}  // namespace navcore::bench
