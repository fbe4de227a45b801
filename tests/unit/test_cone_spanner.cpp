// Θ- and Yao-graphs of bare point sets: the sweep builders held exactly equal
// to brute-force twins (for each point and cone, scan every other point), the
// exact cone predicates checked against independent exact arithmetic, and the
// stretch bound checked by Dijkstra.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "cone_exact.h"
#include "navcore/cone_spanner.h"

namespace {

using navcore::GraphKind;
using navcore::kNoConeNeighbor;
using navcore::Vec2;
using navcore::detail::ConeFrame;
using navcore::detail::i128;
using navcore::detail::i64;
using navcore::detail::IPoint;
using Edges = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

const int kConeCounts[] = {2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 16, 24, 32};

// ---------------------------------------------------------------- brute force

/// The definition, literally: for each p and each q != p, put q in its cone
/// and keep the best by the kind's key. Works on the raw snapped coordinates
/// (no centring), so it also checks that the builder's translation is harmless.
std::vector<std::uint32_t> brute_neighbors(const std::vector<Vec2>& points, int cones, GraphKind kind) {
  const std::size_t n = points.size(), m = static_cast<std::size_t>(cones);
  std::vector<IPoint> pts(n);
  for (std::size_t i = 0; i < n; ++i) pts[i] = navcore::detail::to_fixed(points[i]);
  const ConeFrame frame(cones);
  std::vector<std::uint32_t> out(n * m, kNoConeNeighbor);
  for (std::size_t p = 0; p < n; ++p) {
    for (std::size_t q = 0; q < n; ++q) {
      if (q == p) continue;
      const int c = frame.cone_of(pts[q].x - pts[p].x, pts[q].y - pts[p].y);
      std::uint32_t& best = out[p * m + static_cast<std::size_t>(c)];
      bool better = best == kNoConeNeighbor;
      if (!better && kind == GraphKind::theta) {
        // Smaller projection onto the bisector; ties: smaller projection onto cw90(bisector).
        better = navcore::detail::compare_by(frame.bisector(c), frame.bisector_cw(c), pts[q], pts[best]) < 0;
      } else if (!better) {
        const i128 dq = navcore::detail::dist2(pts[p], pts[q]),
                   db = navcore::detail::dist2(pts[p], pts[best]);
        // Nearer; ties: first in the order of the cw boundary.
        better =
            dq < db || (dq == db && navcore::detail::compare_by(frame.boundary_normal(c), frame.boundary(c),
                                                                pts[q], pts[best]) < 0);
      }
      if (better) best = static_cast<std::uint32_t>(q);
    }
  }
  return out;
}

Edges edges_of(const std::vector<std::uint32_t>& nb, std::size_t n, int cones) {
  Edges e;
  const std::size_t m = static_cast<std::size_t>(cones);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t i = 0; i < m; ++i)
      if (const std::uint32_t q = nb[p * m + i]; q != kNoConeNeighbor)
        e.emplace_back(std::min<std::uint32_t>(static_cast<std::uint32_t>(p), q),
                       std::max<std::uint32_t>(static_cast<std::uint32_t>(p), q));
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

// ----------------------------------------------------------------- generators

std::vector<Vec2> uniform_points(std::mt19937_64& rng, std::size_t n, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  std::vector<Vec2> p(n);
  for (auto& v : p) v = {u(rng), u(rng)};
  return p;
}

std::vector<Vec2> clustered_points(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(-500, 500);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec2> centres(1 + n / 40);
  for (auto& c : centres) c = {u(rng), u(rng)};
  std::vector<Vec2> p(n);
  for (auto& v : p) {
    const Vec2 c = centres[rng() % centres.size()];
    const double spread = (rng() % 2 == 0) ? 0.01 : 3.0;
    v = {c.x + spread * g(rng), c.y + spread * g(rng)};
  }
  return p;
}

/// Distinct points of a small integer lattice: many collinear triples and
/// many directions exactly on 0°, 45°, 90°, ... boundaries and bisectors.
std::vector<Vec2> grid_points(std::mt19937_64& rng, std::size_t n, int side, double step) {
  std::vector<std::pair<int, int>> cells;
  for (int x = 0; x < side; ++x)
    for (int y = 0; y < side; ++y) cells.emplace_back(x, y);
  std::shuffle(cells.begin(), cells.end(), rng);
  cells.resize(std::min(n, cells.size()));
  std::vector<Vec2> p;
  for (auto [x, y] : cells) p.push_back({x * step - 3.0, y * step + 1.0});
  return p;
}

/// Points near one far corner of the coordinate range, tiny spread: the
/// double filters see large coordinates and small differences.
std::vector<Vec2> far_points(std::mt19937_64& rng, std::size_t n) {
  std::uniform_int_distribution<int> u(-40, 40);
  std::vector<Vec2> p;
  std::vector<std::pair<int, int>> seen;
  while (p.size() < n) {
    const int a = u(rng), b = u(rng);
    if (std::find(seen.begin(), seen.end(), std::make_pair(a, b)) != seen.end()) continue;
    seen.emplace_back(a, b);
    // Offsets of a few ulps (2^-23, the finest a double holds there) around
    // 999999999.5: exact boundary directions between huge coordinates.
    p.push_back({999999999.5 + a * 0x1p-23, -999999999.25 + b * 0x1p-23});
  }
  return p;
}

// ---------------------------------------------------------------- the checks

void expect_equal_to_brute(const std::vector<Vec2>& pts, int cones, const std::string& what) {
  for (GraphKind kind : {GraphKind::theta, GraphKind::yao}) {
    std::vector<std::uint32_t> fast;
    ASSERT_TRUE(navcore::cone_neighbors(pts, cones, kind, &fast)) << what;
    const std::vector<std::uint32_t> slow = brute_neighbors(pts, cones, kind);
    ASSERT_EQ(fast.size(), slow.size());
    const std::size_t m = static_cast<std::size_t>(cones);
    for (std::size_t j = 0; j < fast.size(); ++j) {
      ASSERT_EQ(fast[j], slow[j]) << what << (kind == GraphKind::theta ? " theta" : " yao") << " M=" << cones
                                  << " point " << j / m << " cone " << j % m;
    }
    Edges edges;
    if (kind == GraphKind::theta)
      ASSERT_TRUE(navcore::theta_graph_edges(pts, cones, &edges));
    else
      ASSERT_TRUE(navcore::yao_graph_edges(pts, cones, &edges));
    EXPECT_EQ(edges, edges_of(slow, pts.size(), cones)) << what << " M=" << cones;
  }
}

TEST(ConeSpanner, EqualsBruteForceUniform) {
  std::mt19937_64 rng(1);
  for (int cones : kConeCounts)
    for (int seed = 0; seed < 6; ++seed)
      expect_equal_to_brute(uniform_points(rng, 200, 100.0), cones, "uniform");
}

TEST(ConeSpanner, EqualsBruteForceClustered) {
  std::mt19937_64 rng(2);
  for (int cones : kConeCounts)
    for (int seed = 0; seed < 6; ++seed)
      expect_equal_to_brute(clustered_points(rng, 200), cones, "clustered");
}

TEST(ConeSpanner, EqualsBruteForceLarger) {
  // Deeper k-d trees and longer sorts than the small sets.
  std::mt19937_64 rng(9);
  expect_equal_to_brute(uniform_points(rng, 1500, 1000.0), 8, "uniform 1500");
  expect_equal_to_brute(clustered_points(rng, 1500), 12, "clustered 1500");
  expect_equal_to_brute(grid_points(rng, 1200, 40, 0.25), 9, "grid 1200");
}

TEST(ConeSpanner, EqualsBruteForceIntegerGrids) {
  std::mt19937_64 rng(3);
  for (int cones : kConeCounts) {
    expect_equal_to_brute(grid_points(rng, 144, 12, 1.0), cones, "full grid");
    expect_equal_to_brute(grid_points(rng, 120, 20, 0.5), cones, "sparse grid");
    expect_equal_to_brute(grid_points(rng, 60, 4, 2.0), cones, "tiny grid");
    // A line: every direction is 0° or 180°.
    std::vector<Vec2> line;
    for (int i = 0; i < 30; ++i) line.push_back({static_cast<double>((i * 7) % 30), 2.0});
    expect_equal_to_brute(line, cones, "horizontal line");
    std::vector<Vec2> diag;
    for (int i = 0; i < 30; ++i)
      diag.push_back({static_cast<double>((i * 11) % 30), static_cast<double>((i * 11) % 30)});
    expect_equal_to_brute(diag, cones, "diagonal line");
  }
}

TEST(ConeSpanner, EqualsBruteForceTinyAndExtreme) {
  std::mt19937_64 rng(4);
  for (int cones : kConeCounts) {
    for (std::size_t n = 0; n <= 6; ++n)
      for (int seed = 0; seed < 4; ++seed) {
        expect_equal_to_brute(uniform_points(rng, n, 10.0), cones, "tiny uniform");
        expect_equal_to_brute(grid_points(rng, n, 3, 1.0), cones, "tiny grid");
      }
    expect_equal_to_brute(far_points(rng, 100), cones, "far corner, finest grid");
    // The whole coordinate range: differences near 2^62 fixed-point units.
    std::vector<Vec2> corners = {{1e9, 1e9}, {-1e9, -1e9}, {1e9, -1e9}, {-1e9, 1e9},
                                 {0, 0},     {1e9, 0},     {0, -1e9},   {123456789.125, -987654321.5}};
    expect_equal_to_brute(corners, cones, "extreme coordinates");
  }
}

/// Points placed on every boundary ray and bisector from the origin (up to
/// rounding to the grid), at radii from 1 to 1e9: directions within about
/// 2^-60 rad of irrational boundaries, where the double filters give up and
/// the 256-bit path decides (the sign tests below cover that path directly).
TEST(ConeSpanner, EqualsBruteForceNearIrrationalBoundaries) {
  std::mt19937_64 rng(5);
  for (int cones : {3, 5, 6, 7, 8, 9, 12, 16, 24}) {
    const ConeFrame frame(cones);
    std::vector<Vec2> pts = {{0.0, 0.0}};
    // A point on each boundary ray, as close as the grid allows: (cos, sin) scaled to ~1e9.
    for (int i = 0; i < cones; ++i) {
      const double a = 2 * std::numbers::pi * i / cones;
      for (double r : {1e9 * 0.999, 7e8, 3.3e5, 1.0}) pts.push_back({r * std::cos(a), r * std::sin(a)});
      const double b = std::numbers::pi * (2 * i + 1) / cones;
      for (double r : {9e8, 1234.5}) pts.push_back({r * std::cos(b), r * std::sin(b)});
    }
    std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end(),
                          [](Vec2 a, Vec2 b) {
                            return navcore::detail::to_fixed(a) == navcore::detail::to_fixed(b);
                          }),
              pts.end());
    std::shuffle(pts.begin(), pts.end(), rng);
    expect_equal_to_brute(pts, cones, "near irrational boundaries");
  }
}

// ------------------------------------------------------- the exact predicates

/// Exact sign of a + b·√k for k not a square (int128: |a|, |b| < 2^62).
int sign_sqrt(i128 a, i128 b, i128 k) {
  const int sa = (a > 0) - (a < 0), sb = (b > 0) - (b < 0);
  if (sa == sb || sb == 0) return sa != 0 ? sa : sb;
  if (sa == 0) return sb;
  // Opposite signs: compare a² with k·b².
  const i128 a2 = a * a, kb2 = k * b * b;
  return a2 > kb2 ? sa : sb;
}

TEST(ConeExact, ConstantsMatchKnownValues) {
  // cos 60° = 1/2 and sin 30° = 1/2 exactly: the 256-bit constants must be within 2^20 ulp.
  const auto near_half = [](const std::uint64_t mag[4]) {
    const bool above = mag[3] == 0x8000000000000000ull && mag[2] == 0 && mag[1] == 0 && mag[0] < (1u << 20);
    const bool below =
        mag[3] == 0x7fffffffffffffffull && mag[2] == ~0ull && mag[1] == ~0ull && mag[0] > ~0ull - (1u << 20);
    return above || below;
  };
  const auto d60 = navcore::detail::make_cone_direction(6, 4);  // π·4/12
  EXPECT_FALSE(d60.exact);
  EXPECT_TRUE(near_half(d60.cmag));
  const auto d30 = navcore::detail::make_cone_direction(12, 4);  // π·4/24
  EXPECT_TRUE(near_half(d30.smag));
  const auto d150 = navcore::detail::make_cone_direction(12, 20);  // 150°
  EXPECT_TRUE(near_half(d150.smag));
  EXPECT_EQ(d150.csign, -1);
  for (int cones : {3, 5, 7, 9, 10, 12, 24, 32, 100, 4096}) {
    for (long k = 0; k < 4L * cones; k += (cones > 100 ? 97 : 1)) {
      const auto d = navcore::detail::make_cone_direction(cones, k);
      const long double a = std::numbers::pi_v<long double> * k / (2.0L * cones);
      EXPECT_NEAR(d.c, static_cast<double>(std::cos(a)), 1e-15) << cones << " " << k;
      EXPECT_NEAR(d.s, static_cast<double>(std::sin(a)), 1e-15) << cones << " " << k;
      const bool on45 = (2 * k) % cones == 0;
      EXPECT_EQ(d.exact, on45);
    }
  }
}

TEST(ConeExact, SignDotAgainstQuadraticIrrationals) {
  // 60° = (1/2, √3/2): sign(dx + dy·√3). 22.5° ∝ (1, √2 - 1): sign(dx - dy + dy·√2).
  const auto d60 = navcore::detail::make_cone_direction(6, 4);
  const auto d225 = navcore::detail::make_cone_direction(8, 2);
  std::mt19937_64 rng(6);
  // Convergents of √3 and √2 reach |a + b√k| ~ 1/b: the hardest inputs of this size.
  std::vector<std::pair<i64, i64>> hard3, hard2;
  {
    i128 p0 = 1, q0 = 0, p1 = 1, q1 = 1;  // √3 = [1; 1, 2, 1, 2, ...]
    for (int j = 0; j < 200 && p1 < (i128(1) << 61); ++j) {
      const i128 a = (j % 2 == 0) ? 1 : 2;
      const i128 p2 = a * p1 + p0, q2 = a * q1 + q0;
      hard3.emplace_back(static_cast<i64>(-p2), static_cast<i64>(q2));
      p0 = p1, q0 = q1, p1 = p2, q1 = q2;
    }
    i128 r0 = 1, s0 = 0, r1 = 1, s1 = 1;  // √2 = [1; 2, 2, ...]
    while (r1 < (i128(1) << 61)) {
      const i128 r2 = 2 * r1 + r0, s2 = 2 * s1 + s0;
      hard2.emplace_back(static_cast<i64>(r2), static_cast<i64>(s2));
      r0 = r1, s0 = s1, r1 = r2, s1 = s2;
    }
  }
  for (auto [a, b] : hard3) {
    for (i64 da : {-1, 0, 1}) {
      const i64 dx = a + da, dy = b;
      EXPECT_EQ(navcore::detail::sign_dot(d60, dx, dy), sign_sqrt(dx, dy, 3)) << dx << " " << dy;
      EXPECT_EQ(navcore::detail::sign_dot(d60, -dx, -dy), -sign_sqrt(dx, dy, 3));
      EXPECT_EQ(navcore::detail::precise_sign_dot(d60, dx, dy), sign_sqrt(dx, dy, 3));
    }
  }
  for (auto [r, s] : hard2) {
    // r/s ≈ √2: a direction (dx, dy) with dx - dy + dy·√2 ≈ 0 has dx = dy·(1 - √2): dy = s, dx = s - r.
    for (i64 da : {-1, 0, 1}) {
      const i64 dx = s - r + da, dy = s;
      EXPECT_EQ(navcore::detail::sign_dot(d225, dx, dy), sign_sqrt(dx - dy, dy, 2)) << dx << " " << dy;
      EXPECT_EQ(navcore::detail::precise_sign_dot(d225, dx, dy), sign_sqrt(dx - dy, dy, 2));
    }
  }
  std::uniform_int_distribution<i64> big(-(i64(1) << 62) + 1, (i64(1) << 62) - 1);
  for (int j = 0; j < 20000; ++j) {
    const i64 dx = big(rng) >> (rng() % 62), dy = big(rng) >> (rng() % 62);
    EXPECT_EQ(navcore::detail::sign_dot(d60, dx, dy), sign_sqrt(dx, dy, 3));
    EXPECT_EQ(navcore::detail::precise_sign_dot(d60, dx, dy), sign_sqrt(dx, dy, 3));
    EXPECT_EQ(navcore::detail::sign_dot(d225, dx, dy), sign_sqrt(static_cast<i128>(dx) - dy, dy, 2));
    EXPECT_EQ(navcore::detail::precise_sign_dot(d225, dx, dy), sign_sqrt(static_cast<i128>(dx) - dy, dy, 2));
  }
}

TEST(ConeExact, ConeOfBoundaries) {
  using navcore::cone_of;
  const Vec2 o{0.5, -0.25};
  const auto at = [&](double dx, double dy) { return Vec2{o.x + dx, o.y + dy}; };
  // The cw boundary belongs to the cone; the ccw boundary to the next one.
  EXPECT_EQ(cone_of(o, at(1, 0), 4), 0);
  EXPECT_EQ(cone_of(o, at(0, 1), 4), 1);
  EXPECT_EQ(cone_of(o, at(-1, 0), 4), 2);
  EXPECT_EQ(cone_of(o, at(0, -1), 4), 3);
  EXPECT_EQ(cone_of(o, at(1, 1), 4), 0);
  EXPECT_EQ(cone_of(o, at(1, 1), 8), 1);
  EXPECT_EQ(cone_of(o, at(1, -1), 8), 7);
  EXPECT_EQ(cone_of(o, at(-1, -1), 8), 5);
  EXPECT_EQ(cone_of(o, at(1, 0), 2), 0);
  EXPECT_EQ(cone_of(o, at(-1, 0), 2), 1);
  EXPECT_EQ(cone_of(o, at(0, 1), 2), 0);
  EXPECT_EQ(cone_of(o, at(0, -1), 2), 1);
  EXPECT_EQ(cone_of(o, at(1, -0x1p-31), 2), 1);  // one grid step below the axis
  EXPECT_EQ(cone_of(o, at(-1, 0), 3), 1);
  EXPECT_EQ(cone_of(o, at(0, -1), 12), 9);
  EXPECT_EQ(cone_of(o, at(0, 1), 6), 1);
  EXPECT_EQ(cone_of(o, o, 4), -1);
  EXPECT_EQ(cone_of(o, at(1e-12, 0), 4), -1);  // same point after snapping
  EXPECT_EQ(cone_of(o, at(1, 0), 1), -1);
  EXPECT_EQ(cone_of(o, {std::nan(""), 0}, 4), -1);
  // Away from boundaries, the angle decides.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int cones : kConeCounts)
    for (int j = 0; j < 2000; ++j) {
      const Vec2 q{u(rng), u(rng)};
      double a = std::atan2(q.y, q.x);
      if (a < 0) a += 2 * std::numbers::pi;
      const double f = a / (2 * std::numbers::pi) * cones;
      if (std::fabs(f - std::round(f)) < 1e-9) continue;
      EXPECT_EQ(cone_of({0, 0}, q, cones), static_cast<int>(std::floor(f)) % cones);
    }
}

// ------------------------------------------------------------------ stretch

std::vector<double> dijkstra(const std::vector<Vec2>& pts, const Edges& edges, std::size_t source) {
  std::vector<std::vector<std::pair<std::uint32_t, double>>> adj(pts.size());
  for (auto [a, b] : edges) {
    const double w = navcore::distance(pts[a], pts[b]);
    adj[a].emplace_back(b, w);
    adj[b].emplace_back(a, w);
  }
  std::vector<double> dist(pts.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[source] = 0;
  heap.emplace(0.0, static_cast<std::uint32_t>(source));
  while (!heap.empty()) {
    auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[v]) continue;
    for (auto [w, len] : adj[v])
      if (d + len < dist[w]) dist[w] = d + len, heap.emplace(d + len, w);
  }
  return dist;
}

TEST(ConeSpanner, StretchWithinBound) {
  std::mt19937_64 rng(8);
  for (int cones : {7, 8, 9, 10, 12, 16, 24, 32}) {
    const double bound = navcore::spanner_stretch_bound(cones);
    ASSERT_TRUE(std::isfinite(bound));
    for (int gen = 0; gen < 3; ++gen) {
      const std::vector<Vec2> pts = gen == 0   ? uniform_points(rng, 400, 100.0)
                                    : gen == 1 ? clustered_points(rng, 400)
                                               : grid_points(rng, 300, 20, 1.0);
      for (bool theta : {true, false}) {
        Edges edges;
        ASSERT_TRUE(theta ? navcore::theta_graph_edges(pts, cones, &edges)
                          : navcore::yao_graph_edges(pts, cones, &edges));
        EXPECT_LE(edges.size(), pts.size() * static_cast<std::size_t>(cones));
        double worst = 1.0;
        for (int s = 0; s < 12; ++s) {
          const std::size_t src = rng() % pts.size();
          const std::vector<double> d = dijkstra(pts, edges, src);
          for (std::size_t t = 0; t < pts.size(); ++t) {
            if (t == src) continue;
            const double e = navcore::distance(pts[src], pts[t]);
            ASSERT_TRUE(std::isfinite(d[t])) << "disconnected, M=" << cones;
            worst = std::max(worst, d[t] / e);
          }
        }
        EXPECT_LE(worst, bound * (1 + 1e-9)) << (theta ? "theta" : "yao") << " M=" << cones << " gen " << gen;
      }
    }
  }
  EXPECT_TRUE(std::isinf(navcore::spanner_stretch_bound(6)));
  EXPECT_TRUE(std::isinf(navcore::spanner_stretch_bound(2)));
  EXPECT_NEAR(navcore::spanner_stretch_bound(8), 1.0 / (1.0 - 2.0 * std::sin(std::numbers::pi / 8)), 1e-15);
}

// ------------------------------------------------------------------ errors

TEST(ConeSpanner, InputErrors) {
  Edges edges = {{7, 8}};
  const std::vector<Vec2> ok = {{0, 0}, {1, 0}, {0, 1}};
  auto s = navcore::theta_graph_edges(ok, 1, &edges);
  EXPECT_EQ(s.code, navcore::StatusCode::invalid_input);
  EXPECT_NE(s.message.find("cones"), std::string::npos);
  EXPECT_EQ(edges, (Edges{{7, 8}}));  // untouched on error
  EXPECT_FALSE(navcore::yao_graph_edges(ok, navcore::kMaxCones + 1, &edges));
  EXPECT_FALSE(navcore::theta_graph_edges(ok, 4, nullptr));
  std::vector<std::uint32_t> nb;
  EXPECT_FALSE(navcore::cone_neighbors(ok, 4, GraphKind::visibility, &nb));

  s = navcore::theta_graph_edges(std::vector<Vec2>{{0, 0}, {1, std::nan("")}}, 4, &edges);
  EXPECT_EQ(s.code, navcore::StatusCode::invalid_input);
  EXPECT_NE(s.message.find("point 1"), std::string::npos) << s.message;
  s = navcore::yao_graph_edges(std::vector<Vec2>{{0, 0}, {1, 2}, {2e9, 0}}, 4, &edges);
  EXPECT_NE(s.message.find("point 2"), std::string::npos) << s.message;
  s = navcore::yao_graph_edges(std::vector<Vec2>{{0, std::numeric_limits<double>::infinity()}}, 4, &edges);
  EXPECT_NE(s.message.find("point 0"), std::string::npos) << s.message;

  s = navcore::theta_graph_edges(std::vector<Vec2>{{0, 0}, {1, 2}, {3, 3}, {1, 2}}, 4, &edges);
  EXPECT_EQ(s.code, navcore::StatusCode::invalid_input);
  EXPECT_NE(s.message.find("points 1 and 3"), std::string::npos) << s.message;
  // Distinct doubles that snap to one grid point are duplicates too.
  s = navcore::theta_graph_edges(std::vector<Vec2>{{5, 5}, {1, 1}, {1 + 1e-12, 1}}, 4, &edges);
  EXPECT_NE(s.message.find("points 1 and 2"), std::string::npos) << s.message;
}

TEST(ConeSpanner, SmallCasesByHand) {
  Edges edges;
  ASSERT_TRUE(navcore::theta_graph_edges(std::vector<Vec2>{}, 4, &edges));
  EXPECT_TRUE(edges.empty());
  ASSERT_TRUE(navcore::theta_graph_edges(std::vector<Vec2>{{1, 1}}, 4, &edges));
  EXPECT_TRUE(edges.empty());
  // Square corners, M = 4: from (0,0) cone 0 = [0°, 90°) holds (1,0) and (1,1);
  // the bisector projections are 1/√2 and √2, so Θ takes (1,0).
  const std::vector<Vec2> sq = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<std::uint32_t> nb;
  ASSERT_TRUE(navcore::cone_neighbors(sq, 4, GraphKind::theta, &nb));
  EXPECT_EQ(nb[0 * 4 + 0], 1u);
  EXPECT_EQ(nb[0 * 4 + 1], 3u);  // (0,1) is on 90°: cone 1's cw boundary
  EXPECT_EQ(nb[0 * 4 + 2], kNoConeNeighbor);
  // Θ tie: from (0,0), M = 4, cone 0 (bisector 45°) holds (2,0) and (1,1), both
  // with projection √2; CGAL's tie-break takes the counter-clockwise one, (1,1).
  ASSERT_TRUE(navcore::cone_neighbors(std::vector<Vec2>{{0, 0}, {2, 0}, {1, 1}}, 4, GraphKind::theta, &nb));
  EXPECT_EQ(nb[0], 2u);
  // Yao tie: (0,2) and (2,0) are both in cone 0 of M = 2 at distance 2 from the
  // origin; the first in the cw boundary's order (smaller cross(u, q)), (2,0), wins.
  ASSERT_TRUE(navcore::cone_neighbors(std::vector<Vec2>{{0, 0}, {0, 2}, {2, 0}}, 2, GraphKind::yao, &nb));
  EXPECT_EQ(nb[0], 2u);
  ASSERT_TRUE(navcore::yao_graph_edges(sq, 4, &edges));
  EXPECT_EQ(edges, (Edges{{0, 1}, {0, 3}, {1, 2}, {2, 3}}));
}

}  // namespace
