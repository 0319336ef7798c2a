#include "riskplan/risk/descent/descent.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/ode.hpp"

namespace riskplan {
namespace {

constexpr double kG = kStandardGravity_mps2;

TEST(DescentTest, ParabolaConservesEnergyAndMatchesKinematics) {
  const ParabolicDescent model({2.0, kG});
  for (double vy : {-6.0, 0.0, 4.0}) {
    const DescentResult r = model.descend({40.0, 15.0, vy, 1.0});
    // h = v_y t + g t^2 / 2 and x = v_x t, to rounding.
    EXPECT_NEAR(vy * r.time_s + 0.5 * kG * r.time_s * r.time_s, 40.0, 1e-10);
    EXPECT_NEAR(r.distance_m, 15.0 * r.time_s, 1e-10);
    // Drag-free: kinetic energy gained equals potential energy lost.
    EXPECT_NEAR(r.impact_energy_j, 0.5 * 2.0 * (15.0 * 15.0 + vy * vy) + 2.0 * kG * 40.0, 1e-9);
    EXPECT_NEAR(r.impact_angle_rad, std::atan2(r.impact_vy_mps, 15.0), 1e-12);
    EXPECT_EQ(r.method, DescentMethod::closed_form);
  }
}

TEST(DescentTest, GlideTravelsGlideRatioTimesHeight) {
  const GlideDescent model({16.0, 16.0});  // Penguin C (004 Table 2)
  const DescentResult r = model.descend({100.0, 21.0, 0.0, 0.0, 0.9, 12.0});
  EXPECT_DOUBLE_EQ(r.distance_m, 1200.0);  // 004 2.2.2: x = gamma y
  EXPECT_DOUBLE_EQ(r.time_s, 75.0);        // t = x / v_g
  EXPECT_NEAR(r.impact_angle_rad, std::atan(1.0 / 12.0), 1e-15);
  EXPECT_NEAR(r.impact_speed_mps, 16.0 * std::sqrt(1.0 + 1.0 / 144.0), 1e-12);
  EXPECT_THROW(model.descend({100.0, 21.0, 0.0, 0.0, 0.9, 0.0}), InputError);
  EXPECT_THROW(GlideDescent({16.0, 0.0}), InputError);
}

TEST(DescentTest, ParachuteDropSpeedIncludesAirDensity) {
  // DESIGN.md: v = sqrt(2 m g / (rho A_p C_d,p)).
  EXPECT_NEAR(parachute_drop_speed_mps(16.0, kG, 1.225, 12.57, 1.14),
              std::sqrt(2.0 * 16.0 * kG / (1.225 * 12.57 * 1.14)), 1e-12);
  EXPECT_THROW(parachute_drop_speed_mps(16.0, kG, 1.225, 12.57, -1.0), InputError);
}

TEST(DescentTest, TalonParachuteMatchesFigure14Of001) {
  // 001 Fig. 14: Talon (3.75 kg, A_p 1 m^2, C_d,p ~ N(1.3, 0.2)) lands at 6.15-6.82 m/s
  // vertically. With rho (ISA 1.225) the model is inside that range for C_d,p from the mean to
  // one standard deviation above it; 004 eq 2 without rho would give 7.2-8.2 m/s, outside it.
  const ParachuteDescent model({3.75, 0.1, 1.0, 2.0, kSeaLevelDensity_kgpm3, kG});
  for (int i = 0; i <= 10; ++i) {
    const double cd = 1.3 + 0.02 * i;
    const DescentResult r = model.descend({50.0, 18.0, 0.0, 0.0, 0.9, 12.0, cd});
    EXPECT_GE(r.impact_vy_mps, 6.15) << "C_d,p " << cd;
    EXPECT_LE(r.impact_vy_mps, 6.82) << "C_d,p " << cd;
    EXPECT_EQ(r.impact_vx_mps, 0.0);
    const double without_rho = std::sqrt(2.0 * 3.75 * kG / (1.0 * cd));
    EXPECT_GT(without_rho, 6.82);
  }
}

TEST(DescentTest, ParachuteDelayPhaseIsBallistic) {
  const ParachuteParams p{16.0, 0.1, 12.57, 2.0, 1.225, kG};
  const ParachuteDescent model(p);
  const DescentInput in{100.0, 21.0, 0.0, 0.0, 0.9, 12.0, 1.14};
  const DescentResult r = model.descend(in);
  const auto delay = drag_state_after({16.0, 0.5 * 1.225 * 0.9 * 0.1, kG, 100.0, 21.0, 0.0}, 2.0);
  const double v_drop = parachute_drop_speed_mps(16.0, kG, 1.225, 12.57, 1.14);
  EXPECT_EQ(r.method, DescentMethod::ode_then_terminal);
  EXPECT_DOUBLE_EQ(r.distance_m, delay.distance_m);
  EXPECT_NEAR(r.time_s, 2.0 + (100.0 - delay.fallen_m) / v_drop, 1e-9);
  EXPECT_DOUBLE_EQ(r.impact_vy_mps, v_drop);
  EXPECT_NEAR(r.impact_angle_rad, kPi / 2, 1e-15);
  // Without delay the drop is vertical from the event point.
  ParachuteParams no_delay = p;
  no_delay.deploy_delay_s = 0.0;
  const DescentResult direct = ParachuteDescent(no_delay).descend(in);
  EXPECT_EQ(direct.distance_m, 0.0);
  EXPECT_DOUBLE_EQ(direct.time_s, 100.0 / v_drop);
  EXPECT_EQ(ParachuteDescent(no_delay).uses(), kUsesAltitude | kUsesParachuteDragCoef);
  // Hitting the ground before the canopy opens is a ballistic impact.
  const DescentResult low = model.descend({5.0, 21.0, 0.0, 0.0, 0.9, 12.0, 1.14});
  EXPECT_EQ(low.method, DescentMethod::ode);
  EXPECT_LT(low.time_s, 2.0);
  EXPECT_GT(low.impact_vx_mps, 0.0);
}

TEST(DescentTest, InputValidationNamesTheField) {
  DescentInput in;
  in.altitude_m = -1.0;
  try {
    in.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("altitude_m"), std::string::npos);
  }
  in.altitude_m = 1.0;
  in.heading_rad = std::nan("");
  EXPECT_THROW(in.validate(), InputError);
  EXPECT_EQ(to_string(DescentMethod::printed_003), "003");
  EXPECT_EQ(to_string(DescentMethod::table), "table");
}

}  // namespace
}  // namespace riskplan
