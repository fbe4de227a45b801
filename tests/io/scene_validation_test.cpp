// Validation of rings, obstacles and scenes (navcore/scene.h, CONTRACT.md §1),
// including a randomised comparison of the O(n log n) self-intersection sweep
// with a brute-force pair test.
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "navcore/scene.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // exact.h spells __int128 without __extension__
#include "exact.h"
#pragma GCC diagnostic pop

namespace navcore {
namespace {

using test::IsOk;

Ring square(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

std::string ring_error(const Ring& r) { return validate_ring(r, "ring").message; }

TEST(StatusNames, UseTheContractSpelling) {
  EXPECT_STREQ(to_string(StatusCode::ok), "found");
  EXPECT_STREQ(to_string(StatusCode::unreachable), "unreachable");
  EXPECT_STREQ(to_string(StatusCode::start_blocked), "start_blocked");
  EXPECT_STREQ(to_string(StatusCode::goal_blocked), "goal_blocked");
  EXPECT_STREQ(to_string(StatusCode::cancelled), "cancelled");
  EXPECT_STREQ(to_string(StatusCode::invalid_input), "invalid_input");
  EXPECT_STREQ(to_string(StatusCode::in_progress), "in_progress");
  EXPECT_STREQ(to_string(StatusCode::out_of_budget), "out_of_budget");
  EXPECT_STREQ(to_string(StatusCode::not_found), "not_found");
}

TEST(Coordinates, FiniteAndWithinRange) {
  EXPECT_TRUE(is_valid_coordinate(0.0));
  EXPECT_TRUE(is_valid_coordinate(1e9));
  EXPECT_TRUE(is_valid_coordinate(-1e9));
  EXPECT_FALSE(is_valid_coordinate(std::nextafter(1e9, 2e9)));
  EXPECT_FALSE(is_valid_coordinate(-1e300));
  EXPECT_FALSE(is_valid_coordinate(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(is_valid_coordinate(std::numeric_limits<double>::quiet_NaN()));
}

TEST(DescribeObstacle, NamesIndexAndId) {
  EXPECT_EQ(describe_obstacle(3, "crate-1"), "obstacle 3 (\"crate-1\")");
  EXPECT_EQ(describe_obstacle(0, ""), "obstacle 0");
  // Messages stay on one line whatever the id holds.
  EXPECT_EQ(describe_obstacle(1, "a\"b\n"), "obstacle 1 (\"a\\\"b\\u000a\")");
}

TEST(ValidateRing, AcceptsSimplePolygonsOfEitherOrientation) {
  const Ring ccw = square(0, 0, 4, 3);
  const Ring cw(ccw.rbegin(), ccw.rend());
  EXPECT_TRUE(IsOk(validate_ring(ccw, "r")));
  EXPECT_TRUE(IsOk(validate_ring(cw, "r")));
  EXPECT_TRUE(IsOk(validate_ring(Ring{{0, 0}, {1, 0}, {0, 1}}, "r")));
  // Concave, with collinear consecutive edges (a vertex in the middle of a side).
  EXPECT_TRUE(IsOk(validate_ring(Ring{{0, 0}, {2, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}, "r")));
  // Extreme coordinates are fine.
  EXPECT_TRUE(IsOk(validate_ring(square(-1e9, -1e9, 1e9, 1e9), "r")));
}

TEST(ValidateRing, RejectsBadCoordinates) {
  Ring r = square(0, 0, 1, 1);
  r[2].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ring_error(r), "ring: vertex 2 coordinate is not a finite number");
  r[2].y = 1e300;
  EXPECT_EQ(ring_error(r), "ring: vertex 2 coordinate is out of range (|value| > 1e9)");
  r[2].y = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(ring_error(r), "ring: vertex 2 coordinate is not a finite number");
}

TEST(ValidateRing, RejectsTooFewVertices) {
  EXPECT_EQ(ring_error({}), "ring: polygon has 0 vertices, needs at least 3");
  EXPECT_EQ(ring_error({{0, 0}, {1, 1}}), "ring: polygon has 2 vertices, needs at least 3");
  EXPECT_EQ(ring_error({{0, 0}, {1, 1}, {0, 0}, {1, 1}}),
            "ring: polygon has 2 distinct vertices, needs at least 3");
}

TEST(ValidateRing, RejectsRepeatedVertices) {
  EXPECT_EQ(ring_error({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), "ring: repeated vertex 2 (equal to vertex 1)");
  EXPECT_EQ(ring_error({{0, 0}, {1, 0}, {0, 1}, {0, 0}}),
            "ring: repeated closing vertex (vertex 3 equals vertex 0; the ring closes by itself)");
  // Coordinates closer than the fixed-point step are the same vertex.
  EXPECT_EQ(ring_error({{0, 0}, {1, 0}, {1 + 1e-12, 0}, {0, 1}}),
            "ring: repeated vertex 2 (equal to vertex 1)");
  // A vertex visited twice (a pinch of the ring itself).
  EXPECT_EQ(ring_error({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}}),
            "ring: self-intersecting polygon (vertices 2 and 5 coincide)");
}

TEST(ValidateRing, RejectsZeroArea) {
  EXPECT_EQ(ring_error({{0, 0}, {1, 0}, {2, 0}}), "ring: polygon has zero area (all vertices on one line)");
  EXPECT_EQ(ring_error({{0, 0}, {1, 1}, {3, 3}, {2, 2}}),
            "ring: polygon has zero area (all vertices on one line)");
}

TEST(ValidateRing, RejectsSelfIntersections) {
  // Bow tie: edges 0 and 2 cross.
  EXPECT_EQ(ring_error({{0, 0}, {2, 2}, {2, 0}, {0, 2}}),
            "ring: self-intersecting polygon (edges 0 and 2 cross)");
  // A vertex touching a non-adjacent edge.
  EXPECT_EQ(ring_error({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}),
            "ring: self-intersecting polygon (edges 0 and 3 touch)");
  // Folding back along itself: adjacent edges overlap beyond their common vertex.
  EXPECT_EQ(ring_error({{0, 0}, {4, 0}, {2, 0}, {2, 3}}),
            "ring: self-intersecting polygon (edges 0 and 1 overlap)");
  // Non-adjacent collinear overlap.
  EXPECT_EQ(ring_error({{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 0}, {2, 0}, {2, -1}, {0, -1}}).substr(0, 32),
            "ring: self-intersecting polygon ");
  // A long edge crossed by a spike far along the ring.
  Ring r;
  for (int i = 0; i <= 100; ++i) r.push_back({static_cast<double>(i), 0.0});
  r.push_back({100, 10});
  r.push_back({50, 10});
  r.push_back({50, -5});
  r.push_back({49, -5});
  r.push_back({49, 10});
  r.push_back({0, 10});
  EXPECT_NE(ring_error(r).find("self-intersecting polygon (edges "), std::string::npos) << ring_error(r);
}

// ---- the sweep against brute force -----------------------------------------

/// True when some pair of edges meets where a simple ring's edges may not.
bool brute_force_self_intersects(const Ring& ring) {
  const std::size_t n = ring.size();
  std::vector<detail::IPoint> p;
  for (const Vec2 v : ring) p.push_back(detail::to_fixed(v));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const detail::IPoint a0 = p[i], a1 = p[(i + 1) % n], b0 = p[j], b1 = p[(j + 1) % n];
      if (j == i + 1 || (i == 0 && j == n - 1)) {
        // Common vertex c, other ends u and w: bad only when folded back.
        const detail::IPoint c = j == i + 1 ? a1 : a0, u = j == i + 1 ? a0 : a1, w = j == i + 1 ? b1 : b0;
        if (detail::orient(u, c, w) == 0 && detail::dot(u.x - c.x, u.y - c.y, w.x - c.x, w.y - c.y) > 0)
          return true;
      } else if (detail::segments_intersect(a0, a1, b0, b1)) {
        return true;
      }
    }
  }
  return false;
}

TEST(ValidateRing, SweepAgreesWithBruteForceOnRandomDegenerateRings) {
  std::mt19937 rng(12345);
  int simple = 0, intersecting = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 7);
    const int side = 3 + static_cast<int>(rng() % 4);  // small lattice: many collinear and touching cases
    Ring ring;
    std::vector<std::pair<int, int>> used;
    while (static_cast<int>(ring.size()) < n) {
      const int x = static_cast<int>(rng() % static_cast<unsigned>(side));
      const int y = static_cast<int>(rng() % static_cast<unsigned>(side));
      if (std::find(used.begin(), used.end(), std::pair{x, y}) != used.end()) continue;
      used.emplace_back(x, y);
      ring.push_back({static_cast<double>(x), static_cast<double>(y)});
    }
    const Status s = validate_ring(ring, "r");
    bool collinear = true;
    for (std::size_t i = 2; i < ring.size(); ++i) {
      collinear = collinear && cross(ring[1] - ring[0], ring[i] - ring[0]) == 0.0;
    }
    if (collinear) {
      EXPECT_NE(s.message.find("zero area"), std::string::npos) << s.message;
      continue;
    }
    const bool expected = brute_force_self_intersects(ring);
    const bool got = s.message.find("self-intersecting") != std::string::npos;
    ASSERT_EQ(got, expected) << "trial " << trial << ": " << s.message;
    ASSERT_EQ(s.is_ok(), !expected) << s.message;
    (expected ? intersecting : simple) += 1;
  }
  // Both outcomes are well represented.
  EXPECT_GT(simple, 2000);
  EXPECT_GT(intersecting, 2000);
}

// ---- large rings ----------------------------------------------------------

/// A star-shaped ring: n vertices at alternating radii, sorted by angle, every
/// edge near the centre (the bad case for grid-based intersection tests).
Ring star(std::size_t n) {
  Ring r;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const double radius = i % 2 ? 1000.0 : 0.001;
    r.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return r;
}

/// A comb: n/2 long, thin teeth over a common base.
Ring comb(std::size_t teeth) {
  Ring r;
  for (std::size_t i = 0; i < teeth; ++i) {
    const double x = 2.0 * static_cast<double>(i);
    r.push_back({x, 0});
    r.push_back({x, 1e6});
    r.push_back({x + 1, 1e6});
    r.push_back({x + 1, 0});
  }
  r.push_back({2.0 * static_cast<double>(teeth), -1});
  r.push_back({0, -1});
  return r;
}

double seconds_to_validate(const Ring& r, Status* s) {
  const auto t0 = std::chrono::steady_clock::now();
  *s = validate_ring(r, "big");
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(ValidateRing, LargeRingsValidateQuickly) {
  for (const Ring& r : {star(100000), comb(25000)}) {
    Status s;
    const double t = seconds_to_validate(r, &s);
    EXPECT_TRUE(IsOk(s));
    // Well under a second in a release build; generous for sanitizer builds.
    EXPECT_LT(t, 2.0) << r.size() << " vertices";
  }
  // The same comb with its last tooth bent across its neighbour.
  Ring bad = comb(25000);
  bad[bad.size() - 4].x -= 1.5;
  Status s;
  const double t = seconds_to_validate(bad, &s);
  EXPECT_NE(s.message.find("self-intersecting polygon (edges"), std::string::npos) << s.message;
  EXPECT_LT(t, 2.0);
}

// ---- obstacles and scenes -------------------------------------------------

TEST(ValidateObstacle, Circles) {
  EXPECT_TRUE(IsOk(validate_obstacle(ObstacleDef::make_circle("p", {1, 2}, 3), 0)));
  EXPECT_TRUE(IsOk(validate_obstacle(ObstacleDef::make_circle("p", {1, 2}, 0), 0)));
  EXPECT_TRUE(IsOk(validate_obstacle(ObstacleDef::make_circle("p", {1, 2}, 1e9), 0)));
  EXPECT_EQ(validate_obstacle(ObstacleDef::make_circle("p", {1, 2}, -1), 4).message,
            "obstacle 4 (\"p\"): circle radius is negative");
  EXPECT_EQ(validate_obstacle(ObstacleDef::make_circle("p", {1, 2}, 2e9), 4).message,
            "obstacle 4 (\"p\"): circle radius is out of range (> 1e9)");
  EXPECT_EQ(validate_obstacle(ObstacleDef::make_circle("", {1, 2}, std::nan("")), 4).message,
            "obstacle 4: circle radius is not a finite number");
  EXPECT_EQ(validate_obstacle(ObstacleDef::make_circle("", {1e10, 2}, 1), 4).message,
            "obstacle 4: circle center coordinate is out of range (|value| > 1e9)");
}

TEST(ValidateObstacle, PolygonMessagesNameTheObstacle) {
  const ObstacleDef bowtie = ObstacleDef::make_polygon("crate-1", {{0, 0}, {2, 2}, {2, 0}, {0, 2}});
  EXPECT_EQ(validate_obstacle(bowtie, 3).message,
            "obstacle 3 (\"crate-1\"): self-intersecting polygon (edges 0 and 2 cross)");
}

TEST(ValidateObstacle, Holes) {
  ObstacleDef o = ObstacleDef::make_polygon("walls", square(0, 0, 10, 10));
  o.holes.push_back(square(2, 2, 4, 4));
  o.holes.push_back(square(0, 5, 3, 8));  // touching the outer ring from inside
  EXPECT_TRUE(IsOk(validate_obstacle(o, 1)));
  o.holes.push_back(square(8, 8, 12, 9));
  EXPECT_EQ(validate_obstacle(o, 1).message,
            "obstacle 1 (\"walls\"): hole 2: vertex 1 lies outside the polygon");
  o.holes.back() = {{1, 1}, {2, 2}, {1, 2}, {2, 1}};
  EXPECT_EQ(validate_obstacle(o, 1).message,
            "obstacle 1 (\"walls\"): hole 2: self-intersecting polygon (edges 0 and 2 cross)");
  // A concave outer ring: the notch is outside.
  ObstacleDef u =
      ObstacleDef::make_polygon("u", {{0, 0}, {9, 0}, {9, 9}, {6, 9}, {6, 3}, {3, 3}, {3, 9}, {0, 9}});
  u.holes.push_back(square(1, 1, 2, 8));
  EXPECT_TRUE(IsOk(validate_obstacle(u, 0)));
  u.holes.push_back(square(4, 4, 5, 5));
  EXPECT_EQ(validate_obstacle(u, 0).message, "obstacle 0 (\"u\"): hole 1: vertex 0 lies outside the polygon");
}

TEST(ValidateScene, ChecksBoundaryObstaclesAndQueries) {
  Scene scene;
  scene.boundary = square(0, 0, 100, 60);
  scene.obstacles.push_back(ObstacleDef::make_polygon("crate-1", square(10, 10, 14, 13)));
  scene.obstacles.push_back(ObstacleDef::make_circle("pillar", {40, 30}, 2.5));
  scene.queries.push_back({"q1", {2, 2}, {95, 55}});
  EXPECT_TRUE(IsOk(validate_scene(scene)));

  Scene bad_boundary = scene;
  bad_boundary.boundary = Ring{{0, 0}, {1, 1}};
  EXPECT_EQ(validate_scene(bad_boundary).message, "boundary: polygon has 2 vertices, needs at least 3");

  Scene bad_query = scene;
  bad_query.queries.push_back({"q2", {1, 1}, {1, 1}});
  bad_query.queries.push_back({"q3", {1e10, 1}, {1, 1}});
  EXPECT_EQ(validate_scene(bad_query).message,
            "query 2 (\"q3\"): start coordinate is out of range (|value| > 1e9)");
  bad_query.queries.back() = {"", {1, 1}, {1, std::nan("")}};
  EXPECT_EQ(validate_scene(bad_query).message, "query 2: goal coordinate is not a finite number");

  Scene bad_obstacle = scene;
  bad_obstacle.obstacles[1].radius = -2.5;
  EXPECT_EQ(validate_scene(bad_obstacle).message, "obstacle 1 (\"pillar\"): circle radius is negative");
  EXPECT_EQ(validate_scene(bad_obstacle).code, StatusCode::invalid_input);
}

}  // namespace
}  // namespace navcore
