#pragma once
// Internal to the trajectory NLP (issue 14): a forward-mode dual number with a fixed number of
// derivative directions. A value and its derivatives along N seeded directions travel together
// through the arithmetic, so the closed-form kinematics, the feasibility model and the field
// lookups give exact first derivatives (to rounding) in one pass, with no step size. With a dual
// number as its scalar T (Dual<N, Dual<N>>, both seeded along the same directions) it carries
// second derivatives too: x.d[i].d[j] = d2f / dx_i dx_j (forward over forward).
//
// Every operation computes its value with exactly the operation on T it replaces (a + b,
// sqrt(a), hypot(a, b), ...), so a Dual pass gives bit for bit the values of the double pass;
// comparisons are not defined, so a branch must say value_of(x) and picks the branch of the
// value (a one-sided derivative at a kink such as max or min).

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "riskplan/primitives/feasibility_model.hpp"  // value_of(double)

namespace riskplan::detail {

using riskplan::value_of;

template <std::size_t N, class T = double>
struct Dual {
  T v{};
  std::array<T, N> d{};

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: a constant converts implicitly, as a double would
  template <class U = T, class = std::enable_if_t<!std::is_same_v<U, double>>>
  Dual(const T& value) : v(value) {}  // NOLINT: a constant of the inner type

  /// The variable `value` seeded along direction i (at every level of nesting).
  static Dual variable(double value, std::size_t i) {
    Dual out;
    if constexpr (std::is_same_v<T, double>) {
      out.v = value;
      out.d[i] = 1.0;
    } else {
      out.v = T::variable(value, i);
      out.d[i] = T(1.0);
    }
    return out;
  }
  /// f(a) with f'(a) = slope: value f, derivatives slope x a's.
  static Dual chain(const T& f, const T& slope, const Dual& a) {
    Dual out(f);
    for (std::size_t i = 0; i < N; ++i)
      out.d[i] = slope * a.d[i];
    return out;
  }
  /// f(a, b) with partial derivatives fa and fb.
  static Dual chain(const T& f, const T& fa, const Dual& a, const T& fb, const Dual& b) {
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
    a.v = a.v + b;
    return a;
  }
  friend Dual operator+(double a, Dual b) {
    b.v = a + b.v;
    return b;
  }
  friend Dual operator-(Dual a, double b) {
    a.v = a.v - b;
    return a;
  }
  friend Dual operator-(double a, const Dual& b) {
    Dual out(a - b.v);
    for (std::size_t i = 0; i < N; ++i)
      out.d[i] = -b.d[i];
    return out;
  }
  friend Dual operator*(Dual a, double b) {
    a.v = a.v * b;
    for (std::size_t i = 0; i < N; ++i)
      a.d[i] = a.d[i] * b;
    return a;
  }
  friend Dual operator*(double a, Dual b) {
    b.v = a * b.v;
    for (std::size_t i = 0; i < N; ++i)
      b.d[i] = a * b.d[i];
    return b;
  }
  friend Dual operator/(Dual a, double b) {
    a.v = a.v / b;
    for (std::size_t i = 0; i < N; ++i)
      a.d[i] = a.d[i] / b;
    return a;
  }
  friend Dual operator/(double a, const Dual& b) {
    const T f = a / b.v;
    return chain(f, -f / b.v, b);
  }
};

template <std::size_t N, class T>
double value_of(const Dual<N, T>& x) {
  return value_of(x.v);
}

template <std::size_t N, class T>
Dual<N, T> sqrt(const Dual<N, T>& a) {
  using std::sqrt;
  const T f = sqrt(a.v);
  // The derivative of sqrt at 0 is unbounded; 0 keeps a hover (V = |hdot| = 0) finite, and the
  // NLP's bounds keep its iterates away from it.
  return Dual<N, T>::chain(f, value_of(f) > 0.0 ? 0.5 / f : T(0.0), a);
}
template <std::size_t N, class T>
Dual<N, T> sin(const Dual<N, T>& a) {
  using std::cos;
  using std::sin;
  return Dual<N, T>::chain(sin(a.v), cos(a.v), a);
}
template <std::size_t N, class T>
Dual<N, T> cos(const Dual<N, T>& a) {
  using std::cos;
  using std::sin;
  return Dual<N, T>::chain(cos(a.v), -sin(a.v), a);
}
template <std::size_t N, class T>
Dual<N, T> atan(const Dual<N, T>& a) {
  using std::atan;
  return Dual<N, T>::chain(atan(a.v), 1.0 / (1.0 + a.v * a.v), a);
}
template <std::size_t N, class T>
Dual<N, T> exp(const Dual<N, T>& a) {
  using std::exp;
  const T f = exp(a.v);
  return Dual<N, T>::chain(f, f, a);
}
template <std::size_t N, class T>
Dual<N, T> log(const Dual<N, T>& a) {
  using std::log;
  return Dual<N, T>::chain(log(a.v), 1.0 / a.v, a);
}
template <std::size_t N, class T>
Dual<N, T> hypot(const Dual<N, T>& a, const Dual<N, T>& b) {
  using std::hypot;
  const T f = hypot(a.v, b.v);
  if (value_of(f) == 0.0)
    return Dual<N, T>(0.0);
  return Dual<N, T>::chain(f, a.v / f, a, b.v / f, b);
}
template <std::size_t N, class T>
Dual<N, T> hypot(double a, const Dual<N, T>& b) {
  using std::hypot;
  const T f = hypot(a, b.v);
  return Dual<N, T>::chain(f, value_of(f) > 0.0 ? b.v / f : T(0.0), b);
}
template <std::size_t N, class T>
Dual<N, T> hypot(const Dual<N, T>& a, double b) {
  return hypot(b, a);
}

}  // namespace riskplan::detail
