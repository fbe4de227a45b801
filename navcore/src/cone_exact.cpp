// cone_exact.cpp: the 256-bit fixed-point constants behind cone_exact.h.
//
// cos and sin of π·k/(2M) are computed from scratch in unsigned fixed point
// with 256 fractional bits (no libm, no long double), so their error bound is
// a property of this file and not of the platform:
//   * π by Machin's formula 16·atan(1/5) - 4·atan(1/239); every truncating
//     operation errs by at most one unit in the last place (ulp = 2^-256), and
//     the at most 75 terms give |π - π~| < 2000 ulp.
//   * the angle is reduced exactly to a quadrant q and r = π·rem/(2M) in
//     [0, π/2): error below 1001 ulp.
//   * Taylor series of cos r and sin r (at most ~35 terms each, every term
//     smaller than the one before after the first): error below 3000 ulp.
// The documented bound, 2^20 ulp = 2^-236, leaves a factor of more than 256.
#include "cone_exact.h"

#include <cmath>
#include <numbers>

namespace navcore::detail {
namespace {

/// Unsigned fixed point: w[0..3] fraction (little-endian), w[4] integer part.
constexpr int kLimbs = 5;
struct Fx {
  std::uint64_t w[kLimbs] = {};
};

/// Error bound of the constants, in ulps of 2^-256 (see the file comment).
constexpr unsigned kConstantErrorBits = 20;

Fx fx_int(std::uint64_t v) {
  Fx r;
  r.w[kLimbs - 1] = v;
  return r;
}

bool fx_is_zero(const Fx& a) {
  for (std::uint64_t w : a.w)
    if (w != 0) return false;
  return true;
}

Fx fx_add(const Fx& a, const Fx& b) {
  Fx r;
  u128 carry = 0;
  for (int j = 0; j < kLimbs; ++j) {
    const u128 t = static_cast<u128>(a.w[j]) + b.w[j] + carry;
    r.w[j] = static_cast<std::uint64_t>(t);
    carry = t >> 64;
  }
  return r;
}

/// a - b, requires a >= b.
Fx fx_sub(const Fx& a, const Fx& b) {
  Fx r;
  std::uint64_t borrow = 0;
  for (int j = 0; j < kLimbs; ++j) {
    const std::uint64_t bj = b.w[j] + borrow;
    const bool wrap = (bj < borrow);  // b.w[j] + borrow overflowed
    r.w[j] = a.w[j] - bj;
    borrow = (wrap || a.w[j] < bj) ? 1 : 0;
  }
  return r;
}

Fx fx_mul_small(const Fx& a, std::uint64_t m) {
  Fx r;
  u128 carry = 0;
  for (int j = 0; j < kLimbs; ++j) {
    const u128 t = static_cast<u128>(a.w[j]) * m + carry;
    r.w[j] = static_cast<std::uint64_t>(t);
    carry = t >> 64;
  }
  return r;
}

/// a / d, truncated (error below one ulp).
Fx fx_div_small(const Fx& a, std::uint64_t d) {
  Fx r;
  u128 rem = 0;
  for (int j = kLimbs - 1; j >= 0; --j) {
    const u128 cur = (rem << 64) | a.w[j];
    r.w[j] = static_cast<std::uint64_t>(cur / d);
    rem = cur % d;
  }
  return r;
}

/// a·b, truncated (error below one ulp); the values used here stay below 4.
Fx fx_mul(const Fx& a, const Fx& b) {
  std::uint64_t p[2 * kLimbs] = {};
  for (int i = 0; i < kLimbs; ++i) {
    u128 carry = 0;
    for (int j = 0; j < kLimbs; ++j) {
      const u128 t = static_cast<u128>(a.w[i]) * b.w[j] + p[i + j] + carry;
      p[i + j] = static_cast<std::uint64_t>(t);
      carry = t >> 64;
    }
    p[i + kLimbs] = static_cast<std::uint64_t>(carry);
  }
  // The product has 8 fractional limbs; keep 4 of them.
  Fx r;
  for (int j = 0; j < kLimbs; ++j) r.w[j] = p[j + kLimbs - 1];
  return r;
}

/// atan(1/k) = sum (-1)^n / ((2n+1) k^(2n+1)).
Fx atan_inverse(std::uint64_t k) {
  Fx pos, neg;
  Fx t = fx_div_small(fx_int(1), k);  // k^-(2n+1)
  for (std::uint64_t n = 0;; ++n) {
    const Fx term = fx_div_small(t, 2 * n + 1);
    if (fx_is_zero(term)) break;
    if (n % 2 == 0)
      pos = fx_add(pos, term);
    else
      neg = fx_add(neg, term);
    t = fx_div_small(t, k * k);
  }
  return fx_sub(pos, neg);
}

const Fx& fx_pi() {
  static const Fx pi = fx_sub(fx_mul_small(atan_inverse(5), 16), fx_mul_small(atan_inverse(239), 4));
  return pi;
}

/// cos r and sin r for 0 < r < π/2 by their Taylor series, the positive and
/// negative terms summed apart so that every operation stays unsigned.
void fx_cos_sin(const Fx& r, Fx* cos_out, Fx* sin_out) {
  const Fx r2 = fx_mul(r, r);
  Fx pos = fx_int(1), neg;
  Fx t = fx_int(1);
  for (std::uint64_t k = 1;; ++k) {
    t = fx_div_small(fx_mul(t, r2), (2 * k - 1) * (2 * k));
    if (fx_is_zero(t)) break;
    if (k % 2 == 1)
      neg = fx_add(neg, t);
    else
      pos = fx_add(pos, t);
  }
  *cos_out = fx_sub(pos, neg);
  pos = r;
  neg = Fx{};
  t = r;
  for (std::uint64_t k = 1;; ++k) {
    t = fx_div_small(fx_mul(t, r2), (2 * k) * (2 * k + 1));
    if (fx_is_zero(t)) break;
    if (k % 2 == 1)
      neg = fx_add(neg, t);
    else
      pos = fx_add(pos, t);
  }
  *sin_out = fx_sub(pos, neg);
}

/// A fraction (integer limb zero) rounded to double: two roundings, within 2^-52.
double fx_to_double(const Fx& a) {
  return std::ldexp(static_cast<double>(a.w[3]), -64) + std::ldexp(static_cast<double>(a.w[2]), -128);
}

/// |m|·frac for a 256-bit fraction: a 320-bit product in units of 2^-256.
void mul_u64_frac(std::uint64_t m, const std::uint64_t frac[4], std::uint64_t out[5]) {
  u128 carry = 0;
  for (int j = 0; j < 4; ++j) {
    const u128 t = static_cast<u128>(frac[j]) * m + carry;
    out[j] = static_cast<std::uint64_t>(t);
    carry = t >> 64;
  }
  out[4] = static_cast<std::uint64_t>(carry);
}

int cmp5(const std::uint64_t a[5], const std::uint64_t b[5]) {
  for (int j = 4; j >= 0; --j)
    if (a[j] != b[j]) return a[j] < b[j] ? -1 : 1;
  return 0;
}

void add5(const std::uint64_t a[5], const std::uint64_t b[5], std::uint64_t out[5]) {
  u128 carry = 0;
  for (int j = 0; j < 5; ++j) {
    const u128 t = static_cast<u128>(a[j]) + b[j] + carry;
    out[j] = static_cast<std::uint64_t>(t);
    carry = t >> 64;
  }
}

/// a - b for a >= b.
void sub5(const std::uint64_t a[5], const std::uint64_t b[5], std::uint64_t out[5]) {
  std::uint64_t borrow = 0;
  for (int j = 0; j < 5; ++j) {
    const std::uint64_t bj = b[j] + borrow;
    const bool wrap = (bj < borrow);
    out[j] = a[j] - bj;
    borrow = (wrap || a[j] < bj) ? 1 : 0;
  }
}

std::uint64_t magnitude(i64 v) {
  return v < 0 ? 0 - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
}

}  // namespace

ConeDirection make_cone_direction(int cones, long k) {
  const long m = cones, full = 4L * m;
  const long kk = ((k % full) + full) % full;
  const long quadrant = kk / m, rem = kk % m;  // angle = quadrant·π/2 + π·rem/(2M)
  ConeDirection e;
  // Unit vectors of the quadrant's start ray, and of the ray 45° further.
  static constexpr int kAxis[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  static constexpr int kDiagonal[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  if (rem == 0 || 2 * rem == m) {
    const int(&v)[2] = rem == 0 ? kAxis[quadrant] : kDiagonal[quadrant];
    e.exact = true;
    e.ex = v[0];
    e.ey = v[1];
    const double scale = rem == 0 ? 1.0 : std::numbers::sqrt2 / 2.0;
    e.c = v[0] * scale;
    e.s = v[1] * scale;
    e.csign = v[0];
    e.ssign = v[1];
    return e;
  }
  const Fx r =
      fx_div_small(fx_mul_small(fx_pi(), static_cast<std::uint64_t>(rem)), static_cast<std::uint64_t>(2 * m));
  Fx c0, s0;
  fx_cos_sin(r, &c0, &s0);
  // Rotate (cos r, sin r) by quadrant·90°: exact swaps and sign changes.
  const Fx* cmag = nullptr;
  const Fx* smag = nullptr;
  switch (quadrant) {
    case 0:
      cmag = &c0, smag = &s0, e.csign = 1, e.ssign = 1;
      break;
    case 1:
      cmag = &s0, smag = &c0, e.csign = -1, e.ssign = 1;
      break;
    case 2:
      cmag = &c0, smag = &s0, e.csign = -1, e.ssign = -1;
      break;
    default:
      cmag = &s0, smag = &c0, e.csign = 1, e.ssign = -1;
      break;
  }
  for (int j = 0; j < 4; ++j) {
    e.cmag[j] = cmag->w[j];
    e.smag[j] = smag->w[j];
  }
  e.c = e.csign * fx_to_double(*cmag);
  e.s = e.ssign * fx_to_double(*smag);
  return e;
}

int precise_sign_dot(const ConeDirection& e, i64 dx, i64 dy) {
  if (e.exact) return sign(static_cast<i128>(e.ex) * dx + static_cast<i128>(e.ey) * dy);
  std::uint64_t p1[5], p2[5], mag[5];
  mul_u64_frac(magnitude(dx), e.cmag, p1);
  mul_u64_frac(magnitude(dy), e.smag, p2);
  const int s1 = (dx > 0 ? 1 : dx < 0 ? -1 : 0) * e.csign;
  const int s2 = (dy > 0 ? 1 : dy < 0 ? -1 : 0) * e.ssign;
  int s = 0;
  if (s1 == 0 || s2 == 0 || s1 == s2) {
    // Same signs (or one term zero): |dx|, |dy| < 2^63 and cos, sin < 1 keep the sum below 2^320.
    add5(p1, p2, mag);
    s = s1 != 0 ? s1 : s2;
  } else {
    const int c = cmp5(p1, p2);
    if (c == 0) return 0;
    if (c > 0) {
      sub5(p1, p2, mag);
      s = s1;
    } else {
      sub5(p2, p1, mag);
      s = s2;
    }
  }
  // Certified when the computed magnitude exceeds the error of the constants,
  // (|dx| + |dy|)·2^20 ulps; otherwise report "on the line" (see cone_exact.h).
  const u128 err = (static_cast<u128>(magnitude(dx)) + magnitude(dy)) << kConstantErrorBits;
  const std::uint64_t bound[5] = {static_cast<std::uint64_t>(err), static_cast<std::uint64_t>(err >> 64), 0,
                                  0, 0};
  return cmp5(mag, bound) > 0 ? s : 0;
}

ConeFrame::ConeFrame(int cones) : cones_(cones), dir_(static_cast<std::size_t>(4L * cones)) {
  std::vector<bool> filled(dir_.size(), false);
  for (int i = 0; i < cones; ++i) {
    for (long k : {4L * i, 4L * i + cones, 4L * i + 2, 4L * i + 2 - cones}) {
      const std::size_t j = idx(k);
      if (!filled[j]) {
        dir_[j] = make_cone_direction(cones, k);
        filled[j] = true;
      }
    }
  }
}

bool ConeFrame::in_cone(int i, i64 dx, i64 dy) const {
  // Left of (or on, pointing along) the clockwise boundary ...
  const int su = sign_dot(boundary_normal(i), dx, dy);
  if (su < 0) return false;
  if (su == 0 && sign_dot(boundary(i), dx, dy) <= 0) return false;
  // ... and, for cones narrower than a half-plane, strictly right of the
  // counter-clockwise boundary (with M = 2 the two boundaries are one line).
  if (cones_ == 2) return true;
  return sign_dot(boundary_normal((i + 1) % cones_), dx, dy) < 0;
}

int ConeFrame::cone_of(i64 dx, i64 dy) const {
  if (dx == 0 && dy == 0) return -1;
  // A guess from atan2 (off by far less than a cone), confirmed exactly.
  double angle = std::atan2(static_cast<double>(dy), static_cast<double>(dx));
  if (angle < 0) angle += 2 * std::numbers::pi;
  int guess = static_cast<int>(std::floor(angle / (2 * std::numbers::pi) * cones_));
  guess = guess < 0 ? 0 : guess >= cones_ ? cones_ - 1 : guess;
  for (int delta : {0, -1, 1}) {
    const int i = (guess + delta + cones_) % cones_;
    if (in_cone(i, dx, dy)) return i;
  }
  for (int i = 0; i < cones_; ++i)
    if (in_cone(i, dx, dy)) return i;
  return guess;  // unreachable: the cones partition the non-zero directions
}

}  // namespace navcore::detail
