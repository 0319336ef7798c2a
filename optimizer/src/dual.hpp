#pragma once
// Internal to the trajectory NLP (issue 14 part 1): a forward-mode dual number with a fixed
// number of derivative directions. A value and its derivatives along N seeded directions travel
// together through the arithmetic, so the closed-form kinematics, the feasibility model and the
// field lookups give exact first derivatives (to rounding) in one pass, with no step size.
//
// Every operation computes its value with exactly the double operation it replaces (a + b,
// std::sqrt(a), std::hypot(a, b), ...), so a Dual pass gives bit-for-bit the values of the double
// pass; comparisons are not defined, so a branch must say value_of(x) and picks the branch of
// the value (a one-sided derivative at a kink such as max or min).

#include <array>
#include <cmath>
#include <cstddef>

namespace riskplan::detail {

template <std::size_t N>
struct Dual {
  double v = 0.0;
  std::array<double, N> d{};

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: a constant converts implicitly, as a double would

  /// The variable `value` seeded along direction i.
  static Dual variable(double value, std::size_t i) {
    Dual out(value);
    out.d[i] = 1.0;
    return out;
  }
  /// f(a) with f'(a) = slope: value f, derivatives slope x a's.
  static Dual chain(double f, double slope, const Dual& a) {
    Dual out(f);
    for (std::size_t i = 0; i < N; ++i)
      out.d[i] = slope * a.d[i];
    return out;
  }
  /// f(a, b) with partial derivatives fa and fb.
  static Dual chain(double f, double fa, const Dual& a, double fb, const Dual& b) {
    Dual out(f);
    for (std::size_t i = 0; i < N; ++i)
      out.d[i] = fa * a.d[i] + fb * b.d[i];
    return out;
  }

  Dual& operator+=(const Dual& b) {
    v += b.v;
    for (std::size_t i = 0; i < N; ++i)
      d[i] += b.d[i];
    return *this;
  }
  Dual& operator-=(const Dual& b) {
    v -= b.v;
    for (std::size_t i = 0; i < N; ++i)
      d[i] -= b.d[i];
    return *this;
  }
  Dual& operator*=(const Dual& b) { return *this = *this * b; }
  Dual& operator/=(const Dual& b) { return *this = *this / b; }

  friend Dual operator-(const Dual& a) {
    Dual out(-a.v);
    for (std::size_t i = 0; i < N; ++i)
      out.d[i] = -a.d[i];
    return out;
  }
  friend Dual operator+(Dual a, const Dual& b) { return a += b; }
  friend Dual operator-(Dual a, const Dual& b) { return a -= b; }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual out(a.v * b.v);
    for (std::size_t i = 0; i < N; ++i)
      out.d[i] = a.d[i] * b.v + a.v * b.d[i];
    return out;
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    Dual out(a.v / b.v);
    for (std::size_t i = 0; i < N; ++i)
      out.d[i] = (a.d[i] - out.v * b.d[i]) / b.v;
    return out;
  }
  // Mixed with a double: the double is a constant (no derivative work on its side).
  friend Dual operator+(Dual a, double b) {
    a.v += b;
    return a;
  }
  friend Dual operator+(double a, Dual b) {
    b.v = a + b.v;
    return b;
  }
  friend Dual operator-(Dual a, double b) {
    a.v -= b;
    return a;
  }
  friend Dual operator-(double a, const Dual& b) {
    Dual out(a - b.v);
    for (std::size_t i = 0; i < N; ++i)
      out.d[i] = -b.d[i];
    return out;
  }
  friend Dual operator*(Dual a, double b) {
    a.v *= b;
    for (std::size_t i = 0; i < N; ++i)
      a.d[i] *= b;
    return a;
  }
  friend Dual operator*(double a, Dual b) {
    b.v = a * b.v;
    for (std::size_t i = 0; i < N; ++i)
      b.d[i] = a * b.d[i];
    return b;
  }
  friend Dual operator/(Dual a, double b) {
    a.v /= b;
    for (std::size_t i = 0; i < N; ++i)
      a.d[i] /= b;
    return a;
  }
  friend Dual operator/(double a, const Dual& b) {
    const double f = a / b.v;
    return chain(f, -f / b.v, b);
  }
};

inline double value_of(double x) {
  return x;
}
template <std::size_t N>
double value_of(const Dual<N>& x) {
  return x.v;
}

template <std::size_t N>
Dual<N> sqrt(const Dual<N>& a) {
  const double f = std::sqrt(a.v);
  // The derivative of sqrt at 0 is unbounded; 0 keeps a hover (V = |hdot| = 0) finite, and the
  // NLP's bounds keep its iterates away from it.
  return Dual<N>::chain(f, f > 0.0 ? 0.5 / f : 0.0, a);
}
template <std::size_t N>
Dual<N> sin(const Dual<N>& a) {
  return Dual<N>::chain(std::sin(a.v), std::cos(a.v), a);
}
template <std::size_t N>
Dual<N> cos(const Dual<N>& a) {
  return Dual<N>::chain(std::cos(a.v), -std::sin(a.v), a);
}
template <std::size_t N>
Dual<N> atan(const Dual<N>& a) {
  return Dual<N>::chain(std::atan(a.v), 1.0 / (1.0 + a.v * a.v), a);
}
template <std::size_t N>
Dual<N> exp(const Dual<N>& a) {
  const double f = std::exp(a.v);
  return Dual<N>::chain(f, f, a);
}
template <std::size_t N>
Dual<N> log(const Dual<N>& a) {
  return Dual<N>::chain(std::log(a.v), 1.0 / a.v, a);
}
/// a^p for a constant exponent; a > 0 where the derivative is used.
template <std::size_t N>
Dual<N> pow(const Dual<N>& a, double p) {
  const double f = std::pow(a.v, p);
  return Dual<N>::chain(f, a.v != 0.0 ? p * f / a.v : 0.0, a);
}
template <std::size_t N>
Dual<N> hypot(const Dual<N>& a, const Dual<N>& b) {
  const double f = std::hypot(a.v, b.v);
  if (f == 0.0)
    return Dual<N>(0.0);
  return Dual<N>::chain(f, a.v / f, a, b.v / f, b);
}
template <std::size_t N>
Dual<N> hypot(double a, const Dual<N>& b) {
  const double f = std::hypot(a, b.v);
  return Dual<N>::chain(f, f > 0.0 ? b.v / f : 0.0, b);
}
template <std::size_t N>
Dual<N> hypot(const Dual<N>& a, double b) {
  return hypot(b, a);
}
template <std::size_t N>
Dual<N> abs(const Dual<N>& a) {
  return a.v < 0.0 ? -a : a;
}
/// The larger (smaller) of two; at a tie the first, with its derivative.
template <std::size_t N>
Dual<N> max(const Dual<N>& a, const Dual<N>& b) {
  return a.v >= b.v ? a : b;
}
template <std::size_t N>
Dual<N> min(const Dual<N>& a, const Dual<N>& b) {
  return a.v <= b.v ? a : b;
}

}  // namespace riskplan::detail
