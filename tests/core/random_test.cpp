#include "riskplan/core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differs = differs || (x != c.normal());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, UniformStaysInHalfOpenUnitInterval) {
  Rng rng(7);
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Rng, NormalHasUnitMomentsWithinSamplingError) {
  Rng rng(123);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  // Standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032; allow 5 of them.
  EXPECT_NEAR(mean, 0.0, 0.011);
  EXPECT_NEAR(var, 1.0, 0.016);
}

TEST(Distribution, MomentsOfEachKind) {
  EXPECT_DOUBLE_EQ(Distribution::fixed(3.75).mean(), 3.75);
  EXPECT_DOUBLE_EQ(Distribution::fixed(3.75).stddev(), 0.0);
  EXPECT_DOUBLE_EQ(Distribution::normal(0.9, 0.2).stddev(), 0.2);
  EXPECT_DOUBLE_EQ(Distribution::uniform(0.0, 15.0).mean(), 7.5);
  EXPECT_NEAR(Distribution::uniform(0.0, 12.0).stddev(), 12.0 / std::sqrt(12.0), 1e-15);
}

TEST(Distribution, UniformSamplesStayInBounds) {
  Rng rng(5);
  const auto d = Distribution::uniform(2.0, 3.0);
  for (int i = 0; i < 10000; ++i) {
    const double x = d.sample(rng);
    ASSERT_GE(x, 2.0);
    ASSERT_LT(x, 3.0);
  }
}

TEST(Distribution, ValidateRefusesBadParametersNamingThem) {
  EXPECT_THROW(Distribution::normal(1.0, -0.1).validate("glide_ratio"), InputError);
  EXPECT_THROW(Distribution::uniform(5.0, 1.0).validate("initial_speed_mps"), InputError);
  EXPECT_THROW(Distribution::fixed(std::nan("")).validate("mass"), InputError);
  try {
    Distribution::normal(1.0, -0.1).validate("glide_ratio");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("glide_ratio"), std::string::npos);
  }
}

TEST(Distribution, ToStringReadsLikeThePapersTables) {
  EXPECT_EQ(Distribution::normal(0.9, 0.2).to_string(), "N(0.9, 0.2)");
  EXPECT_EQ(Distribution::uniform(0, 15).to_string(), "U(0, 15)");
  EXPECT_EQ(Distribution::fixed(3.75).to_string(), "3.75");
}

}  // namespace
}  // namespace riskplan
