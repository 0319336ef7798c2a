#pragma once
// Branch-light replacements for std::log and std::atan2 on the ballistic hot path (the table
// lookup must reach 10 million descents per second). Both are accurate to about 1e-10 absolute,
// far below the interpolation error they feed into; tests/risk/descent/ballistic_test.cpp checks
// them.

#include <cmath>
#include <cstdint>
#include <cstring>

namespace riskplan::detail {

/// Natural logarithm of a positive, normal, finite x (absolute error < 1e-10).
inline double fast_log(double x) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  int exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  bits = (bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
  double m = 0.0;
  std::memcpy(&m, &bits, sizeof m);  // mantissa in [1, 2)
  if (m > 1.4142135623730951) {
    m *= 0.5;
    ++exponent;
  }
  // ln m = 2 atanh(z), z = (m - 1) / (m + 1), |z| < 0.172: the series to z^13 suffices.
  const double z = (m - 1.0) / (m + 1.0);
  const double z2 = z * z;
  const double series =
      2.0 +
      z2 * (2.0 / 3 +
            z2 * (2.0 / 5 + z2 * (2.0 / 7 + z2 * (2.0 / 9 + z2 * (2.0 / 11 + z2 * (2.0 / 13))))));
  return z * series + exponent * 0.6931471805599453;
}

/// atan2(y, x) for x >= 0 (the right half plane; absolute error < 1e-9).
inline double fast_atan2_right(double y, double x) {
  const double ay = std::abs(y);
  if (!(ay > 0.0))
    return 0.0;
  if (!(x > 0.0))
    return y > 0 ? 1.5707963267948966 : -1.5707963267948966;
  const bool swap = ay > x;
  const double r = swap ? x / ay : ay / x;  // in [0, 1]
  // atan r = pi/6 + atan((sqrt3 r - 1) / (r + sqrt3)) brings r into [0, tan(pi/12)].
  const bool reduce = r > 0.2679491924311227;
  const double t = reduce ? (r * 1.7320508075688772 - 1.0) / (r + 1.7320508075688772) : r;
  const double t2 = t * t;
  double a =
      t *
      (1.0 + t2 * (-1.0 / 3 +
                   t2 * (1.0 / 5 +
                         t2 * (-1.0 / 7 + t2 * (1.0 / 9 + t2 * (-1.0 / 11 + t2 * (1.0 / 13)))))));
  if (reduce)
    a += 0.5235987755982988;
  if (swap)
    a = 1.5707963267948966 - a;
  return y < 0 ? -a : a;
}

}  // namespace riskplan::detail
