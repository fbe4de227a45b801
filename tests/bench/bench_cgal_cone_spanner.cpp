// navcore vs CGAL's Construct_theta_graph_2 / Construct_yao_graph_2, in one run.
//
//   bench_cgal_cone_spanner [--cgal-max-n N] [--cgal-yao-max-n N] [--reps R] [--no-exact-check]
//                           [--only-n N] [--only-m M] [--only-kind theta|yao] [--only-points
//                           uniform|clustered]
//
// For uniform and clustered points (10^4 and 10^5, M = 8 and 12) it times
// navcore (median of R runs) and CGAL (one run; CGAL at 10^5 takes minutes,
// so CGAL only runs for n <= --cgal-max-n, default 10000, and its Yao, which
// scans a linear list per point and cone, for n <= --cgal-yao-max-n, default
// 10000), prints the ratio, and checks that CGAL's edges equal navcore's on the
// same points. CGAL uses Exact_predicates_inexact_constructions_kernel, one of
// the two kernels its documentation allows for the cone spanners (the other,
// Exact_predicates_exact_constructions_kernel_with_root_of, computes the cone
// boundaries exactly and is much slower): it is the fast baseline. With it the
// boundary rays and bisectors are rounded to double, so on degenerate inputs
// (points exactly on a boundary direction) CGAL's answer depends on that
// rounding; random doubles do not hit a boundary, and there the edge sets
// must be equal. The convention check (skip with --no-exact-check) runs the
// exact CGAL kernel on small sets, including integer grids full of exact
// boundary directions, where the edge sets must be equal too (one documented
// exception, Θ_2, see convention_check).
#include <CGAL/Construct_theta_graph_2.h>
#include <CGAL/Construct_yao_graph_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel_with_root_of.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.h"
#include "navcore/cone_spanner.h"

namespace {

using navcore::Vec2;
using Edges = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

/// The shared generators (bench_support.h), checked free of duplicates.
std::vector<Vec2> make_points(int distribution, std::size_t n, std::uint64_t seed) {
  std::vector<Vec2> pts = navcore::bench::make_points(distribution, n, seed);
  // Clusters may repeat a point; navcore rejects duplicates, CGAL would not.
  std::vector<Vec2> sorted = pts;
  std::sort(sorted.begin(), sorted.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    std::fprintf(stderr, "duplicate point generated; change the seed\n");
    std::exit(2);
  }
  return pts;
}

/// Process CPU time: both sides are single-threaded, and CPU time stays fair
/// when other jobs share the machine (wall time is printed alongside).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Stopwatch {
  double cpu0 = cpu_seconds();
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double cpu() const { return cpu_seconds() - cpu0; }
  double wall() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  }
};

template <class Kernel, bool Theta>
Edges cgal_edges(const std::vector<Vec2>& pts, int cones, double* seconds /* {cpu, wall} or null */) {
  using Point = typename Kernel::Point_2;
  using Graph = boost::adjacency_list<boost::listS, boost::vecS, boost::undirectedS, Point>;
  std::vector<Point> cp;
  cp.reserve(pts.size());
  for (const Vec2& p : pts) cp.emplace_back(p.x, p.y);
  const Stopwatch watch;
  Graph g;
  if constexpr (Theta) {
    CGAL::Construct_theta_graph_2<Kernel, Graph> build(static_cast<unsigned>(cones));
    build(cp.begin(), cp.end(), g);
  } else {
    CGAL::Construct_yao_graph_2<Kernel, Graph> build(static_cast<unsigned>(cones));
    build(cp.begin(), cp.end(), g);
  }
  if (seconds) seconds[0] = watch.cpu(), seconds[1] = watch.wall();
  Edges e;
  typename boost::graph_traits<Graph>::edge_iterator it, end;
  for (boost::tie(it, end) = boost::edges(g); it != end; ++it) {
    const auto a = static_cast<std::uint32_t>(boost::source(*it, g));
    const auto b = static_cast<std::uint32_t>(boost::target(*it, g));
    e.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

Edges navcore_edges(const std::vector<Vec2>& pts, int cones, bool theta) {
  Edges e;
  const navcore::Status s =
      theta ? navcore::theta_graph_edges(pts, cones, &e) : navcore::yao_graph_edges(pts, cones, &e);
  if (!s) {
    std::fprintf(stderr, "navcore: %s\n", s.message.c_str());
    std::exit(1);
  }
  return e;
}

/// Describes how two edge sets differ ("equal" or counts and a first example).
std::string compare(const Edges& ours, const Edges& theirs) {
  Edges only_ours, only_theirs;
  std::set_difference(ours.begin(), ours.end(), theirs.begin(), theirs.end(), std::back_inserter(only_ours));
  std::set_difference(theirs.begin(), theirs.end(), ours.begin(), ours.end(),
                      std::back_inserter(only_theirs));
  if (only_ours.empty() && only_theirs.empty()) return "equal";
  std::string r = "DIFFER: " + std::to_string(only_ours.size()) + " only navcore, " +
                  std::to_string(only_theirs.size()) + " only CGAL";
  if (!only_ours.empty())
    r += "; e.g. navcore (" + std::to_string(only_ours[0].first) + "," + std::to_string(only_ours[0].second) +
         ")";
  if (!only_theirs.empty())
    r += "; e.g. CGAL (" + std::to_string(only_theirs[0].first) + "," +
         std::to_string(only_theirs[0].second) + ")";
  return r;
}

/// The convention check on small sets: CGAL's exact kernel (uniform points
/// and integer grids) and its inexact one (uniform points, where no point is
/// on a boundary). One difference is expected and not counted: Θ_2. Its cones
/// are half-planes, and CGAL takes the bisector of the two boundary *lines*
/// (bisector_of_linesC2 in CGAL/constructions/kernel_ftC2.h), which for
/// opposite rays is not the cone's bisector: with the exact kernel the sum of
/// the normalised line equations vanishes and CGAL falls back to their
/// difference, the boundary line itself (Θ_2 then keys on the projection onto
/// +x); with the inexact kernel the 180° ray is rounded to (-1, 1.2e-16) and
/// both cones get the bisector +y, so in cone 1 every point links to the
/// lowest point of the set. navcore keeps the definition (+y for cone 0, -y
/// for cone 1), where Θ_2 is the path through the points sorted by y.
int convention_check() {
  using Exact = CGAL::Exact_predicates_exact_constructions_kernel_with_root_of;
  using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
  int failures = 0;
  std::mt19937_64 rng(7);
  std::printf("\nConvention check against CGAL on small sets\n");
  for (int set = 0; set < 4; ++set) {
    std::vector<Vec2> pts;
    const bool exact = set != 3;
    const char* name = "";
    if (set == 0 || set == 3) {
      name = "uniform n=150";
      pts = make_points(0, 150, 11);
    } else {
      // Integer grids: many exact boundary directions (0°, 45°, 90°, ...) and ties.
      const int side = set == 1 ? 8 : 12;
      name = set == 1 ? "full 8x8 grid" : "random half of a 12x12 grid";
      for (int x = 0; x < side; ++x)
        for (int y = 0; y < side; ++y)
          if (set == 1 || rng() % 2 == 0) pts.push_back({static_cast<double>(x), static_cast<double>(y)});
    }
    for (int cones : {2, 3, 4, 5, 6, 7, 8, 9, 12, 16}) {
      for (bool theta : {true, false}) {
        const Edges ours = navcore_edges(pts, cones, theta);
        Edges theirs;
        if (exact)
          theirs = theta ? cgal_edges<Exact, true>(pts, cones, nullptr)
                         : cgal_edges<Exact, false>(pts, cones, nullptr);
        else
          theirs = theta ? cgal_edges<Epick, true>(pts, cones, nullptr)
                         : cgal_edges<Epick, false>(pts, cones, nullptr);
        std::string verdict = compare(ours, theirs);
        if (verdict != "equal") {
          if (theta && cones == 2)
            verdict +=
                " (expected: CGAL's bisector of opposite rays is not the cone's, see convention_check)";
          else
            ++failures;
        }
        std::printf("  %-6s %-28s %-5s M=%-2d  %s\n", exact ? "exact" : "epick", name,
                    theta ? "theta" : "yao", cones, verdict.c_str());
      }
    }
  }
  return failures;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t cgal_max_n = 10000, cgal_yao_max_n = 10000;
  int reps = 5;
  bool exact_check = true;
  std::size_t only_n = 0;
  int only_m = 0;
  std::string only_kind, only_points;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cgal-max-n" && i + 1 < argc)
      cgal_max_n = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--cgal-yao-max-n" && i + 1 < argc)
      cgal_yao_max_n = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--reps" && i + 1 < argc)
      reps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--no-exact-check")
      exact_check = false;
    else if (a == "--only-n" && i + 1 < argc)
      only_n = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--only-m" && i + 1 < argc)
      only_m = std::atoi(argv[++i]);
    else if (a == "--only-kind" && i + 1 < argc)
      only_kind = argv[++i];
    else if (a == "--only-points" && i + 1 < argc)
      only_points = argv[++i];
    else {
      std::fprintf(
          stderr,
          "usage: %s [--cgal-max-n N] [--cgal-yao-max-n N] [--reps R] [--no-exact-check] [--only-n N] "
          "[--only-m M] [--only-kind theta|yao] [--only-points uniform|clustered]\n",
          argv[0]);
      return 2;
    }
  }
  std::printf("CPU ms (median of %d for navcore, one CGAL run); wall ms in parentheses\n", reps);
  std::printf("%-9s %7s %3s %-5s %11s %9s %11s %11s %9s %8s  %s\n", "points", "n", "M", "kind", "navcore",
              "(wall)", "CGAL", "(wall)", "CGAL/nav", "edges", "CGAL edges vs navcore");
  int differences = 0;
  for (int dist : {0, 1}) {
    if (!only_points.empty() && only_points != (dist == 0 ? "uniform" : "clustered")) continue;
    for (std::size_t n : {std::size_t{10000}, std::size_t{100000}}) {
      if (only_n != 0 && n != only_n) continue;
      const std::vector<Vec2> pts = make_points(dist, n, 42);
      for (int cones : {8, 12}) {
        if (only_m != 0 && cones != only_m) continue;
        for (bool theta : {true, false}) {
          if (!only_kind.empty() && only_kind != (theta ? "theta" : "yao")) continue;
          std::vector<double> times, wall_times;
          Edges ours;
          for (int r = 0; r < reps; ++r) {
            const Stopwatch watch;
            ours = navcore_edges(pts, cones, theta);
            times.push_back(watch.cpu());
            wall_times.push_back(watch.wall());
          }
          std::sort(times.begin(), times.end());
          std::sort(wall_times.begin(), wall_times.end());
          const double nav_ms = times[times.size() / 2] * 1e3,
                       nav_wall_ms = wall_times[wall_times.size() / 2] * 1e3;
          const bool run_cgal = n <= (theta ? cgal_max_n : cgal_yao_max_n);
          std::string verdict = "(CGAL skipped)";
          char cgal_ms[32] = "-", cgal_wall[32] = "-", ratio[32] = "-";
          if (run_cgal) {
            double s[2] = {0.0, 0.0};
            using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
            const Edges theirs =
                theta ? cgal_edges<Epick, true>(pts, cones, s) : cgal_edges<Epick, false>(pts, cones, s);
            verdict = compare(ours, theirs);
            if (verdict != "equal") ++differences;
            std::snprintf(cgal_ms, sizeof cgal_ms, "%.1f", s[0] * 1e3);
            std::snprintf(cgal_wall, sizeof cgal_wall, "%.1f", s[1] * 1e3);
            std::snprintf(ratio, sizeof ratio, "%.0fx", s[0] * 1e3 / nav_ms);
          }
          std::printf("%-9s %7zu %3d %-5s %11.1f %9.1f %11s %11s %9s %8zu  %s\n",
                      dist == 0 ? "uniform" : "clustered", n, cones, theta ? "theta" : "yao", nav_ms,
                      nav_wall_ms, cgal_ms, cgal_wall, ratio, ours.size(), verdict.c_str());
          std::fflush(stdout);
        }
      }
    }
  }
  if (exact_check) differences += convention_check();
  std::printf("\n%s\n", differences == 0 ? "all compared edge sets equal" : "SOME EDGE SETS DIFFER");
  return differences == 0 ? 0 : 1;
}
