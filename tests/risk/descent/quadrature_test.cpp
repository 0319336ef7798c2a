#include "riskplan/risk/descent/quadrature.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

TEST(QuadratureTest, NormalQuantileInvertsTheCdf) {
  // Acklam's approximation is good to 1e-9; the Halley step brings it to ~1e-15.
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  for (double p : {1e-10, 1e-4, 0.02, 0.1, 0.3, 0.7, 0.97, 0.999}) {
    EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 1e-12 * std::max(p, 1e-3)) << p;
  }
  EXPECT_THROW(normal_quantile(0.0), InputError);
  EXPECT_THROW(normal_quantile(1.0), InputError);
}

TEST(QuadratureTest, NormalNodesKeepTheMeanAndNearlyTheVariance) {
  const auto nodes = quadrature_nodes(Distribution::normal(0.9, 0.2), 16);
  ASSERT_EQ(nodes.size(), 16u);
  double sum = 0.0, mean = 0.0, var = 0.0;
  for (const auto& n : nodes)
    sum += n.weight, mean += n.weight * n.value;
  for (const auto& n : nodes)
    var += n.weight * (n.value - mean) * (n.value - mean);
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(mean, 0.9, 1e-15);
  // Conditional means lose the within-stratum variance: a few percent for 16 strata, never more.
  EXPECT_LT(var, 0.04);
  EXPECT_GT(var, 0.95 * 0.04);
  for (std::size_t i = 1; i < nodes.size(); ++i)
    EXPECT_GT(nodes[i].value, nodes[i - 1].value);
}

TEST(QuadratureTest, UniformAndFixedNodes) {
  const auto u = quadrature_nodes(Distribution::uniform(0.0, 2.0), 4);
  ASSERT_EQ(u.size(), 4u);
  EXPECT_DOUBLE_EQ(u[0].value, 0.25);
  EXPECT_DOUBLE_EQ(u[3].value, 1.75);
  const auto f = quadrature_nodes(Distribution::fixed(3.0), 10);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].value, 3.0);
  EXPECT_EQ(f[0].weight, 1.0);
  EXPECT_EQ(quadrature_nodes(Distribution::normal(1.0, 0.0), 8).size(), 1u);
  EXPECT_DOUBLE_EQ(quadrature_span(Distribution::uniform(0.0, 2.0), 4), 1.5);
  EXPECT_THROW(quadrature_nodes(Distribution::fixed(1.0), 0), InputError);
  EXPECT_THROW(quadrature_nodes(Distribution::normal(1.0, -1.0), 4), InputError);
}

}  // namespace
}  // namespace riskplan
