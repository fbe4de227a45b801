// Delaunay triangulation, Gabriel graph, RNG, Voronoi DCEL, constrained
// Delaunay triangulation and point location: property tests on random,
// clustered, integer-grid (collinear), circle (cocircular) and tiny inputs,
// with the O(n^3) definitions of GG and RNG as references.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "navcore/delaunay.h"
#include "robust_predicates.h"

namespace {

using navcore::next_half_edge;
using navcore::PointIndexPair;
using navcore::prev_half_edge;
using navcore::Status;
using navcore::StatusCode;
using navcore::Triangulation;
using navcore::Vec2;
using navcore::detail::compare_distance;
using navcore::detail::diametral_sign;
using navcore::detail::incircle;
using navcore::detail::orient2d;
constexpr std::uint32_t kNone = navcore::kNoIndex;

// ---------------------------------------------------------------------------
// Point sets

std::vector<Vec2> uniform(std::size_t n, std::uint64_t seed, double scale = 1000.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<Vec2> p(n);
  for (auto& q : p) q = {u(rng), u(rng)};
  return p;
}

std::vector<Vec2> clustered(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec2> centres(6);
  for (auto& c : centres) c = {u(rng), u(rng)};
  std::vector<Vec2> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 c = centres[i % centres.size()];
    const double s = (i % 3 == 0) ? 0.01 : 5.0;  // very tight and looser clusters
    p[i] = {c.x + s * g(rng), c.y + s * g(rng)};
  }
  return p;
}

std::vector<Vec2> grid(int w, int h) {
  std::vector<Vec2> p;
  for (int i = 0; i < w; ++i) {
    for (int j = 0; j < h; ++j) p.push_back({double(i), double(j)});
  }
  return p;
}

/// Exactly cocircular integer points (radius 65 has many lattice points) plus
/// the centre, and rounded points on another circle.
std::vector<Vec2> circle_exact() {
  std::vector<Vec2> p;
  const int r2 = 65 * 65;
  for (int x = -65; x <= 65; ++x) {
    for (int y = -65; y <= 65; ++y) {
      if (x * x + y * y == r2) p.push_back({double(x), double(y)});
    }
  }
  p.push_back({0.0, 0.0});
  return p;
}

std::vector<Vec2> circle_rounded(std::size_t n) {
  std::vector<Vec2> p;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 6.283185307179586 * double(i) / double(n);
    p.push_back({3.0 + 100.0 * std::cos(t), -2.0 + 100.0 * std::sin(t)});
  }
  return p;
}

std::vector<Vec2> collinear(std::size_t n) {
  std::vector<Vec2> p;
  for (std::size_t i = 0; i < n; ++i) {
    const double k = double((i * 7919) % n);  // shuffled along the line
    p.push_back({1.5 + 3.0 * k, -2.0 + 1.0 * k});
  }
  return p;
}

struct NamedSet {
  std::string name;
  std::vector<Vec2> points;
};

std::vector<NamedSet> property_sets() {
  return {{"uniform", uniform(700, 11)},
          {"clustered", clustered(700, 12)},
          {"grid", grid(20, 17)},
          {"circle_exact", circle_exact()},
          {"circle_rounded", circle_rounded(256)},
          {"collinear", collinear(40)},
          {"tiny0", {}},
          {"tiny1", {{1, 2}}},
          {"tiny2", {{1, 2}, {3, -1}}},
          {"tiny3", {{0, 0}, {1, 0}, {0, 1}}},
          {"tiny3_collinear", {{0, 0}, {2, 2}, {1, 1}}},
          {"square", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}}};
}

// ---------------------------------------------------------------------------
// Structural checks

void check_structure(const Triangulation& t) {
  const auto& P = t.points;
  const std::uint32_t n = static_cast<std::uint32_t>(P.size());
  ASSERT_EQ(t.twins.size(), t.triangles.size());
  std::vector<int> used(n, 0);
  for (std::uint32_t h = 0; h < t.triangles.size(); ++h) {
    const std::uint32_t a = t.triangles[h], b = t.triangles[next_half_edge(h)];
    used[a] = 1;
    if (h % 3 == 0) {
      ASSERT_EQ(orient2d(P[a], P[b], P[t.triangles[h + 2]]), 1) << "triangle " << h / 3;
    }
    const std::uint32_t g = t.twins[h];
    if (g == kNone) continue;
    ASSERT_EQ(t.twins[g], h);
    ASSERT_EQ(t.triangles[g], b);
    ASSERT_EQ(t.triangles[next_half_edge(g)], a);
  }
  if (t.triangles.empty()) {
    ASSERT_EQ(t.hull.size(), n);  // the collinear path holds every point
    return;
  }
  // Every point is a vertex, and the triangle count matches Euler's formula
  // for a triangulated convex polygon with h boundary vertices: 2n - h - 2.
  for (std::uint32_t i = 0; i < n; ++i) ASSERT_TRUE(used[i]) << "point " << i << " missing";
  std::size_t boundary = 0;
  for (std::uint32_t g : t.twins) boundary += g == kNone;
  ASSERT_EQ(boundary, t.hull.size());
  ASSERT_EQ(t.triangle_count(), 2 * n - t.hull.size() - 2);
  // The hull is convex, counter-clockwise (collinear points allowed).
  for (std::size_t k = 0; k < t.hull.size(); ++k) {
    const Vec2 a = P[t.hull[k]], b = P[t.hull[(k + 1) % t.hull.size()]],
               c = P[t.hull[(k + 2) % t.hull.size()]];
    ASSERT_GE(orient2d(a, b, c), 0);
  }
}

void check_empty_circumcircles(const Triangulation& t) {
  const auto& P = t.points;
  for (std::uint32_t k = 0; k < t.triangle_count(); ++k) {
    const Vec2 a = P[t.triangles[3 * k]], b = P[t.triangles[3 * k + 1]], c = P[t.triangles[3 * k + 2]];
    for (const Vec2& q : P) ASSERT_LE(incircle(a, b, c, q), 0) << "triangle " << k;
  }
}

double min_angle(Vec2 a, Vec2 b, Vec2 c) {
  auto ang = [](Vec2 p, Vec2 q, Vec2 r) {
    const Vec2 u = q - p, v = r - p;
    return std::atan2(std::fabs(navcore::cross(u, v)), navcore::dot(u, v));
  };
  return std::min({ang(a, b, c), ang(b, c, a), ang(c, a, b)});
}

double global_min_angle(const Triangulation& t) {
  double m = 10.0;
  for (std::uint32_t k = 0; k < t.triangle_count(); ++k) {
    m = std::min(m, min_angle(t.points[t.triangles[3 * k]], t.points[t.triangles[3 * k + 1]],
                              t.points[t.triangles[3 * k + 2]]));
  }
  return m;
}

/// Flips the edge of half-edge h in a public triangulation when its
/// quadrilateral is strictly convex; returns false otherwise.
bool flip(Triangulation& t, std::uint32_t h) {
  const std::uint32_t g = t.twins[h];
  if (g == kNone) return false;
  auto& T = t.triangles;
  const std::uint32_t a = T[h], b = T[next_half_edge(h)], c = T[prev_half_edge(h)], d = T[prev_half_edge(g)];
  const auto& P = t.points;
  if (orient2d(P[d], P[c], P[a]) * orient2d(P[d], P[c], P[b]) >= 0) return false;
  const std::uint32_t e_bc = t.twins[next_half_edge(h)], e_ca = t.twins[prev_half_edge(h)];
  const std::uint32_t e_ad = t.twins[next_half_edge(g)], e_db = t.twins[prev_half_edge(g)];
  const std::uint32_t t1 = h / 3, t2 = g / 3;
  auto link = [&](std::uint32_t x, std::uint32_t y) {
    t.twins[x] = y;
    if (y != kNone) t.twins[y] = x;
  };
  T[3 * t1] = c, T[3 * t1 + 1] = a, T[3 * t1 + 2] = d;
  T[3 * t2] = d, T[3 * t2 + 1] = b, T[3 * t2 + 2] = c;
  link(3 * t1, e_ca);
  link(3 * t1 + 1, e_ad);
  link(3 * t2, e_db);
  link(3 * t2 + 1, e_bc);
  link(3 * t1 + 2, 3 * t2 + 2);
  return true;
}

// ---------------------------------------------------------------------------
// Brute-force references (the O(n^3) definitions)

std::vector<PointIndexPair> brute_gabriel(const std::vector<Vec2>& P) {
  std::vector<PointIndexPair> out;
  for (std::uint32_t i = 0; i < P.size(); ++i) {
    for (std::uint32_t j = i + 1; j < P.size(); ++j) {
      bool ok = true;
      for (std::uint32_t k = 0; k < P.size() && ok; ++k) {
        if (k != i && k != j && diametral_sign(P[i], P[j], P[k]) <= 0) ok = false;
      }
      if (ok) out.emplace_back(i, j);
    }
  }
  return out;
}

std::vector<PointIndexPair> brute_rng(const std::vector<Vec2>& P) {
  std::vector<PointIndexPair> out;
  for (std::uint32_t i = 0; i < P.size(); ++i) {
    for (std::uint32_t j = i + 1; j < P.size(); ++j) {
      bool ok = true;
      for (std::uint32_t k = 0; k < P.size() && ok; ++k) {
        if (k != i && k != j && compare_distance(P[k], P[i], P[i], P[j]) < 0 &&
            compare_distance(P[k], P[j], P[i], P[j]) < 0) {
          ok = false;
        }
      }
      if (ok) out.emplace_back(i, j);
    }
  }
  return out;
}

bool subset(const std::vector<PointIndexPair>& a, const std::vector<PointIndexPair>& b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

void check_sorted_unique(const std::vector<PointIndexPair>& e) {
  for (std::size_t k = 0; k < e.size(); ++k) {
    ASSERT_LT(e[k].first, e[k].second);
    if (k > 0) {
      ASSERT_LT(e[k - 1], e[k]);
    }
  }
}

// ---------------------------------------------------------------------------
// Delaunay triangulation

TEST(Delaunay, PropertiesOnAllPointSets) {
  for (const auto& set : property_sets()) {
    SCOPED_TRACE(set.name);
    Triangulation t;
    ASSERT_TRUE(navcore::delaunay_triangulation(set.points, &t).is_ok());
    check_structure(t);
    check_empty_circumcircles(t);
    const auto edges = navcore::triangulation_edges(t);
    check_sorted_unique(edges);
    if (set.points.size() >= 2) {
      ASSERT_GE(edges.size(), set.points.size() - 1);  // connected
    }
  }
}

TEST(Delaunay, CollinearAndTinyCases) {
  std::vector<PointIndexPair> e;
  ASSERT_TRUE(navcore::delaunay_edges(std::vector<Vec2>{}, &e).is_ok());
  EXPECT_TRUE(e.empty());
  ASSERT_TRUE(navcore::delaunay_edges(std::vector<Vec2>{{1, 1}}, &e).is_ok());
  EXPECT_TRUE(e.empty());
  ASSERT_TRUE(navcore::delaunay_edges(std::vector<Vec2>{{0, 0}, {2, 2}, {1, 1}, {-1, -1}}, &e).is_ok());
  EXPECT_EQ(e, (std::vector<PointIndexPair>{{0, 2}, {0, 3}, {1, 2}}));
  ASSERT_TRUE(navcore::delaunay_edges(std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}}, &e).is_ok());
  EXPECT_EQ(e, (std::vector<PointIndexPair>{{0, 1}, {0, 2}, {1, 2}}));
  // Collinear points plus one off the line: a fan, no flat triangle.
  std::vector<Vec2> fan;
  for (int i = 0; i < 10; ++i) fan.push_back({double(i), 0.0});
  fan.push_back({4.5, 3.0});
  Triangulation t;
  ASSERT_TRUE(navcore::delaunay_triangulation(fan, &t).is_ok());
  check_structure(t);
  check_empty_circumcircles(t);
  EXPECT_EQ(t.triangle_count(), 9u);
}

TEST(Delaunay, DuplicatesAndBadInputAreErrors) {
  std::vector<PointIndexPair> e;
  Status s = navcore::delaunay_edges(std::vector<Vec2>{{0, 0}, {1, 2}, {3, 3}, {1, 2}}, &e);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  EXPECT_NE(s.message.find("points 1 and 3"), std::string::npos) << s.message;
  s = navcore::delaunay_edges(std::vector<Vec2>{{0, 0}, {0.0, -0.0}}, &e);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  s = navcore::delaunay_edges(std::vector<Vec2>{{0, 0}, {NAN, 1}}, &e);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  EXPECT_NE(s.message.find("point 1"), std::string::npos);
  s = navcore::delaunay_edges(std::vector<Vec2>{{0, 0}, {2e9, 1}}, &e);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  EXPECT_EQ(navcore::delaunay_edges(std::vector<Vec2>{{0, 0}}, nullptr).code, StatusCode::invalid_input);
}

TEST(Delaunay, MaxMinAngleAgainstFlips) {
  for (const auto& set : property_sets()) {
    SCOPED_TRACE(set.name);
    Triangulation t;
    ASSERT_TRUE(navcore::delaunay_triangulation(set.points, &t).is_ok());
    if (t.triangles.empty()) continue;
    // Locally: flipping any flippable edge never raises the smaller of the
    // two triangles' minimum angles (Lawson; ties only for cocircular quads).
    for (std::uint32_t h = 0; h < t.triangles.size(); ++h) {
      const std::uint32_t g = t.twins[h];
      if (g == kNone || g < h) continue;
      const auto& T = t.triangles;
      const auto& P = t.points;
      const std::uint32_t a = T[h], b = T[next_half_edge(h)], c = T[prev_half_edge(h)],
                          d = T[prev_half_edge(g)];
      if (orient2d(P[d], P[c], P[a]) * orient2d(P[d], P[c], P[b]) >= 0) continue;
      const double before = std::min(min_angle(P[a], P[b], P[c]), min_angle(P[b], P[a], P[d]));
      const double after = std::min(min_angle(P[c], P[a], P[d]), min_angle(P[d], P[b], P[c]));
      ASSERT_LE(after, before + 1e-12) << "edge " << a << "-" << b;
    }
    // Globally: random flip sequences never beat the Delaunay minimum angle.
    const double best = global_min_angle(t);
    std::mt19937_64 rng(7);
    Triangulation work = t;
    for (int step = 0; step < 300; ++step) {
      flip(work, static_cast<std::uint32_t>(rng() % work.triangles.size()));
      ASSERT_LE(global_min_angle(work), best + 1e-12);
    }
  }
}

TEST(Delaunay, Deterministic) {
  const auto pts = clustered(3000, 99);
  Triangulation a, b;
  ASSERT_TRUE(navcore::delaunay_triangulation(pts, &a).is_ok());
  ASSERT_TRUE(navcore::delaunay_triangulation(pts, &b).is_ok());
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.twins, b.twins);
}

TEST(Delaunay, LargeUniformIsValid) {
  const auto pts = uniform(50000, 5);
  Triangulation t;
  ASSERT_TRUE(navcore::delaunay_triangulation(pts, &t).is_ok());
  check_structure(t);
  // Local Delaunay property of every edge (equivalent to the global one).
  for (std::uint32_t h = 0; h < t.triangles.size(); ++h) {
    const std::uint32_t g = t.twins[h];
    if (g == kNone) continue;
    const auto& T = t.triangles;
    ASSERT_LE(
        incircle(pts[T[h]], pts[T[next_half_edge(h)]], pts[T[prev_half_edge(h)]], pts[T[prev_half_edge(g)]]),
        0);
  }
}

// ---------------------------------------------------------------------------
// Gabriel graph and RNG

TEST(ProximityGraphs, MatchBruteForceAndNest) {
  std::vector<NamedSet> sets = {
      {"uniform", uniform(160, 21)},
      {"clustered", clustered(160, 22)},
      {"grid", grid(12, 11)},
      {"circle_exact", circle_exact()},
      {"circle_rounded", circle_rounded(96)},
      {"collinear", collinear(25)},
      {"tiny2", {{0, 0}, {1, 1}}},
      {"tiny3", {{0, 0}, {4, 0}, {2, 1}}},
      {"square", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}},
      // The lune of 0-1 holds only point 2, which is
      // a Delaunay neighbour of neither: a search over
      // the endpoints' neighbours alone would miss it.
      {"hidden_lune", {{0, 0}, {1, 0}, {0.5, 0.8}, {-0.001, 0.04}, {1.0, 0.5}, {1.001, 0.04}, {0.0, 0.5}}}};
  for (const auto& set : sets) {
    SCOPED_TRACE(set.name);
    std::vector<PointIndexPair> dt, gg, rng;
    ASSERT_TRUE(navcore::delaunay_edges(set.points, &dt).is_ok());
    ASSERT_TRUE(navcore::gabriel_edges(set.points, &gg).is_ok());
    ASSERT_TRUE(navcore::rng_edges(set.points, &rng).is_ok());
    check_sorted_unique(gg);
    check_sorted_unique(rng);
    EXPECT_EQ(gg, brute_gabriel(set.points));
    EXPECT_EQ(rng, brute_rng(set.points));
    EXPECT_TRUE(subset(rng, gg));
    EXPECT_TRUE(subset(gg, dt));
  }
}

TEST(ProximityGraphs, NestOnLargerSets) {
  for (const auto& pts : {uniform(20000, 31), clustered(20000, 32), grid(100, 90)}) {
    Triangulation t;
    ASSERT_TRUE(navcore::delaunay_triangulation(pts, &t).is_ok());
    const auto dt = navcore::triangulation_edges(t);
    const auto gg = navcore::gabriel_edges(t);
    const auto rng = navcore::rng_edges(t);
    EXPECT_TRUE(subset(rng, gg));
    EXPECT_TRUE(subset(gg, dt));
    // The RNG contains a minimum spanning tree, so it is connected.
    EXPECT_GE(rng.size(), pts.size() - 1);
  }
}

// ---------------------------------------------------------------------------
// Voronoi diagram

void check_voronoi(const std::vector<Vec2>& sites, const navcore::VoronoiDiagram& vd) {
  const std::size_t n = sites.size();
  const auto& H = vd.half_edges;
  ASSERT_EQ(vd.outer_face, n);
  ASSERT_EQ(vd.face_half_edge.size(), n + 1);
  ASSERT_EQ(H.size() % 2, 0u);
  for (std::uint32_t h = 0; h < H.size(); ++h) {
    ASSERT_EQ(H[H[h].twin].twin, h);
    ASSERT_NE(H[h].twin, h);
    ASSERT_EQ(H[H[h].next].prev, h);
    ASSERT_EQ(H[H[h].next].face, H[h].face);
    ASSERT_EQ(H[H[h].next].origin, H[H[h].twin].origin) << "next must start where h ends";
    ASSERT_EQ(H[h].on_box, H[H[h].twin].on_box);
    ASSERT_EQ(H[h].on_box, H[h].face == vd.outer_face || H[H[h].twin].face == vd.outer_face);
  }
  // One cycle per face, covering every half-edge.
  std::vector<int> seen(H.size(), 0);
  for (std::uint32_t f = 0; f <= n; ++f) {
    const std::uint32_t start = vd.face_half_edge[f];
    ASSERT_NE(start, kNone) << "face " << f;
    std::uint32_t h = start;
    std::vector<Vec2> poly;
    do {
      ASSERT_EQ(H[h].face, f);
      ASSERT_FALSE(seen[h]);
      seen[h] = 1;
      poly.push_back(vd.vertices[H[h].origin]);
      h = H[h].next;
    } while (h != start);
    if (f == n) continue;
    // The cell is a convex polygon around its site, counter-clockwise
    // (rounded vertices: a relative tolerance on the turns).
    double area = 0.0;
    for (std::size_t k = 0; k < poly.size(); ++k)
      area += navcore::cross(poly[k], poly[(k + 1) % poly.size()]);
    ASSERT_GT(area, 0.0) << "cell " << f;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
      const double scale = navcore::length(b - a) * navcore::length(sites[f] - a) + 1e-300;
      ASSERT_GE(navcore::cross(b - a, sites[f] - a) / scale, -1e-9) << "site outside its cell " << f;
    }
  }
  for (int s : seen) ASSERT_TRUE(s);
  // Bisector half-edges: both ends equidistant from the two sites.
  for (std::uint32_t h = 0; h < H.size(); ++h) {
    if (H[h].on_box) continue;
    const Vec2 p = vd.vertices[H[h].origin];
    const double da = navcore::distance(p, sites[H[h].face]),
                 db = navcore::distance(p, sites[H[H[h].twin].face]);
    ASSERT_NEAR(da, db, 1e-7 * (1.0 + da));
  }
  // Euler's formula on the clipped DCEL: V - E + F = 2, F = cells + outer face.
  const long long V = static_cast<long long>(vd.vertices.size()), E = static_cast<long long>(H.size() / 2);
  ASSERT_EQ(V - E + static_cast<long long>(n + 1), 2);
}

TEST(Voronoi, DcelInvariantsAndEuler) {
  for (const auto& set : property_sets()) {
    if (set.points.empty()) continue;
    SCOPED_TRACE(set.name);
    navcore::VoronoiDiagram vd;
    ASSERT_TRUE(navcore::voronoi_diagram(set.points, {}, &vd).is_ok());
    check_voronoi(set.points, vd);
  }
}

TEST(Voronoi, CocircularSitesShareOneVertex) {
  const std::vector<Vec2> sq = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  navcore::VoronoiDiagram vd;
  ASSERT_TRUE(navcore::voronoi_diagram(sq, {}, &vd).is_ok());
  check_voronoi(sq, vd);
  // One degree-4 vertex at the centre, 4 cut points, 4 corners.
  EXPECT_EQ(vd.vertices.size(), 9u);
  EXPECT_EQ(std::count(vd.vertices.begin(), vd.vertices.end(), Vec2{1, 1}), 1);
}

TEST(Voronoi, TightAndGivenBoxes) {
  // A box that cuts through Voronoi vertices and edges, random sets.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto pts = uniform(300, 100 + seed, 10.0);
    navcore::VoronoiOptions opt;
    opt.box = navcore::AxisBox{{-10.001, -10.001}, {10.001, 10.001}};
    navcore::VoronoiDiagram vd;
    ASSERT_TRUE(navcore::voronoi_diagram(pts, opt, &vd).is_ok());
    check_voronoi(pts, vd);
  }
  navcore::VoronoiOptions bad;
  bad.box = navcore::AxisBox{{0, 0}, {1, 1}};
  navcore::VoronoiDiagram vd;
  EXPECT_EQ(navcore::voronoi_diagram(std::vector<Vec2>{{0.5, 0.5}, {2, 2}}, bad, &vd).code,
            StatusCode::invalid_input);
  const auto big = clustered(5000, 8);
  ASSERT_TRUE(navcore::voronoi_diagram(big, {}, &vd).is_ok());
  check_voronoi(big, vd);
}

// ---------------------------------------------------------------------------
// Constrained Delaunay triangulation

/// Random constraint segments between the points: no crossings, no point in
/// a segment's interior (checked exactly, brute force).
std::vector<PointIndexPair> random_segments(const std::vector<Vec2>& P, std::size_t want,
                                            std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<PointIndexPair> segs;
  for (std::size_t tries = 0; segs.size() < want && tries < 50 * want; ++tries) {
    const std::uint32_t u = static_cast<std::uint32_t>(rng() % P.size());
    const std::uint32_t w = static_cast<std::uint32_t>(rng() % P.size());
    if (u == w || navcore::distance(P[u], P[w]) > 600.0) continue;
    bool ok = true;
    for (std::uint32_t k = 0; k < P.size() && ok; ++k) {
      if (k != u && k != w && orient2d(P[u], P[w], P[k]) == 0 && diametral_sign(P[u], P[w], P[k]) < 0)
        ok = false;
    }
    for (const auto& [a, b] : segs) {
      if (!ok) break;
      if (a == u || a == w || b == u || b == w) continue;
      const int o1 = orient2d(P[u], P[w], P[a]), o2 = orient2d(P[u], P[w], P[b]);
      const int o3 = orient2d(P[a], P[b], P[u]), o4 = orient2d(P[a], P[b], P[w]);
      if (o1 * o2 <= 0 && o3 * o4 <= 0) ok = false;
    }
    if (ok) segs.emplace_back(u, w);
  }
  return segs;
}

bool has_edge(const Triangulation& t, std::uint32_t a, std::uint32_t b) {
  for (std::uint32_t h = 0; h < t.triangles.size(); ++h) {
    if (t.triangles[h] == a && t.triangles[next_half_edge(h)] == b) return true;
    if (t.triangles[h] == b && t.triangles[next_half_edge(h)] == a) return true;
  }
  return false;
}

void check_cdt(const Triangulation& t, const std::vector<PointIndexPair>& segs) {
  check_structure(t);
  ASSERT_EQ(t.constrained.size(), t.triangles.size());
  std::set<PointIndexPair> want;
  for (auto [a, b] : segs) {
    ASSERT_TRUE(has_edge(t, a, b)) << "constraint " << a << "-" << b << " missing";
    want.insert({std::min(a, b), std::max(a, b)});
  }
  const auto& P = t.points;
  for (std::uint32_t h = 0; h < t.triangles.size(); ++h) {
    const std::uint32_t a = t.triangles[h], b = t.triangles[next_half_edge(h)];
    ASSERT_EQ(t.constrained[h] == 1, want.count({std::min(a, b), std::max(a, b)}) == 1);
    const std::uint32_t g = t.twins[h];
    if (g == kNone || t.constrained[h]) continue;
    // Constrained-Delaunay: every non-constraint edge is locally Delaunay.
    ASSERT_LE(incircle(P[a], P[b], P[t.triangles[prev_half_edge(h)]], P[t.triangles[prev_half_edge(g)]]), 0);
  }
}

TEST(ConstrainedDelaunay, RandomSegments) {
  for (const auto& pts : {uniform(400, 41), clustered(400, 42), grid(15, 15)}) {
    const auto segs = random_segments(pts, 60, 43);
    Triangulation t;
    const Status s = navcore::constrained_delaunay(pts, segs, {}, &t);
    ASSERT_TRUE(s.is_ok()) << s.message;
    check_cdt(t, segs);
  }
}

TEST(ConstrainedDelaunay, LongConstraintsThroughMany) {
  // Long segments across a dense grid-like set force long flip sequences.
  std::vector<Vec2> pts = uniform(2000, 51);
  pts.push_back({-1500, -3});
  pts.push_back({1500, 3.5});
  pts.push_back({-7, -1500});
  pts.push_back({9, 1500});
  const std::uint32_t n = static_cast<std::uint32_t>(pts.size());
  const std::vector<PointIndexPair> segs = {{n - 4, n - 3}};
  Triangulation t;
  ASSERT_TRUE(navcore::constrained_delaunay(pts, segs, {}, &t).is_ok());
  check_cdt(t, segs);
  // A second long one crossing the first is an error naming both.
  const std::vector<PointIndexPair> crossing = {{n - 4, n - 3}, {n - 2, n - 1}};
  const Status s = navcore::constrained_delaunay(pts, crossing, {}, &t);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  EXPECT_NE(s.message.find("crosses segment 0"), std::string::npos) << s.message;
}

TEST(ConstrainedDelaunay, InvalidInput) {
  const std::vector<Vec2> pts = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {2, 0}, {2, 2}};
  Triangulation t;
  // Point 4 lies inside segment 0-1.
  Status s = navcore::constrained_delaunay(pts, std::vector<PointIndexPair>{{0, 1}}, {}, &t);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  EXPECT_NE(s.message.find("point 4"), std::string::npos) << s.message;
  // 1-3 and 4-2 cross (and point 5 lies on 1-3).
  s = navcore::constrained_delaunay(pts, std::vector<PointIndexPair>{{1, 3}, {4, 2}}, {}, &t);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  s = navcore::constrained_delaunay(pts, std::vector<PointIndexPair>{{1, 9}}, {}, &t);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  s = navcore::constrained_delaunay(pts, std::vector<PointIndexPair>{{2, 2}}, {}, &t);
  EXPECT_EQ(s.code, StatusCode::invalid_input);
  // Collinear input: constraints must join neighbours on the line.
  const std::vector<Vec2> line = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_EQ(navcore::constrained_delaunay(line, std::vector<PointIndexPair>{{0, 2}}, {}, &t).code,
            StatusCode::invalid_input);
  EXPECT_TRUE(navcore::constrained_delaunay(line, std::vector<PointIndexPair>{{0, 1}}, {}, &t).is_ok());
}

/// Even-odd point-in-rings reference.
bool inside_rings(Vec2 p, const std::vector<navcore::Ring>& rings) {
  bool in = false;
  for (const auto& r : rings) {
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
      if ((r[i].y > p.y) != (r[j].y > p.y) &&
          p.x < (r[j].x - r[i].x) * (p.y - r[i].y) / (r[j].y - r[i].y) + r[i].x) {
        in = !in;
      }
    }
  }
  return in;
}

TEST(ConstrainedDelaunay, RingsMarkInsideEvenOdd) {
  // An outer boundary with two holes, one of them with an island inside.
  const std::vector<navcore::Ring> rings = {
      {{0, 0}, {100, 0}, {100, 60}, {50, 80}, {0, 60}},
      {{10, 10}, {40, 10}, {40, 40}, {10, 40}},
      {{20, 20}, {30, 20}, {25, 30}},
      {{60, 10}, {90, 15}, {70, 50}},
  };
  Triangulation t;
  const Status s = navcore::constrained_delaunay(rings, &t);
  ASSERT_TRUE(s.is_ok()) << s.message;
  std::vector<PointIndexPair> segs;
  std::uint32_t base = 0;
  for (const auto& r : rings) {
    for (std::uint32_t k = 0; k < r.size(); ++k) segs.emplace_back(base + k, base + (k + 1) % r.size());
    base += static_cast<std::uint32_t>(r.size());
  }
  check_cdt(t, segs);
  ASSERT_EQ(t.inside.size(), t.triangle_count());
  int inside = 0;
  for (std::uint32_t k = 0; k < t.triangle_count(); ++k) {
    const Vec2 a = t.points[t.triangles[3 * k]], b = t.points[t.triangles[3 * k + 1]],
               c = t.points[t.triangles[3 * k + 2]];
    const Vec2 centroid{(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3};
    ASSERT_EQ(t.inside[k] == 1, inside_rings(centroid, rings)) << "triangle " << k;
    inside += t.inside[k];
  }
  EXPECT_GT(inside, 0);
  // The same through index rings plus extra interior points and segments.
  std::vector<Vec2> pts = t.points;
  pts.push_back({50, 5});
  pts.push_back({45, 55});
  std::vector<std::vector<std::uint32_t>> loops = {{0, 1, 2, 3, 4}};
  Triangulation u;
  const std::uint32_t n = static_cast<std::uint32_t>(pts.size());
  ASSERT_TRUE(
      navcore::constrained_delaunay(pts, std::vector<PointIndexPair>{{n - 2, n - 1}}, loops, &u).is_ok());
  for (std::uint32_t k = 0; k < u.triangle_count(); ++k) {
    const Vec2 a = u.points[u.triangles[3 * k]], b = u.points[u.triangles[3 * k + 1]],
               c = u.points[u.triangles[3 * k + 2]];
    const Vec2 centroid{(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3};
    ASSERT_EQ(u.inside[k] == 1, inside_rings(centroid, {rings[0]}));
  }
}

// ---------------------------------------------------------------------------
// Point location

TEST(PointLocation, WalkFindsTheContainingTriangle) {
  const auto pts = uniform(3000, 61);
  Triangulation t;
  ASSERT_TRUE(navcore::delaunay_triangulation(pts, &t).is_ok());
  const auto segs = random_segments(pts, 100, 62);
  Triangulation c;
  ASSERT_TRUE(navcore::constrained_delaunay(pts, segs, {}, &c).is_ok());
  std::mt19937_64 rng(63);
  std::uniform_real_distribution<double> u(-1100.0, 1100.0);
  for (const Triangulation* tri : {&t, &c}) {
    std::uint32_t hint = 0;
    for (int q = 0; q < 3000; ++q) {
      const Vec2 p = q % 10 == 0 ? pts[rng() % pts.size()] : Vec2{u(rng), u(rng)};
      const auto loc = navcore::locate_point(*tri, p, hint);
      const auto& T = tri->triangles;
      if (loc.kind == navcore::TriangleLocation::Kind::outside) {
        // Outside: strictly right of some hull edge.
        bool right = false;
        for (std::size_t k = 0; k < tri->hull.size(); ++k) {
          right = right || orient2d(pts[tri->hull[k]], pts[tri->hull[(k + 1) % tri->hull.size()]], p) < 0;
        }
        ASSERT_TRUE(right);
        continue;
      }
      hint = loc.triangle;
      int zeros = 0;
      for (int k = 0; k < 3; ++k) {
        const int o = orient2d(pts[T[3 * loc.triangle + k]], pts[T[3 * loc.triangle + (k + 1) % 3]], p);
        ASSERT_GE(o, 0);
        zeros += o == 0;
      }
      using Kind = navcore::TriangleLocation::Kind;
      ASSERT_EQ(loc.kind, zeros == 0 ? Kind::inside : zeros == 1 ? Kind::on_edge : Kind::on_vertex);
      if (loc.kind == Kind::on_vertex) {
        ASSERT_EQ(pts[loc.vertex], p);
      }
    }
  }
}

}  // namespace
