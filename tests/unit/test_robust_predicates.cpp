// Exactness of the double-precision predicates against an independent exact
// reference: Boost.Multiprecision integers on the inputs' common binary scale
// (every double is an integer times a power of two, so the polynomials are
// evaluated without any rounding).
#include <gtest/gtest.h>

#include <array>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "free_space.h"
#include "robust_predicates.h"

namespace {

using navcore::Vec2;
using Int = boost::multiprecision::cpp_int;
namespace paths = navcore::detail::predicate_paths;

/// The inputs as exact integers on a common scale 2^lowest.
template <std::size_t N>
std::array<Int, N> exact(const std::array<double, N>& in) {
  std::array<long long, N> mant{};
  std::array<int, N> expo{};
  int lowest = 1 << 20;
  for (std::size_t i = 0; i < N; ++i) {
    if (in[i] == 0.0) continue;
    int e = 0;
    const double f = std::frexp(in[i], &e);
    mant[i] = static_cast<long long>(std::ldexp(f, 53));
    expo[i] = e - 53;
    lowest = std::min(lowest, expo[i]);
  }
  std::array<Int, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    if (in[i] != 0.0) out[i] = Int(mant[i]) << (expo[i] - lowest);
  }
  return out;
}

int sgn(const Int& v) { return v.sign(); }

int ref_orient(Vec2 a, Vec2 b, Vec2 c) {
  const auto v = exact(std::array<double, 6>{a.x, a.y, b.x, b.y, c.x, c.y});
  return sgn((v[0] - v[4]) * (v[3] - v[5]) - (v[1] - v[5]) * (v[2] - v[4]));
}

int ref_incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const auto v = exact(std::array<double, 8>{a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y});
  const Int adx = v[0] - v[6], ady = v[1] - v[7], bdx = v[2] - v[6], bdy = v[3] - v[7], cdx = v[4] - v[6],
            cdy = v[5] - v[7];
  // The 3x3 lifted determinant, expanded along the lift column.
  const Int det = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) +
                  (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
                  (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
  return sgn(det);
}

int ref_diametral(Vec2 a, Vec2 b, Vec2 c) {
  const auto v = exact(std::array<double, 6>{a.x, a.y, b.x, b.y, c.x, c.y});
  return sgn((v[0] - v[4]) * (v[2] - v[4]) + (v[1] - v[5]) * (v[3] - v[5]));
}

int ref_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const auto v = exact(std::array<double, 8>{a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y});
  const Int p = v[0] - v[2], q = v[1] - v[3], r = v[4] - v[6], s = v[5] - v[7];
  return sgn(p * p + q * q - r * r - s * s);
}

/// Every path of every predicate against the reference on one input.
void check_all(Vec2 a, Vec2 b, Vec2 c, Vec2 d, int* zeros = nullptr) {
  using namespace navcore::detail;
  const int o = ref_orient(a, b, c);
  ASSERT_EQ(orient2d(a, b, c), o) << a.x << "," << a.y << " " << b.x << "," << b.y << " " << c.x << ","
                                  << c.y;
  ASSERT_EQ(paths::orient2d_bigint(a, b, c), o);
  const int ic = ref_incircle(a, b, c, d);
  ASSERT_EQ(incircle(a, b, c, d), ic);
  ASSERT_EQ(paths::incircle_bigint(a, b, c, d), ic);
  const int di = ref_diametral(a, b, c);
  ASSERT_EQ(diametral_sign(a, b, c), di);
  ASSERT_EQ(paths::diametral_bigint(a, b, c), di);
  const int cd = ref_distance(a, b, c, d);
  ASSERT_EQ(compare_distance(a, b, c, d), cd);
  ASSERT_EQ(paths::compare_distance_bigint(a, b, c, d), cd);
  const auto in_safe = [](Vec2 p) {
    const auto ok = [](double x) {
      return x == 0.0 || (std::fabs(x) >= 0x1p-200 && std::fabs(x) <= 0x1p200);
    };
    return ok(p.x) && ok(p.y);
  };
  if (in_safe(a) && in_safe(b) && in_safe(c) && in_safe(d)) {
    ASSERT_EQ(paths::orient2d_expansion(a, b, c), o);
    ASSERT_EQ(paths::incircle_expansion(a, b, c, d), ic);
    ASSERT_EQ(paths::diametral_expansion(a, b, c), di);
    ASSERT_EQ(paths::compare_distance_expansion(a, b, c, d), cd);
  }
  if (zeros) *zeros += (o == 0) + (ic == 0) + (di == 0) + (cd == 0);
}

TEST(RobustPredicates, SmallIntegersWithManyDegeneracies) {
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> coord(-4, 4);
  int zeros = 0;
  for (int i = 0; i < 20000; ++i) {
    auto p = [&] { return Vec2{double(coord(rng)), double(coord(rng))}; };
    check_all(p(), p(), p(), p(), &zeros);
  }
  EXPECT_GT(zeros, 3000);  // the set really exercises the degenerate cases
}

TEST(RobustPredicates, LargeIntegers) {
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<long long> coord(-(1ll << 40), 1ll << 40);
  for (int i = 0; i < 5000; ++i) {
    auto p = [&] { return Vec2{double(coord(rng)), double(coord(rng))}; };
    // Exactly collinear and exactly cocircular inputs built on integers.
    const Vec2 a = p(), b = p();
    const Vec2 mid{a.x + 2 * (b.x - a.x), a.y + 2 * (b.y - a.y)};
    check_all(a, b, mid, p());
    const double r = double(coord(rng) % 1000);
    const Vec2 o = p();
    check_all({o.x + r, o.y}, {o.x, o.y + r}, {o.x - r, o.y}, {o.x, o.y - r});
  }
}

TEST(RobustPredicates, NearlyCollinearUlpGrid) {
  // The classic failure case of naive orientation (Kettner et al. 2008): a
  // point moved by single ulps around the line through two far points.
  const Vec2 q{12.0, 12.0}, r{24.0, 24.0};
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      const Vec2 p{0.5 + i * 0x1p-53, 0.5 + j * 0x1p-53};
      check_all(p, q, r, {0.5 + j * 0x1p-52, 0.5 - i * 0x1p-52});
    }
  }
}

TEST(RobustPredicates, NearlyCocircular) {
  // Points on a circle rounded to doubles: in-circle values of the order of
  // the rounding errors, all settled exactly.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
  for (int i = 0; i < 4000; ++i) {
    const double cx = 1e3 * angle(rng), cy = -7.5 * angle(rng), rad = 0.1 + angle(rng);
    auto on = [&] {
      const double t = angle(rng);
      return Vec2{cx + rad * std::cos(t), cy + rad * std::sin(t)};
    };
    check_all(on(), on(), on(), on());
  }
}

TEST(RobustPredicates, NearlyEqualDistancesAndRightAngles) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 4000; ++i) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    // c on the diametral circle of ab, rounded: Thales' test near zero.
    const double t = 3.0 * u(rng);
    const Vec2 m{(a.x + b.x) / 2, (a.y + b.y) / 2};
    const double rad = std::hypot(b.x - a.x, b.y - a.y) / 2;
    const Vec2 c{m.x + rad * std::cos(t), m.y + rad * std::sin(t)};
    // d: a reflected across the line through c with some rounding: |cd| ~ |ab|.
    const Vec2 d{c.x + (b.x - a.x), c.y + (b.y - a.y)};
    check_all(a, b, c, d);
  }
}

TEST(RobustPredicates, ExtremeExponentsUseTheIntegerPath) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> e(-1070, 1000);
  std::uniform_real_distribution<double> m(-1.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    auto x = [&] { return std::ldexp(m(rng), e(rng)); };
    const Vec2 a{x(), x()}, b{x(), x()};
    check_all(a, b, {a.x + (b.x - a.x) * 0.5, a.y + (b.y - a.y) * 0.5}, {x(), x()});
    // Tiny, subnormal-range triangles: naive products would underflow to 0.
    const double s = 0x1p-1060;
    check_all({s, s}, {2 * s, 3 * s}, {3 * s, 5 * s}, {4 * s, s});
    check_all({1e-300, 2e-300}, {3e-300, 1e-300}, {2e-300, 5e-300}, {2.5e-300, 2.5e-300});
  }
  // Huge coordinates: the squared lifts would overflow in doubles.
  check_all({1e300, 1e300}, {-1e300, 1e300}, {-1e300, -1e300}, {1e300, -1e300});
  EXPECT_EQ(navcore::detail::incircle({1e300, 1e300}, {-1e300, 1e300}, {-1e300, -1e300}, {0.0, 0.0}), 1);
}

TEST(RobustPredicates, SignConventions) {
  using namespace navcore::detail;
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orient2d({0, 0}, {1, 1}, {2, 2}), 0);
  EXPECT_EQ(incircle({0, 0}, {1, 0}, {0, 1}, {0.5, 0.5}), 1);
  EXPECT_EQ(incircle({0, 0}, {1, 0}, {0, 1}, {1, 1}), 0);
  EXPECT_EQ(incircle({0, 0}, {1, 0}, {0, 1}, {2, 2}), -1);
  EXPECT_EQ(diametral_sign({0, 0}, {2, 0}, {1, 0.5}), -1);
  EXPECT_EQ(diametral_sign({0, 0}, {2, 0}, {1, 1}), 0);
  EXPECT_EQ(diametral_sign({0, 0}, {2, 0}, {1, 2}), 1);
  EXPECT_EQ(compare_distance({0, 0}, {3, 4}, {1, 1}, {6, 1}), 0);
  EXPECT_EQ(compare_distance({0, 0}, {3, 4}, {1, 1}, {6, 2}), -1);
}

}  // namespace

// strictly_inside_wedge (free_space.cpp) decides by three signs; its
// definition is the angle order: d meets r1 and r2 in no direction, the
// wedge is not empty, and counter-clockwise from r1 d comes before r2.
TEST(Wedges, StrictlyInsideAgreesWithTheAngleOrder) {
  using navcore::detail::IPoint;
  auto by_angle = [](IPoint d, IPoint r1, IPoint r2) {
    using navcore::detail::same_direction;
    if (same_direction(d, r1) || same_direction(d, r2) || same_direction(r1, r2)) return false;
    return navcore::detail::angle_less_from(r1, d, r2);
  };
  std::mt19937 rng(8);
  // Small coordinates: many collinear, opposite and equal directions.
  std::uniform_int_distribution<int> small(-3, 3);
  std::uniform_int_distribution<std::int64_t> large(-(std::int64_t{1} << 61), std::int64_t{1} << 61);
  int inside = 0, outside = 0;
  for (int i = 0; i < 200000; ++i) {
    IPoint v[3];
    for (IPoint& p : v) {
      // (Zero vectors too: the small coordinates give one in 49.)
      p = i % 2 ? IPoint{small(rng), small(rng)} : IPoint{large(rng), large(rng)};
    }
    const bool expected = by_angle(v[0], v[1], v[2]);
    ASSERT_EQ(navcore::detail::strictly_inside_wedge(v[0], v[1], v[2]), expected)
        << "d (" << v[0].x << ", " << v[0].y << "), r1 (" << v[1].x << ", " << v[1].y << "), r2 (" << v[2].x
        << ", " << v[2].y << ")";
    (expected ? inside : outside)++;
  }
  EXPECT_GT(inside, 50000);
  EXPECT_GT(outside, 50000);
}
