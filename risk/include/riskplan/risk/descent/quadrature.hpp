#pragma once
// Deterministic discretisation of the parameter distributions (core/random.hpp) into weighted
// nodes, used where the impact kernel is built without Monte Carlo noise (004 eq 6 sums over
// sampled drop times the same way, e.g. 40 samples of C_d,p in 004 Fig. 2).

#include <cstddef>
#include <vector>

#include "riskplan/core/random.hpp"

namespace riskplan {

/// A value with its probability weight.
struct WeightedValue {
  double value = 0.0;
  double weight = 0.0;
};

/// Inverse of the standard normal CDF for p in (0, 1) (Acklam's rational approximation refined
/// by one Halley step; relative error below 1e-13). Throws InputError outside (0, 1).
double normal_quantile(double p);

/// Standard normal CDF.
double normal_cdf(double x);

/// n equal-probability strata of the distribution, each represented by its conditional mean, so
/// the mean is exact and the variance is slightly low (by ~1/n^2 relative for a normal); weights
/// 1/n. A fixed distribution, or a normal with zero spread, gives one node of weight 1. Throws
/// InputError for n = 0 or an invalid distribution.
std::vector<WeightedValue> quadrature_nodes(const Distribution& distribution, std::size_t n);

/// Quadrature nodes of a distribution conditioned on x >= lower, and the probability it puts
/// below lower.
struct ConditionedNodes {
  std::vector<WeightedValue> nodes;  ///< weights sum to 1 (empty when rejected == 1)
  double rejected = 0.0;             ///< P(x < lower)
};

/// n equal-probability strata of the distribution conditioned on x >= lower (conditional means,
/// weights 1/n), so quadrature treats an unphysical tail exactly as Monte Carlo rejection does:
/// the tail's probability is reported and the rest renormalised. lower = -infinity is
/// quadrature_nodes. Throws InputError for n = 0, NaN lower or an invalid distribution.
ConditionedNodes quadrature_nodes_above(const Distribution& distribution, std::size_t n,
                                        double lower);

/// Width over which quadrature_nodes(distribution, n) spreads its nodes: 0 for a fixed value, the
/// distance between the outer conditional means for the others (used to choose node counts).
double quadrature_span(const Distribution& distribution, std::size_t n);

}  // namespace riskplan
