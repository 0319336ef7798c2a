#include "riskplan/risk/harm/fatality.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {
namespace {

TEST(FatalityTest, Model001IsOneHalfAtAlphaWithSheltering6) {
  const ShelteredEnergyParams p{1e6, 34.0};
  EXPECT_NEAR(fatality_001(1e6, 6.0, p), 0.5, 1e-12);
  EXPECT_EQ(fatality_001(34.0, 2.0, p), 0.0);  // at and below beta: no fatality
  EXPECT_EQ(fatality_001(10.0, 2.0, p), 0.0);
  EXPECT_EQ(fatality_001(35.0, 0.0, p), 1.0);  // no sheltering: certain above beta
}

/// 001 eq 8 exactly as printed: the square root over alpha/beta times (beta/E)^(3/S).
double printed_001(double e, double s, double alpha, double beta) {
  const double x = std::pow(beta / e, 3.0 / s);
  const double k = std::min(1.0, x);
  return (1.0 - k) / (1.0 - 2.0 * k + std::sqrt(alpha / beta * x));
}

TEST(FatalityTest, Model001ReproducesTheNumbersOf001Section24) {
  // 001 2.4: 250 J gives 0.38 at S = 2 and 0.025 at S = 10 (beta 34 J, alpha not stated).
  // Some alpha must give both to the printed precision. With the root over alpha/beta only one
  // does (about 35.7 kJ); with eq 8 exactly as printed none does, which is why it is not used.
  const auto both_hold = [](auto f) {
    for (double alpha = 100.0; alpha < 1e8; alpha *= 1.0005) {
      const double p2 = f(alpha, 2.0), p10 = f(alpha, 10.0);
      if (p2 >= 0.375 && p2 < 0.385 && p10 >= 0.0245 && p10 < 0.0255)
        return true;
    }
    return false;
  };
  EXPECT_TRUE(both_hold([](double alpha, double s) {
    return fatality_001(250.0, s, ShelteredEnergyParams{alpha, 34.0});
  }));
  EXPECT_FALSE(
      both_hold([](double alpha, double s) { return printed_001(250.0, s, alpha, 34.0); }));
  EXPECT_NEAR(fatality_001(250.0, 2.0, {35700.0, 34.0}), 0.38, 0.005);
  EXPECT_NEAR(fatality_001(250.0, 10.0, {35700.0, 34.0}), 0.025, 0.0005);
}

TEST(FatalityTest, Model001IsMonotone) {
  const ShelteredEnergyParams p;
  double prev = -1;
  for (double e = 1.0; e < 1e7; e *= 1.3) {
    const double f = fatality_001(e, 5.0, p);
    EXPECT_GE(f, prev);
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    prev = f;
  }
  for (double e : {50.0, 500.0, 5e4}) {
    double last = 2.0;
    for (double s = 0.0; s <= 10.0; s += 0.5) {
      const double f = fatality_001(e, s, p);
      EXPECT_LE(f, last) << "decreasing in sheltering at " << e << " J, S " << s;
      // Strictly where the probability has not saturated to 1 in double precision.
      if (last < 0.999) {
        EXPECT_LT(f, last) << e << " J, S " << s;
      }
      last = f;
    }
  }
  EXPECT_THROW(fatality_001(100.0, 11.0, p), InputError);
  EXPECT_THROW(fatality_001(-1.0, 1.0, p), InputError);
  EXPECT_THROW(fatality_001(100.0, 1.0, {10.0, 34.0}), InputError);  // alpha <= beta
}

TEST(FatalityTest, Model002IsOneHalfAtAlphaWithPs05AndMonotone) {
  const ShelteredEnergyParams p{1e6, 34.0};
  EXPECT_NEAR(fatality_002(1e6, 0.5, p), 0.5, 1e-12);
  double prev = -1;
  for (double e = 1.0; e < 1e7; e *= 1.3) {
    const double f = fatality_002(e, 0.5, p);
    EXPECT_GT(f, prev);
    prev = f;
  }
  // Above beta more sheltering lowers the probability (below beta eq 2.28 does the opposite).
  double last = 2.0;
  for (double ps = 0.0; ps <= 1.0; ps += 0.05) {
    const double f = fatality_002(500.0, ps, p);
    EXPECT_LT(f, last);
    last = f;
  }
  EXPECT_EQ(fatality_002(500.0, 0.0, p), 1.0);
  EXPECT_EQ(fatality_002(20.0, 0.0, p), 0.0);
  // The FatalityModel takes 001's S and normalises it to p_s = S / 10 (002 2.9).
  EXPECT_DOUBLE_EQ(Fatality002(p).probability(500.0, 5.0), fatality_002(500.0, 0.5, p));
  EXPECT_THROW(fatality_002(500.0, 1.5, p), InputError);
}

TEST(FatalityTest, BluntCriterionFollowsTheAisMapping) {
  const BluntCriterionParams p;
  // BC = ln(E / (W^1/3 T D)), AIS = 1.33 BC + 0.6: the energy at AIS 5 is where the default
  // mortality table gives 50%.
  const double w13 = std::cbrt(75.0), t = 0.7 * w13, d = 200.0 * std::sqrt(0.005 / kPi);
  const double e_ais5 = std::exp((5.0 - 0.6) / 1.33) * w13 * t * d;
  EXPECT_NEAR(blunt_criterion(e_ais5, p), (5.0 - 0.6) / 1.33, 1e-12);
  EXPECT_NEAR(BluntCriterionFatality(p).probability(e_ais5, 0.0), 0.5, 1e-12);
  EXPECT_NEAR(mortality_from_ais(3.5, p), 0.5 * (0.09 + 0.275), 1e-15);
  EXPECT_EQ(mortality_from_ais(-3.0, p), 0.0);
  EXPECT_EQ(mortality_from_ais(9.0, p), 1.0);
  const BluntCriterionFatality bc(p);
  double prev = -1;
  for (double e = 1.0; e < 1e6; e *= 1.2) {
    const double f = bc.probability(e, 3.0);
    EXPECT_GE(f, prev);
    prev = f;
  }
  // A smaller contact area concentrates the energy: more lethal (004 Fig. 4).
  BluntCriterionParams small = p;
  small.impact_area_m2 = 0.0025;
  EXPECT_GT(BluntCriterionFatality(small).probability(2000.0, 0.0), bc.probability(2000.0, 0.0));
  BluntCriterionParams bad = p;
  bad.mortality_by_ais[3] = 0.001;  // below AIS 2's value
  EXPECT_THROW(bad.validate(), InputError);
}

TEST(FatalityTest, AwkeSplinePassesEveryRowOfTable1AndIsMonotone) {
  const AwkeFatality awke;
  for (const auto& row : AwkeFatality::kTable) {
    EXPECT_NEAR(awke.probability(row[0], 0.0), row[1], 1e-12) << row[0] << " J";
  }
  double prev = -1;
  for (double e = 0.0; e <= 300.0; e += 0.25) {
    const double f = awke.probability(e, 0.0);
    EXPECT_GE(f, prev) << e;
    prev = f;
  }
  // Zero slope at the end knots (central differences of the cubic, 1e-4 J steps).
  const double h = 1e-4;
  EXPECT_NEAR((awke.probability(43.0 + h, 0) - awke.probability(43.0, 0)) / h, 0.0, 1e-5);
  EXPECT_NEAR((awke.probability(194.0, 0) - awke.probability(194.0 - h, 0)) / h, 0.0, 1e-5);
  EXPECT_EQ(awke.probability(10.0, 0), 0.01);
  EXPECT_EQ(awke.probability(500.0, 0), 0.9);
  EXPECT_THROW(awke.probability(-1.0, 0), InputError);
}

}  // namespace
}  // namespace riskplan
