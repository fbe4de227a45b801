// robust_predicates.cpp: Shewchuk-style adaptive exact predicates on doubles.
//
// Reference: J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and
// Fast Robust Geometric Predicates", Discrete & Computational Geometry 18
// (1997) 305-363. The expansion algorithms (Two-Sum, Two-Product,
// Fast-Expansion-Sum with zero elimination, Scale-Expansion) and the error
// bound coefficients of the orientation and in-circle tests are the paper's;
// this file is an independent implementation of them.
//
// Vocabulary. An expansion is a sum x_0 + x_1 + ... + x_{m-1} of doubles,
// stored by increasing magnitude, whose components do not overlap (the
// lowest set bit of x_{i+1} is above the highest set bit of x_i). Its exact
// value is the sum; its sign is the sign of its largest (last) component,
// because that component exceeds the sum of all the others in magnitude.
// Every operation below is exact: no information is ever rounded away, only
// redistributed among components. Zero components are dropped as they
// appear ("zero elimination"), which keeps the expansions short.
//
// Assumptions: IEEE 754 binary64 with round-to-nearest-even (the default on
// every platform navcore targets; x86-64 uses SSE2, never x87), and no
// floating-point contraction of a*b+c into fma (that would change the
// rounding the Two-Sum tricks depend on), hence the pragmas below.
#include "robust_predicates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace navcore::detail {
namespace {

// ---------------------------------------------------------------------------
// Error bounds (Shewchuk 1997, sections 4.2-4.3). eps = 2^-53 is the relative
// rounding error of one operation. "A" bounds the error of the plain double
// evaluation relative to the permanent (the same expression with every term
// replaced by its absolute value); "B" bounds the error of the expansion
// evaluated from rounded coordinate differences; "C" adds the first-order
// correction from the differences' rounding errors.
constexpr double kEps = 0x1p-53;
constexpr double kResultErrBound = (3.0 + 8.0 * kEps) * kEps;
constexpr double kCcwErrBoundA = (3.0 + 16.0 * kEps) * kEps;
constexpr double kCcwErrBoundB = (2.0 + 12.0 * kEps) * kEps;
constexpr double kCcwErrBoundC = (9.0 + 64.0 * kEps) * kEps * kEps;
constexpr double kIccErrBoundA = (10.0 + 96.0 * kEps) * kEps;
constexpr double kIccErrBoundB = (4.0 + 48.0 * kEps) * kEps;
// Four products of rounded differences summed in three additions: each term
// carries a relative error below 3 eps (two rounded differences and the
// product) and the additions at most 3 eps of the permanent, so 6 eps plus
// second-order terms; 8 eps leaves ample room for the rounding of the bound.
constexpr double kSum4ErrBound = (8.0 + 64.0 * kEps) * kEps;

// Inputs whose nonzero magnitudes lie in [2^-200, 2^200] are in the "safe
// range": every input is then an integer multiple of g = 2^-252 (its ulp is at
// least that), so every product of up to four differences is a multiple of
// g^4 = 2^-1008, above the smallest normal double: no product or rounding
// error ever underflows, and since |differences| <= 2^201 the largest
// intermediate (an in-circle term, about 12 * 2^804) cannot overflow. Under
// those two conditions every error-free transformation below is exact and
// the error bounds above hold.
constexpr double kSafeMin = 0x1p-200;
constexpr double kSafeMax = 0x1p200;

inline bool safe(double v) {
  const double a = std::fabs(v);
  return a == 0.0 || (a >= kSafeMin && a <= kSafeMax);
}

// ---------------------------------------------------------------------------
// Error-free transformations.

/// x + y == a + b exactly, x = fl(a + b) (Knuth's Two-Sum, Shewchuk Thm 7).
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

/// x + y == a - b exactly, x = fl(a - b).
inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  y = (a - av) + (bv - b);
}

/// The rounding error of x = fl(a - b): a - b - x, exactly.
inline double diff_tail(double a, double b, double x) {
  const double bv = a - x;
  const double av = x + bv;
  return (a - av) + (bv - b);
}

/// x + y == a * b exactly, x = fl(a * b). The fused multiply-add computes
/// a * b - x with a single rounding, and that difference is representable
/// (no underflow in the safe range), so y is exact.
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// ---------------------------------------------------------------------------
// Expansion arithmetic on caller buffers (lengths returned).

/// h = e + f (Fast-Expansion-Sum with zero elimination, Shewchuk Thm 13):
/// merge the components by magnitude, then accumulate them smallest first
/// with Two-Sum, emitting each rounding error as an output component. Inputs
/// must be strongly nonoverlapping, which every producer here guarantees
/// under round-to-even (Two-Sum/Two-Product pairs, Scale-Expansion output,
/// and this routine's own output). h must hold elen + flen doubles and must
/// not alias e or f.
int expansion_sum(int elen, const double* e, int flen, const double* f, double* h) {
  int ei = 0, fi = 0, hi = 0;
  auto take = [&]() -> double {
    if (fi >= flen || (ei < elen && std::fabs(e[ei]) <= std::fabs(f[fi]))) return e[ei++];
    return f[fi++];
  };
  if (elen + flen == 0) return 0;
  double q = take();
  while (ei < elen || fi < flen) {
    const double g = take();
    double s, err;
    two_sum(q, g, s, err);
    q = s;
    if (err != 0.0) h[hi++] = err;
  }
  if (q != 0.0 || hi == 0) h[hi++] = q;
  return hi;
}

/// h = b * e (Scale-Expansion with zero elimination, Shewchuk Thm 19).
/// h must hold 2 * elen doubles.
int scale_expansion(int elen, const double* e, double b, double* h) {
  if (elen == 0) return 0;
  int hi = 0;
  double q, err;
  two_product(e[0], b, q, err);
  if (err != 0.0) h[hi++] = err;
  for (int i = 1; i < elen; ++i) {
    double p1, p0, sum;
    two_product(e[i], b, p1, p0);
    two_sum(q, p0, sum, err);
    if (err != 0.0) h[hi++] = err;
    two_sum(p1, sum, q, err);
    if (err != 0.0) h[hi++] = err;
  }
  if (q != 0.0 || hi == 0) h[hi++] = q;
  return hi;
}

/// Sign of a nonoverlapping expansion: the sign of its largest component.
inline int expansion_sign(int len, const double* e) {
  if (len == 0) return 0;
  const double top = e[len - 1];
  return (top > 0.0) - (top < 0.0);
}

/// An approximation of the expansion's value (the components' float sum).
inline double estimate(int len, const double* e) {
  double s = 0.0;
  for (int i = 0; i < len; ++i) s += e[i];
  return s;
}

inline int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

// ---------------------------------------------------------------------------
// Heap expansions for the fully exact stage, whose worst-case lengths (about
// 1500 components for the in-circle determinant) are too large for the stack
// but rarely reached: zero elimination keeps real cases short.
using Expansion = std::vector<double>;

Expansion exact_diff(double a, double b) {
  double x, y;
  two_diff(a, b, x, y);
  Expansion r;
  if (y != 0.0) r.push_back(y);
  if (x != 0.0) r.push_back(x);
  return r;
}

Expansion add(const Expansion& e, const Expansion& f) {
  Expansion h(e.size() + f.size() + 1);
  h.resize(static_cast<std::size_t>(
      expansion_sum(static_cast<int>(e.size()), e.data(), static_cast<int>(f.size()), f.data(), h.data())));
  if (h.size() == 1 && h[0] == 0.0) h.clear();
  return h;
}

Expansion negate(Expansion e) {
  for (double& c : e) c = -c;
  return e;
}

Expansion scale(const Expansion& e, double b) {
  Expansion h(2 * e.size() + 1);
  h.resize(static_cast<std::size_t>(scale_expansion(static_cast<int>(e.size()), e.data(), b, h.data())));
  if (h.size() == 1 && h[0] == 0.0) h.clear();
  return h;
}

/// e * f as the sum over f's components of e scaled by each one.
Expansion multiply(const Expansion& e, const Expansion& f) {
  Expansion acc;
  for (double c : f) acc = add(acc, scale(e, c));
  return acc;
}

int sign(const Expansion& e) { return expansion_sign(static_cast<int>(e.size()), e.data()); }

// ---------------------------------------------------------------------------
// Arbitrary-precision integers for inputs outside the safe range. A finite
// double is m * 2^k with |m| < 2^53; with K the smallest such k over a
// predicate's inputs, every input is the integer m * 2^(k - K) times 2^K, and
// since each predicate is a homogeneous polynomial its sign is that of the
// same polynomial on the integers. At most 2^2100 per coordinate, so the
// in-circle terms stay below 2^8500: a few hundred 32-bit limbs.
class BigInt {
 public:
  BigInt() = default;

  /// m * 2^shift for a 53-bit signed mantissa m.
  static BigInt from_mantissa(std::int64_t m, int shift) {
    BigInt r;
    r.neg_ = m < 0;
    std::uint64_t u = m < 0 ? static_cast<std::uint64_t>(-m) : static_cast<std::uint64_t>(m);
    const int words = shift / 32, bits = shift % 32;
    r.mag_.assign(static_cast<std::size_t>(words), 0u);
    // u < 2^53 shifted by bits < 32 fits in 85 bits: three limbs, the low
    // 64 bits being u << bits and the high ones what that shift drops.
    const std::uint64_t low = u << bits;
    const std::uint64_t high = bits == 0 ? 0 : u >> (64 - bits);
    r.mag_.push_back(static_cast<std::uint32_t>(low));
    r.mag_.push_back(static_cast<std::uint32_t>(low >> 32));
    r.mag_.push_back(static_cast<std::uint32_t>(high));
    r.trim();
    return r;
  }

  int sign() const { return mag_.empty() ? 0 : (neg_ ? -1 : 1); }

  friend BigInt operator-(BigInt a) {
    if (!a.mag_.empty()) a.neg_ = !a.neg_;
    return a;
  }
  friend BigInt operator+(const BigInt& a, const BigInt& b) {
    if (a.neg_ == b.neg_) {
      BigInt r;
      r.mag_ = add_mag(a.mag_, b.mag_);
      r.neg_ = a.neg_;
      r.trim();
      return r;
    }
    const int c = cmp_mag(a.mag_, b.mag_);
    if (c == 0) return BigInt{};
    BigInt r;
    if (c > 0) {
      r.mag_ = sub_mag(a.mag_, b.mag_);
      r.neg_ = a.neg_;
    } else {
      r.mag_ = sub_mag(b.mag_, a.mag_);
      r.neg_ = b.neg_;
    }
    r.trim();
    return r;
  }
  friend BigInt operator-(const BigInt& a, const BigInt& b) { return a + (-b); }
  friend BigInt operator*(const BigInt& a, const BigInt& b) {
    BigInt r;
    if (a.mag_.empty() || b.mag_.empty()) return r;
    r.mag_.assign(a.mag_.size() + b.mag_.size(), 0u);
    for (std::size_t i = 0; i < a.mag_.size(); ++i) {
      std::uint64_t carry = 0;
      for (std::size_t j = 0; j < b.mag_.size(); ++j) {
        const std::uint64_t t =
            static_cast<std::uint64_t>(a.mag_[i]) * b.mag_[j] + r.mag_[i + j] + carry;  // < 2^64
        r.mag_[i + j] = static_cast<std::uint32_t>(t);
        carry = t >> 32;
      }
      r.mag_[i + b.mag_.size()] = static_cast<std::uint32_t>(carry);
    }
    r.neg_ = a.neg_ != b.neg_;
    r.trim();
    return r;
  }

 private:
  using Mag = std::vector<std::uint32_t>;
  void trim() {
    while (!mag_.empty() && mag_.back() == 0u) mag_.pop_back();
    if (mag_.empty()) neg_ = false;
  }
  static int cmp_mag(const Mag& a, const Mag& b) {
    if (a.size() != b.size()) return a.size() < b.size() ? -1 : 1;
    for (std::size_t i = a.size(); i-- > 0;) {
      if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
    }
    return 0;
  }
  static Mag add_mag(const Mag& a, const Mag& b) {
    const Mag& lo = a.size() < b.size() ? a : b;
    const Mag& hi = a.size() < b.size() ? b : a;
    Mag r(hi.size() + 1, 0u);
    std::uint64_t carry = 0;
    for (std::size_t i = 0; i < hi.size(); ++i) {
      const std::uint64_t t = static_cast<std::uint64_t>(hi[i]) + (i < lo.size() ? lo[i] : 0u) + carry;
      r[i] = static_cast<std::uint32_t>(t);
      carry = t >> 32;
    }
    r[hi.size()] = static_cast<std::uint32_t>(carry);
    return r;
  }
  /// a - b for |a| >= |b|.
  static Mag sub_mag(const Mag& a, const Mag& b) {
    Mag r(a.size(), 0u);
    std::int64_t borrow = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::int64_t t = static_cast<std::int64_t>(a[i]) - (i < b.size() ? b[i] : 0u) - borrow;
      borrow = t < 0 ? 1 : 0;
      if (t < 0) t += (std::int64_t{1} << 32);
      r[i] = static_cast<std::uint32_t>(t);
    }
    return r;
  }

  bool neg_ = false;
  Mag mag_;
};

/// Converts a predicate's inputs to integers on a common power-of-two scale.
/// Returns false when an input is not finite.
template <std::size_t N>
bool to_common_integers(const std::array<double, N>& in, std::array<BigInt, N>& out) {
  std::array<std::int64_t, N> mant{};
  std::array<int, N> expo{};
  int lowest = 0;
  bool any = false;
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(in[i])) return false;
    if (in[i] == 0.0) continue;
    int e = 0;
    const double f = std::frexp(in[i], &e);                  // in = f * 2^e, 0.5 <= |f| < 1, exact
    mant[i] = static_cast<std::int64_t>(std::ldexp(f, 53));  // an integer below 2^53, exact
    expo[i] = e - 53;
    lowest = any ? std::min(lowest, expo[i]) : expo[i];
    any = true;
  }
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = in[i] == 0.0 ? BigInt{} : BigInt::from_mantissa(mant[i], expo[i] - lowest);
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------
// Integer paths.

namespace predicate_paths {

int orient2d_bigint(Vec2 a, Vec2 b, Vec2 c) {
  std::array<BigInt, 6> v;
  if (!to_common_integers(std::array<double, 6>{a.x, a.y, b.x, b.y, c.x, c.y}, v)) return 0;
  return ((v[0] - v[4]) * (v[3] - v[5]) - (v[1] - v[5]) * (v[2] - v[4])).sign();
}

int incircle_bigint(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  std::array<BigInt, 8> v;
  if (!to_common_integers(std::array<double, 8>{a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y}, v)) return 0;
  const BigInt adx = v[0] - v[6], ady = v[1] - v[7];
  const BigInt bdx = v[2] - v[6], bdy = v[3] - v[7];
  const BigInt cdx = v[4] - v[6], cdy = v[5] - v[7];
  const BigInt alift = adx * adx + ady * ady;
  const BigInt blift = bdx * bdx + bdy * bdy;
  const BigInt clift = cdx * cdx + cdy * cdy;
  return (alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) + clift * (adx * bdy - bdx * ady))
      .sign();
}

int diametral_bigint(Vec2 a, Vec2 b, Vec2 c) {
  std::array<BigInt, 6> v;
  if (!to_common_integers(std::array<double, 6>{a.x, a.y, b.x, b.y, c.x, c.y}, v)) return 0;
  return ((v[0] - v[4]) * (v[2] - v[4]) + (v[1] - v[5]) * (v[3] - v[5])).sign();
}

int compare_distance_bigint(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  std::array<BigInt, 8> v;
  if (!to_common_integers(std::array<double, 8>{a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y}, v)) return 0;
  const BigInt abx = v[0] - v[2], aby = v[1] - v[3], cdx = v[4] - v[6], cdy = v[5] - v[7];
  return (abx * abx + aby * aby - cdx * cdx - cdy * cdy).sign();
}

// ---------------------------------------------------------------------------
// Fully exact expansion paths (stage 3). The coordinate differences are
// taken exactly as two-component expansions, so no rounding at all.

int orient2d_expansion(Vec2 a, Vec2 b, Vec2 c) {
  const Expansion acx = exact_diff(a.x, c.x), acy = exact_diff(a.y, c.y);
  const Expansion bcx = exact_diff(b.x, c.x), bcy = exact_diff(b.y, c.y);
  return sign(add(multiply(acx, bcy), negate(multiply(acy, bcx))));
}

int incircle_expansion(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const Expansion adx = exact_diff(a.x, d.x), ady = exact_diff(a.y, d.y);
  const Expansion bdx = exact_diff(b.x, d.x), bdy = exact_diff(b.y, d.y);
  const Expansion cdx = exact_diff(c.x, d.x), cdy = exact_diff(c.y, d.y);
  const Expansion alift = add(multiply(adx, adx), multiply(ady, ady));
  const Expansion blift = add(multiply(bdx, bdx), multiply(bdy, bdy));
  const Expansion clift = add(multiply(cdx, cdx), multiply(cdy, cdy));
  const Expansion bc = add(multiply(bdx, cdy), negate(multiply(cdx, bdy)));
  const Expansion ca = add(multiply(cdx, ady), negate(multiply(adx, cdy)));
  const Expansion ab = add(multiply(adx, bdy), negate(multiply(bdx, ady)));
  return sign(add(add(multiply(alift, bc), multiply(blift, ca)), multiply(clift, ab)));
}

int diametral_expansion(Vec2 a, Vec2 b, Vec2 c) {
  const Expansion acx = exact_diff(a.x, c.x), acy = exact_diff(a.y, c.y);
  const Expansion bcx = exact_diff(b.x, c.x), bcy = exact_diff(b.y, c.y);
  return sign(add(multiply(acx, bcx), multiply(acy, bcy)));
}

int compare_distance_expansion(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const Expansion abx = exact_diff(a.x, b.x), aby = exact_diff(a.y, b.y);
  const Expansion cdx = exact_diff(c.x, d.x), cdy = exact_diff(c.y, d.y);
  const Expansion lhs = add(multiply(abx, abx), multiply(aby, aby));
  const Expansion rhs = add(multiply(cdx, cdx), multiply(cdy, cdy));
  return sign(add(lhs, negate(rhs)));
}

}  // namespace predicate_paths

// ---------------------------------------------------------------------------
// The adaptive predicates.

namespace {

/// Exact expansion of the 2x2 determinant p*q - r*s of doubles (4 components).
inline int two_by_two(double p, double q, double r, double s, double* out) {
  double x1, x0, y1, y0;
  two_product(p, q, x1, x0);
  two_product(r, s, y1, y0);
  const double left[2] = {x0, x1};
  const double right[2] = {-y0, -y1};
  return expansion_sum(2, left, 2, right, out);
}

int orient2d_adaptive(Vec2 a, Vec2 b, Vec2 c, double detsum) {
  const double acx = a.x - c.x, bcx = b.x - c.x, acy = a.y - c.y, bcy = b.y - c.y;
  // Stage 2: the determinant of the rounded differences, exactly.
  double bexp[4];
  const int blen = two_by_two(acx, bcy, acy, bcx, bexp);
  double det = estimate(blen, bexp);
  double errbound = kCcwErrBoundB * detsum;
  if (det >= errbound || -det >= errbound) return sign_of(det);
  const double acxt = diff_tail(a.x, c.x, acx), bcxt = diff_tail(b.x, c.x, bcx);
  const double acyt = diff_tail(a.y, c.y, acy), bcyt = diff_tail(b.y, c.y, bcy);
  // All differences exact: the stage-2 expansion is the true determinant.
  if (acxt == 0.0 && acyt == 0.0 && bcxt == 0.0 && bcyt == 0.0) return expansion_sign(blen, bexp);
  // First-order correction by the differences' tails (Shewchuk's stage C):
  // (acx + acxt)(bcy + bcyt) - (acy + acyt)(bcx + bcxt) minus the stage-2
  // value is acx*bcyt + bcy*acxt - acy*bcxt - bcx*acyt plus tail*tail terms,
  // which the C bound covers.
  errbound = kCcwErrBoundC * detsum + kResultErrBound * std::fabs(det);
  det += (acx * bcyt + bcy * acxt) - (acy * bcxt + bcx * acyt);
  if (det >= errbound || -det >= errbound) return sign_of(det);
  return predicate_paths::orient2d_expansion(a, b, c);
}

int incircle_adaptive(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double permanent) {
  const double adx = a.x - d.x, bdx = b.x - d.x, cdx = c.x - d.x;
  const double ady = a.y - d.y, bdy = b.y - d.y, cdy = c.y - d.y;
  // Stage 2: lift * cross for each of a, b, c from the rounded differences,
  // as exact expansions; lengths 4 -> 8 -> 16 (two scalings) -> 32 per term.
  auto term = [](double dx, double dy, const double* cross, int clen, double* out) {
    double t1[8], t2[16], u1[8], u2[16];
    const int l1 = scale_expansion(clen, cross, dx, t1);
    const int l2 = scale_expansion(l1, t1, dx, t2);
    const int m1 = scale_expansion(clen, cross, dy, u1);
    const int m2 = scale_expansion(m1, u1, dy, u2);
    return expansion_sum(l2, t2, m2, u2, out);
  };
  double bc[4], ca[4], ab[4];
  const int bclen = two_by_two(bdx, cdy, cdx, bdy, bc);
  const int calen = two_by_two(cdx, ady, adx, cdy, ca);
  const int ablen = two_by_two(adx, bdy, bdx, ady, ab);
  double adet[32], bdet[32], cdet[32], abdet[64], fin[96];
  const int alen = term(adx, ady, bc, bclen, adet);
  const int blen = term(bdx, bdy, ca, calen, bdet);
  const int clen = term(cdx, cdy, ab, ablen, cdet);
  const int ablen2 = expansion_sum(alen, adet, blen, bdet, abdet);
  const int finlen = expansion_sum(ablen2, abdet, clen, cdet, fin);
  const double det = estimate(finlen, fin);
  const double errbound = kIccErrBoundB * permanent;
  if (det >= errbound || -det >= errbound) return sign_of(det);
  if (diff_tail(a.x, d.x, adx) == 0.0 && diff_tail(a.y, d.y, ady) == 0.0 && diff_tail(b.x, d.x, bdx) == 0.0 &&
      diff_tail(b.y, d.y, bdy) == 0.0 && diff_tail(c.x, d.x, cdx) == 0.0 && diff_tail(c.y, d.y, cdy) == 0.0) {
    return expansion_sign(finlen, fin);
  }
  return predicate_paths::incircle_expansion(a, b, c, d);
}

/// Sign of sum_k sgn_k * (p_k - q_k) * (r_k - s_k) for up to four terms, the
/// shape of the dot-product and distance predicates. Stage 1 filter, then
/// the exact expansion of the rounded differences when those were exact,
/// else the caller's fully exact path.
struct ProductTerm {
  double p, q, r, s;
  bool negative;
};

template <std::size_t N>
int product_sum_rounded(const std::array<ProductTerm, N>& terms, bool& decided) {
  static_assert(N == 2 || N == 4);
  double det = 0.0, permanent = 0.0;
  bool exact_diffs = true;
  std::array<double, 2 * N> d{};
  for (std::size_t k = 0; k < N; ++k) {
    d[2 * k] = terms[k].p - terms[k].q;
    d[2 * k + 1] = terms[k].r - terms[k].s;
    exact_diffs = exact_diffs && diff_tail(terms[k].p, terms[k].q, d[2 * k]) == 0.0 &&
                  diff_tail(terms[k].r, terms[k].s, d[2 * k + 1]) == 0.0;
    const double t = d[2 * k] * d[2 * k + 1];
    det += terms[k].negative ? -t : t;
    permanent += std::fabs(t);
  }
  const double errbound = (N == 2 ? kCcwErrBoundA : kSum4ErrBound) * permanent;
  decided = true;
  if (det > errbound || -det > errbound) return sign_of(det);
  if (permanent == 0.0) return 0;  // every term is exactly zero (a zero difference)
  if (!exact_diffs) {
    decided = false;
    return 0;
  }
  // The differences are exact: sum the products' exact two-component forms.
  std::array<double, 4 * N> acc{}, tmp{};
  int len = 0;
  for (std::size_t k = 0; k < N; ++k) {
    double x, y;
    two_product(d[2 * k], d[2 * k + 1], x, y);
    const double pr[2] = {terms[k].negative ? -y : y, terms[k].negative ? -x : x};
    const int nl = expansion_sum(len, acc.data(), 2, pr, tmp.data());
    std::copy(tmp.begin(), tmp.begin() + nl, acc.begin());
    len = nl;
  }
  return expansion_sign(len, acc.data());
}

}  // namespace

int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  if (!(safe(a.x) && safe(a.y) && safe(b.x) && safe(b.y) && safe(c.x) && safe(c.y))) {
    return predicate_paths::orient2d_bigint(a, b, c);
  }
  const double detleft = (a.x - c.x) * (b.y - c.y);
  const double detright = (a.y - c.y) * (b.x - c.x);
  const double det = detleft - detright;
  double detsum;
  // When the two products have opposite signs (or one is zero) the sign of
  // their difference is certain: rounding never changes a product's sign,
  // and in the safe range never turns a nonzero product into zero.
  if (detleft > 0.0) {
    if (detright <= 0.0) return sign_of(det);
    detsum = detleft + detright;
  } else if (detleft < 0.0) {
    if (detright >= 0.0) return sign_of(det);
    detsum = -detleft - detright;
  } else {
    return sign_of(det);
  }
  const double errbound = kCcwErrBoundA * detsum;
  if (det >= errbound || -det >= errbound) return sign_of(det);
  return orient2d_adaptive(a, b, c, detsum);
}

int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (!(safe(a.x) && safe(a.y) && safe(b.x) && safe(b.y) && safe(c.x) && safe(c.y) && safe(d.x) &&
        safe(d.y))) {
    return predicate_paths::incircle_bigint(a, b, c, d);
  }
  const double adx = a.x - d.x, bdx = b.x - d.x, cdx = c.x - d.x;
  const double ady = a.y - d.y, bdy = b.y - d.y, cdy = c.y - d.y;
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * alift +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * blift +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * clift;
  const double errbound = kIccErrBoundA * permanent;
  if (det > errbound || -det > errbound) return sign_of(det);
  if (permanent == 0.0) return 0;  // every term has a zero factor, exactly
  return incircle_adaptive(a, b, c, d, permanent);
}

int diametral_sign(Vec2 a, Vec2 b, Vec2 c) {
  if (!(safe(a.x) && safe(a.y) && safe(b.x) && safe(b.y) && safe(c.x) && safe(c.y))) {
    return predicate_paths::diametral_bigint(a, b, c);
  }
  bool decided = false;
  const int s = product_sum_rounded(std::array<ProductTerm, 2>{ProductTerm{a.x, c.x, b.x, c.x, false},
                                                               ProductTerm{a.y, c.y, b.y, c.y, false}},
                                    decided);
  return decided ? s : predicate_paths::diametral_expansion(a, b, c);
}

int compare_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (!(safe(a.x) && safe(a.y) && safe(b.x) && safe(b.y) && safe(c.x) && safe(c.y) && safe(d.x) &&
        safe(d.y))) {
    return predicate_paths::compare_distance_bigint(a, b, c, d);
  }
  bool decided = false;
  const int s = product_sum_rounded(std::array<ProductTerm, 4>{ProductTerm{a.x, b.x, a.x, b.x, false},
                                                               ProductTerm{a.y, b.y, a.y, b.y, false},
                                                               ProductTerm{c.x, d.x, c.x, d.x, true},
                                                               ProductTerm{c.y, d.y, c.y, d.y, true}},
                                    decided);
  return decided ? s : predicate_paths::compare_distance_expansion(a, b, c, d);
}

}  // namespace navcore::detail
