#include "riskplan/risk/descent/descent_api.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/flyaway.hpp"

namespace riskplan {
namespace {

DescentRequest talon_request() {
  DescentRequest r;
  r.model = DescentModelKind::ballistic;
  r.mass_kg = 3.75;
  r.frontal_area_m2 = 0.1;
  r.inputs.altitude_m = Distribution::fixed(100.0);
  r.inputs.airspeed_mps = Distribution::fixed(18.0);
  r.inputs.drag_coef = Distribution::fixed(0.9);
  return r;
}

TEST(DescentApiTest, ModelNamesRoundTrip) {
  for (const char* name : {"parabolic", "ballistic", "glide", "parachute", "flyaway"}) {
    EXPECT_EQ(to_string(parse_descent_model(name)), name);
  }
  try {
    parse_descent_model("tumble");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tumble"), std::string::npos);
  }
}

TEST(DescentApiTest, SingleDescentIsTheModelAtTheMeans) {
  DescentRequest r = talon_request();
  const DescentResult d = evaluate_descent(r);
  const DescentResult direct = BallisticDescent({3.75, 0.1, 1.225, kStandardGravity_mps2})
                                   .descend({100.0, 18.0, 0.0, 0.0, 0.9});
  EXPECT_NEAR(d.distance_m, direct.distance_m, 1e-9);
  EXPECT_EQ(d.method, DescentMethod::table);
  r.ballistic_method = BallisticMethod::printed_003;  // --method 003
  EXPECT_EQ(evaluate_descent(r).method, DescentMethod::printed_003);
}

TEST(DescentApiTest, MeanWindDriftIsAddedAlongAndAcrossTheTrack) {
  DescentRequest r = talon_request();
  r.inputs.heading_rad = Distribution::fixed(kPi / 2);  // flying east
  r.wind_speed_mps = Distribution::fixed(4.0);
  r.wind_from_rad = Distribution::fixed(0.0);  // from the north: pushes south = right of track
  const DescentResult calm = evaluate_descent(talon_request());
  const DescentResult d = evaluate_descent(r);
  EXPECT_NEAR(d.distance_m, calm.distance_m, 1e-9);
  EXPECT_NEAR(d.cross_m, 4.0 * calm.time_s, 1e-9);
  // Air frame by default: the wind does not change the impact velocity.
  EXPECT_NEAR(d.impact_speed_mps, calm.impact_speed_mps, 1e-12);
  r.frame = ImpactFrame::ground;
  EXPECT_NEAR(evaluate_descent(r).impact_vx_mps, std::hypot(calm.impact_vx_mps, 4.0), 1e-9);
}

TEST(DescentApiTest, SummaryQuantilesInterpolateOrderStatistics) {
  const QuantitySummary s = summarize({5.0, 1.0, 4.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.p05, 1.2);  // h = 0.2
  EXPECT_DOUBLE_EQ(s.p95, 4.8);  // h = 3.8
  EXPECT_THROW(summarize({}), InputError);
  EXPECT_THROW(summarize({1.0, std::nan("")}), InputError);
}

TEST(DescentApiTest, MonteCarloSummaryIsSeededAndCountsRejections) {
  DescentRequest r = talon_request();
  r.inputs.drag_coef = Distribution::normal(0.9, 0.5);  // P(C_D < 0) = 3.6%
  r.inputs.airspeed_mps = Distribution::normal(18.0, 3.0);
  const DescentSummary a = summarize_descent(r, 2000, 4);
  const DescentSummary b = summarize_descent(r, 2000, 4);
  EXPECT_EQ(a.samples, 2000u);
  // Binomial(2000, 0.036): mean 72, sd 8.3; 4 sd either side.
  EXPECT_NEAR(static_cast<double>(a.rejected), 72.0, 34.0);
  ASSERT_EQ(a.quantities.size(), 8u);
  const char* names[] = {"distance_m",    "cross_m",       "time_s",           "impact_speed_mps",
                         "impact_vx_mps", "impact_vy_mps", "impact_angle_deg", "impact_energy_j"};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(a.quantities[i].first, names[i]);
    EXPECT_EQ(a.quantities[i].second.mean, b.quantities[i].second.mean);
    EXPECT_LE(a.quantities[i].second.p05, a.quantities[i].second.median);
    EXPECT_LE(a.quantities[i].second.median, a.quantities[i].second.p95);
  }
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_THROW(summarize_descent(r, 0, 4), InputError);
}

TEST(DescentApiTest, FlyawayIsSummarisedFromItsDensity) {
  DescentRequest r;
  r.model = DescentModelKind::flyaway;
  r.mass_kg = 16.0;
  r.max_range_m = 20000.0;
  r.cruise_speed_mps = 21.0;
  r.sigma_va_m = 4000.0;
  r.flyaway_beta = 0.01;
  r.glide_speed_mps = 16.0;
  r.inputs.glide_ratio = Distribution::fixed(12.0);
  const DescentResult d = evaluate_descent(r);
  EXPECT_NEAR(d.distance_m, 0.99 * 10000.0 + 0.01 * 4000.0 * std::sqrt(kPi / 2), 1e-6);
  EXPECT_NEAR(d.impact_angle_rad, std::atan(1.0 / 12.0), 1e-12);
  const DescentSummary s = summarize_descent(r, 20000, 1);
  // Sample mean of the distance: sd ~ 4.5 km / sqrt(20000) = 32 m; 4 sd.
  EXPECT_NEAR(s.quantities[0].second.mean, d.distance_m, 130.0);
  EXPECT_THROW(make_descent_model(r), InputError);
}

TEST(DescentApiTest, MissingModelParametersAreNamedByTheirOption) {
  DescentRequest r = talon_request();
  r.model = DescentModelKind::glide;
  try {
    evaluate_descent(r);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--glide-speed-mps"), std::string::npos);
  }
  r.model = DescentModelKind::parachute;
  EXPECT_THROW(evaluate_descent(r), InputError);
  r.parachute_area_m2 = 1.0;
  r.deploy_delay_s = 2.0;
  EXPECT_EQ(evaluate_descent(r).method, DescentMethod::ode_then_terminal);
  r = talon_request();
  r.mass_kg = 0.0;
  EXPECT_THROW(evaluate_descent(r), InputError);
}

}  // namespace
}  // namespace riskplan
