#include "riskplan/core/random.hpp"

#include <cmath>
#include <sstream>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {

double Rng::uniform() {
  // 53 random bits -> a double in [0, 1); identical on every platform, unlike
  // std::uniform_real_distribution.
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0)
    u1 = uniform();  // log(0) is undefined; the retry keeps the stream seeded
  const double u2 = uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  spare_ = radius * std::sin(2.0 * kPi * u2);
  has_spare_ = true;
  return radius * std::cos(2.0 * kPi * u2);
}

double Distribution::mean() const {
  switch (kind) {
    case Kind::fixed:
    case Kind::normal:
      return a;
    case Kind::uniform:
      return 0.5 * (a + b);
  }
  return a;
}

double Distribution::stddev() const {
  switch (kind) {
    case Kind::fixed:
      return 0.0;
    case Kind::normal:
      return b;
    case Kind::uniform:
      return (b - a) / std::sqrt(12.0);
  }
  return 0.0;
}

double Distribution::sample(Rng& rng) const {
  switch (kind) {
    case Kind::fixed:
      return a;
    case Kind::normal:
      return rng.normal(a, b);
    case Kind::uniform:
      return rng.uniform(a, b);
  }
  return a;
}

void Distribution::validate(const std::string& what) const {
  require_finite(a, what);
  switch (kind) {
    case Kind::fixed:
      return;
    case Kind::normal:
      require_non_negative(b, what + " standard deviation");
      return;
    case Kind::uniform:
      require_finite(b, what + " upper bound");
      if (b < a) {
        throw InputError(what + ": uniform upper bound " + format_exact(b) +
                         " is below the lower bound " + format_exact(a));
      }
      return;
  }
}

std::string Distribution::to_string() const {
  std::ostringstream out;
  out.precision(6);
  switch (kind) {
    case Kind::fixed:
      out << a;
      break;
    case Kind::normal:
      out << "N(" << a << ", " << b << ")";
      break;
    case Kind::uniform:
      out << "U(" << a << ", " << b << ")";
      break;
  }
  return out.str();
}

}  // namespace riskplan
