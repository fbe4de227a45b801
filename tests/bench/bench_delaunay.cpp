// bench_delaunay: Delaunay triangulation of uniform random points (time,
// bytes of the result, peak RSS), then Gabriel / RNG extraction and the
// clipped Voronoi DCEL from the same points.
//
//   bench_delaunay [--sizes 10000,100000,1000000] [--repeat R] [--csv]
//
// Sizes run in increasing order so that the process's peak RSS (VmHWM in
// /proc/self/status) after each row is that row's peak. Times are the best
// of R runs (R = 3 by default, 1 for sizes of a million and more), in
// thread CPU time.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "navcore/delaunay.h"

namespace {

/// CPU time of this thread in ms: on a shared machine wall time mostly
/// measures the neighbours (the algorithms are single-threaded).
double now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

/// Peak resident set size of the process so far, in bytes (0 if unknown).
std::size_t peak_rss_bytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  }
  return 0;
}

template <typename T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

std::size_t bytes(const navcore::Triangulation& t) {
  return bytes(t.points) + bytes(t.triangles) + bytes(t.twins) + bytes(t.hull) + bytes(t.constrained) +
         bytes(t.inside);
}

std::vector<navcore::Vec2> uniform(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1e6);
  std::vector<navcore::Vec2> p(n);
  for (auto& q : p) q = {u(rng), u(rng)};
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes = {10000, 100000, 1000000};
  int repeat = 3;
  bool csv = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      std::string item;
      while (std::getline(ss, item, ',')) sizes.push_back(std::stoull(item));
    } else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--csv")) {
      csv = true;
    } else {
      std::fprintf(stderr, "usage: %s [--sizes N,N,...] [--repeat R] [--csv]\n", argv[0]);
      return 2;
    }
  }
  std::sort(sizes.begin(), sizes.end());
  if (csv) {
    std::printf(
        "n,dt_ms,triangles,result_bytes,bytes_per_point,peak_rss_bytes,gabriel_ms,gabriel_edges,rng_ms,rng_"
        "edges,"
        "voronoi_ms\n");
  } else {
    std::printf(
        "| n | DT time (ms) | triangles | result (MB) | bytes/point | peak RSS (MB) | GG (ms) | GG edges | "
        "RNG (ms) | RNG edges | Voronoi (ms) |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  }
  for (std::size_t n : sizes) {
    const auto pts = uniform(n, 12345 + n);
    const int runs = n >= 1000000 ? 1 : repeat;
    double dt_ms = 1e300, gg_ms = 1e300, rng_ms = 1e300, vd_ms = 1e300;
    navcore::Triangulation tri;
    std::vector<navcore::PointIndexPair> gg, rng;
    for (int r = 0; r < runs; ++r) {
      navcore::Triangulation t;
      const double t0 = now_ms();
      const navcore::Status s = navcore::delaunay_triangulation(pts, &t);
      dt_ms = std::min(dt_ms, now_ms() - t0);
      if (!s) {
        std::fprintf(stderr, "error: %s\n", s.message.c_str());
        return 1;
      }
      tri = std::move(t);
    }
    const std::size_t rss = peak_rss_bytes();
    for (int r = 0; r < runs; ++r) {
      double t0 = now_ms();
      gg = navcore::gabriel_edges(tri);
      gg_ms = std::min(gg_ms, now_ms() - t0);
      t0 = now_ms();
      rng = navcore::rng_edges(tri);
      rng_ms = std::min(rng_ms, now_ms() - t0);
    }
    for (int r = 0; r < runs; ++r) {
      navcore::VoronoiDiagram vd;
      const double t0 = now_ms();
      if (!navcore::voronoi_diagram(pts, {}, &vd)) return 1;
      vd_ms = std::min(vd_ms, now_ms() - t0);
    }
    const std::size_t b = bytes(tri);
    if (csv) {
      std::printf("%zu,%.2f,%u,%zu,%.1f,%zu,%.2f,%zu,%.2f,%zu,%.2f\n", n, dt_ms, tri.triangle_count(), b,
                  double(b) / double(n), rss, gg_ms, gg.size(), rng_ms, rng.size(), vd_ms);
    } else {
      std::printf("| %zu | %.1f | %u | %.1f | %.1f | %.1f | %.1f | %zu | %.1f | %zu | %.1f |\n", n, dt_ms,
                  tri.triangle_count(), double(b) / 1e6, double(b) / double(n), double(rss) / 1e6, gg_ms,
                  gg.size(), rng_ms, rng.size(), vd_ms);
    }
    std::fflush(stdout);
  }
  return 0;
}
