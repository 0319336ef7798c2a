#pragma once
// Seeded random numbers and the parameter distributions of the source documents. Every draw in
// riskplan goes through Rng so that the same seed gives the same numbers on every platform (the
// standard library's distributions are not portable, so the transforms are written here).

#include <cstdint>
#include <random>
#include <string>

namespace riskplan {

/// A seeded 64-bit Mersenne Twister with portable uniform and normal draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, both values used).
  double normal();
  /// Normal with the given mean and standard deviation.
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// A seed for an independent child stream, e.g. one per thread or per sample block.
  std::uint64_t split() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// A scalar parameter that is either known or uncertain: fixed value, N(mean, std) or U(lo, hi).
/// The tables of 001 (Table 2) and 003 (Table I) give parameters in these three forms.
struct Distribution {
  enum class Kind { fixed, normal, uniform };
  Kind kind = Kind::fixed;
  double a = 0.0;  ///< fixed: the value; normal: mean; uniform: lower bound
  double b = 0.0;  ///< fixed: unused; normal: standard deviation (>= 0); uniform: upper bound

  static Distribution fixed(double value) { return {Kind::fixed, value, 0.0}; }
  static Distribution normal(double mean, double stddev) { return {Kind::normal, mean, stddev}; }
  static Distribution uniform(double lo, double hi) { return {Kind::uniform, lo, hi}; }

  /// Expected value.
  double mean() const;
  /// Standard deviation.
  double stddev() const;
  /// One draw.
  double sample(Rng& rng) const;
  /// Throws InputError naming `what` for non-finite parameters, negative std or hi < lo.
  void validate(const std::string& what) const;
  /// "N(0.9, 0.2)", "U(0, 15)" or "3.75".
  std::string to_string() const;

  bool operator==(const Distribution&) const = default;
};

}  // namespace riskplan
