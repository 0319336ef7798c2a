#include "riskplan/primitives/feasibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "riskplan/core/atmosphere.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/core/types.hpp"

#include "riskplan_test/vehicles.hpp"
namespace riskplan {
namespace {

using test::phantom;
using test::talon;

constexpr double kRho = 1.225;  // ISA at 0 m MSL
constexpr double kG = 9.80665;
// Expected values below are written with 6-7 significant digits: relative tolerance 1e-6.
constexpr double kHandRel = 1e-6;

void expect_rel(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, kHandRel * std::abs(expected)) << what;
}

// ---------------------------------------------------------------- fixed wing

TEST(FixedWingFeasibility, LevelCruiseMatchesHandComputation) {
  // W = 3.75 * 9.80665 = 36.77494 N, W/S = 45.96867 Pa; V = 18 m/s: q = 0.5 * 1.225 * 18^2
  // = 198.45 Pa, qS = 158.76 N. n = 1; C_L = 45.96867 / 198.45 = 0.2316386;
  // D = 158.76 * 0.03 + 0.045 * 36.77494^2 / 158.76 = 4.7628 + 0.3833325 = 5.146132 N;
  // P = 5.146132 * 18 = 92.63038 W.
  const PrimitiveFeasibility r = check_feasibility({18.0, 0.0, 0.0, 10.0}, talon());
  EXPECT_TRUE(r.feasible) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  EXPECT_DOUBLE_EQ(r.air_density_kgpm3, kRho);
  EXPECT_DOUBLE_EQ(r.load_factor, 1.0);
  ASSERT_TRUE(r.lift_coefficient.has_value());
  expect_rel(*r.lift_coefficient, 0.2316386, "C_L");
  expect_rel(r.power_required_w, 92.63038, "P");
  expect_rel(r.power_margin_w, 500.0 - 92.63038, "power margin");
  EXPECT_DOUBLE_EQ(*r.load_factor_margin, 2.0);
  expect_rel(*r.lift_coefficient_margin, 1.3 - 0.2316386, "C_L margin");
  EXPECT_FALSE(r.airspeed_margin_mps.has_value());
}

TEST(FixedWingFeasibility, ClimbingTurnMatchesHandComputationOfCorrectedEquations) {
  // V = 20, hdot = 2, chidot = 0.3: sin g = 0.1, cos g = sqrt(0.99) = 0.9949874;
  // V chidot / g = 6 / 9.80665 = 0.6118297, sqrt(1 + 0.6118297^2) = 1.172321;
  // n = 0.9949874 * 1.172321 = 1.166444 (printed eq 5 would give 1.374336).
  // q = 245 Pa, qS = 196 N; nW = 42.89592 N; C_L = 42.89592 / 196 = 0.2188567;
  // D = 196 * 0.03 + 0.045 * 42.89592^2 / 196 = 5.88 + 0.4224627 = 6.302463 N;
  // P = 6.302463 * 20 + 36.77494 * 2 = 126.0493 + 73.54988 = 199.5991 W.
  const PrimitiveFeasibility r = check_feasibility({20.0, 2.0, 0.3, 10.0}, talon());
  EXPECT_TRUE(r.feasible) << r.reason;
  expect_rel(r.load_factor, 1.166444, "n_z");
  expect_rel(*r.lift_coefficient, 0.2188567, "C_L");
  expect_rel(r.power_required_w, 199.5991, "P");
  // A left turn needs the same load factor and power.
  const PrimitiveFeasibility left = check_feasibility({20.0, 2.0, -0.3, 10.0}, talon());
  EXPECT_DOUBLE_EQ(left.load_factor, r.load_factor);
  EXPECT_DOUBLE_EQ(left.power_required_w, r.power_required_w);
}

TEST(FixedWingFeasibility, LevelTurnLoadFactorIsOneOverCosineOfBank) {
  for (const double chidot : {0.1, 0.5, 1.0}) {
    const double bank = std::atan(25.0 * chidot / kG);  // tan(bank) = V chidot / g
    const PrimitiveFeasibility r = check_feasibility({25.0, 0.0, chidot, 5.0}, talon());
    EXPECT_NEAR(r.load_factor, 1.0 / std::cos(bank), 1e-14);  // rounding of values ~1-3
  }
  // Straight climb: lift carries only W cos(gamma).
  const PrimitiveFeasibility climb = check_feasibility({20.0, 10.0, 0.0, 5.0}, talon());
  EXPECT_NEAR(climb.load_factor, std::sqrt(3.0) / 2.0, 1e-15);
}

TEST(FixedWingFeasibility, OverTightTurnIsRefusedForLoadFactor) {
  // V = 20, chidot = 1.5: V chidot / g = 30 / 9.80665 = 3.059148, n = sqrt(1 + 9.358388)
  // = 3.218445 > 3. C_L = 3.218445 * 36.77494 / 196 = 0.6038680 and
  // P = (5.88 + 0.045 * 118.3581^2 / 196) * 20 = 9.096271 * 20 = 181.9254 W are within limits.
  const PrimitiveFeasibility r = check_feasibility({20.0, 0.0, 1.5, 5.0}, talon());
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.reason, "load factor 3.22 exceeds limit 3");
  expect_rel(r.load_factor, 3.218445, "n_z");
  expect_rel(*r.load_factor_margin, -0.2184453, "n_z margin");
  expect_rel(*r.lift_coefficient, 0.6038680, "C_L");
  expect_rel(r.power_required_w, 181.9254, "P");
}

TEST(FixedWingFeasibility, OverSteepClimbIsRefusedForPower) {
  // V = 20, hdot = 15: cos g = sqrt(1 - 0.75^2) = 0.6614378 = n; nW = 24.32433 N;
  // C_L = 24.32433 / 196 = 0.1241037; D = 5.88 + 0.045 * 24.32433^2 / 196 = 6.015843 N;
  // P = 6.015843 * 20 + 36.77494 * 15 = 120.3169 + 551.6241 = 671.9409 W > 500 W.
  const PrimitiveFeasibility r = check_feasibility({20.0, 15.0, 0.0, 5.0}, talon());
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.reason, "power required 672 W exceeds available 500 W");
  expect_rel(r.power_required_w, 671.9409, "P");
  expect_rel(r.power_margin_w, 500.0 - 671.9409, "power margin");
  expect_rel(*r.lift_coefficient, 0.1241037, "C_L");
}

TEST(FixedWingFeasibility, TooSlowIsRefusedForLiftCoefficient) {
  // V = 7: q = 0.5 * 1.225 * 49 = 30.0125 Pa, C_L = 45.96867 / 30.0125 = 1.531651 > 1.3.
  const PrimitiveFeasibility r = check_feasibility({7.0, 0.0, 0.0, 5.0}, talon());
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.reason, "lift coefficient 1.53 exceeds C_Lmax 1.3");
  expect_rel(*r.lift_coefficient, 1.531651, "C_L");
}

TEST(FixedWingFeasibility, ReasonListsEveryViolatedLimit) {
  // V = 10, chidot = 3: n = sqrt(1 + (30 / 9.80665)^2) = 3.218445 > 3 and
  // C_L = 3.218445 * 45.96867 / 61.25 = 2.415472 > 1.3; P = 14.33508 * 10 = 143.3508 W < 500 W,
  // but above the 100 W of a weaker motor.
  const PrimitiveFeasibility turn = check_feasibility({10.0, 0.0, 3.0, 2.0}, talon());
  EXPECT_EQ(turn.reason,
            "load factor 3.22 exceeds limit 3; lift coefficient 2.42 exceeds C_Lmax 1.3");
  Vehicle weak = talon();
  weak.max_power_w = 100.0;
  const PrimitiveFeasibility all = check_feasibility({10.0, 0.0, 3.0, 2.0}, weak);
  EXPECT_NE(all.reason.find("load factor"), std::string::npos) << all.reason;
  EXPECT_NE(all.reason.find("lift coefficient"), std::string::npos) << all.reason;
  EXPECT_NE(all.reason.find("power required"), std::string::npos) << all.reason;
}

TEST(FixedWingFeasibility, ZeroAirspeedIsInfeasibleWithoutNaN) {
  const PrimitiveFeasibility r = check_feasibility({0.0, 0.0, 0.2, 5.0}, talon());
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.reason, "fixed wing cannot fly at 0 m/s");
  EXPECT_FALSE(r.lift_coefficient.has_value());
  EXPECT_FALSE(r.lift_coefficient_margin.has_value());
  EXPECT_EQ(r.load_factor, 1.0);
  EXPECT_EQ(*r.load_factor_margin, 2.0);
  EXPECT_FALSE(std::isnan(r.power_required_w));
  EXPECT_FALSE(std::isnan(r.power_margin_w));
  EXPECT_GT(r.power_required_w, 1e300);  // documented: +infinity
  EXPECT_LT(r.power_margin_w, 0.0);
}

TEST(FixedWingFeasibility, LiftCoefficientScalesWithInverseDensity) {
  const PrimitiveFeasibility low = check_feasibility({18.0, 0.0, 0.0, 5.0}, talon());
  const PrimitiveFeasibility high = check_feasibility({18.0, 0.0, 0.0, 5.0}, talon(), {2000.0});
  EXPECT_DOUBLE_EQ(high.air_density_kgpm3, isa_density_kgpm3(2000.0));
  EXPECT_NEAR(*high.lift_coefficient / *low.lift_coefficient, kRho / isa_density_kgpm3(2000.0),
              1e-14);  // C_L ~ 1 / rho, rounding only
}

// ---------------------------------------------------------------- rotorcraft

// Phantom-like disc area A = 4 pi 0.12^2 = 0.1809557 m^2, 2 rho A = 0.4433416 kg/m;
// W = 1.4 * 9.80665 = 13.72931 N.
const double kDiscArea = 4 * kPi * 0.12 * 0.12;

TEST(RotorcraftFeasibility, HoverMatchesMomentumTheory) {
  // (a) T = W, v_h = sqrt(13.72931 / 0.4433416) = sqrt(30.96779) = 5.564871 m/s,
  // P = 1.15 * 13.72931 * 5.564871 = 87.86212 W.
  const PrimitiveFeasibility r = check_feasibility({0.0, 0.0, 0.3, 30.0}, phantom());
  EXPECT_TRUE(r.feasible) << r.reason;
  EXPECT_TRUE(r.note.empty()) << r.note;
  EXPECT_DOUBLE_EQ(r.load_factor, 1.0);
  expect_rel(r.power_required_w, 87.86212, "hover P");
  const double w = 1.4 * kG;
  EXPECT_NEAR(r.power_required_w, 1.15 * w * std::sqrt(w / (2 * kRho * kDiscArea)), 1e-12);
  EXPECT_FALSE(r.lift_coefficient.has_value());
  EXPECT_FALSE(r.lift_coefficient_margin.has_value());
  EXPECT_FALSE(r.load_factor_margin.has_value());
  EXPECT_DOUBLE_EQ(*r.airspeed_margin_mps, 20.0);
}

TEST(RotorcraftFeasibility, VerticalClimbMatchesClassicMomentumTheory) {
  // (b) with kappa = 1: P = T (V_c / 2 + sqrt((V_c / 2)^2 + v_h^2)), T = W + D.
  Vehicle v = phantom();
  v.rotorcraft.induced_power_factor = 1.0;
  for (const double f : {0.0, 0.02}) {
    v.rotorcraft.parasite_drag_area_m2 = f;
    for (const double vc : {1.0, 5.0, 10.0}) {
      const double thrust = 1.4 * kG + 0.5 * kRho * vc * vc * f;
      const double vh2 = thrust / (2 * kRho * kDiscArea);
      const double expected = thrust * (vc / 2 + std::sqrt(vc * vc / 4 + vh2));
      const PrimitiveFeasibility r = check_feasibility({vc, vc, 0.0, 5.0}, v);
      // The Newton iteration stops at ~1e-15 relative; 1e-12 leaves room for rounding.
      EXPECT_NEAR(r.power_required_w, expected, 1e-12 * expected) << "f " << f << " V_c " << vc;
      EXPECT_DOUBLE_EQ(r.load_factor, thrust / (1.4 * kG));
    }
  }
}

TEST(RotorcraftFeasibility, OverSteepClimbIsRefusedForPower) {
  // Vertical climb at 12 m/s: D = 0.5 * 1.225 * 144 * 0.02 = 1.764 N, T = 15.49331 N,
  // v_h^2 = 15.49331 / 0.4433416 = 34.94667, v_i = -6 + sqrt(36 + 34.94667) = 2.422984 m/s,
  // P = 15.49331 * (1.15 * 2.422984 + 12) = 15.49331 * 14.78643 = 229.0908 W > 200 W.
  const PrimitiveFeasibility r = check_feasibility({12.0, 12.0, 0.0, 5.0}, phantom());
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.reason, "power required 229 W exceeds available 200 W");
  expect_rel(r.power_required_w, 229.0908, "P");
  expect_rel(r.load_factor, 15.49331 / 13.72931, "T/W");
}

TEST(RotorcraftFeasibility, LevelForwardFlightMatchesHandComputation) {
  // V = 10: D = 0.5 * 1.225 * 100 * 0.02 = 1.225 N; T = sqrt(13.72931^2 + 1.225^2) = 13.78385 N;
  // the disc tilts forward so V_perp = V D / T = 0.8887211 m/s, V_par = V W / T = 9.960430 m/s;
  // v_h^2 = 13.78385 / 0.4433416 = 31.09082. Glauert v = v_h^2 / sqrt(V_par^2 + (V_perp + v)^2)
  // by fixed-point iteration from v_h = 5.575914: 2.6183, 2.9443, 2.9132, 2.9162, 2.91592,
  // 2.91595, ... -> 2.915945.
  // P = T (1.15 v_i + V_perp) = 13.78385 * (3.353337 + 0.8887211) = 58.47190 W
  // (= induced 46.22190 W + parasite D V = 12.25 W).
  const PrimitiveFeasibility r = check_feasibility({10.0, 0.0, 0.0, 5.0}, phantom());
  EXPECT_TRUE(r.feasible) << r.reason;
  expect_rel(r.power_required_w, 58.47190, "P");
  expect_rel(r.load_factor, 13.78385 / 13.72931, "T/W");
}

TEST(RotorcraftFeasibility, FastForwardFlightApproachesHighSpeedLimit) {
  // (c) Glauert's v_i = v_h^2 / sqrt(V^2 + 2 V_perp v_i + v_i^2) lies between
  // v_h^2 / (V + v_h^2 / V) and v_h^2 / V, so P - D V is between kappa T^2 / (2 rho A) divided by
  // V + v_h^2 / V and by V: P -> kappa T^2 / (2 rho A V) + D V, with T^2 = W^2 + D^2 level.
  Vehicle v = phantom();
  v.rotorcraft.max_speed_mps = 100.0;
  const double w = 1.4 * kG;
  for (const double speed : {10.0, 20.0, 40.0, 80.0}) {
    const double drag = 0.5 * kRho * speed * speed * 0.02;
    const double t2 = w * w + drag * drag;
    const double vh2 = std::sqrt(t2) / (2 * kRho * kDiscArea);
    const double upper = 1.15 * t2 / (2 * kRho * kDiscArea * speed);
    const double lower = 1.15 * t2 / (2 * kRho * kDiscArea * (speed + vh2 / speed));
    const double induced =
        check_feasibility({speed, 0.0, 0.0, 5.0}, v).power_required_w - drag * speed;
    EXPECT_LE(induced, upper * (1 + 1e-12)) << speed;  // rounding of D V, ~1e-13 relative
    EXPECT_GE(induced, lower * (1 - 1e-12)) << speed;
  }
  // Without drag the limit is the textbook kappa W^2 / (2 rho A V); the relative gap is below
  // (v_h^2 / V^2)^2 / 2 since P / limit = V / sqrt(V^2 + v_i^2) and v_i <= v_h^2 / V.
  v.rotorcraft.parasite_drag_area_m2 = 0.0;
  double previous_gap = 1.0;
  for (const double speed : {10.0, 20.0, 40.0, 80.0}) {
    const double limit = 1.15 * w * w / (2 * kRho * kDiscArea * speed);
    const double vh2 = w / (2 * kRho * kDiscArea);
    const double gap = 1.0 - check_feasibility({speed, 0.0, 0.0, 5.0}, v).power_required_w / limit;
    EXPECT_GE(gap, -1e-12) << speed;  // P never exceeds the limit
    EXPECT_LE(gap, 0.5 * std::pow(vh2 / (speed * speed), 2)) << speed;
    EXPECT_LT(gap, previous_gap) << speed;
    previous_gap = gap;
  }
}

TEST(RotorcraftFeasibility, TurningNeedsMoreThrustForTheCentripetalForce) {
  // Level turn at V = 10 m/s, chidot = 0.5: the horizontal thrust is sqrt(D^2 + (m V chidot)^2),
  // m V chidot = 7 N, so T = sqrt(13.72931^2 + 1.225^2 + 7^2) = 15.45945 N, T / W = 1.126018.
  const PrimitiveFeasibility r = check_feasibility({10.0, 0.0, 0.5, 5.0}, phantom());
  expect_rel(r.load_factor, 1.126018, "T/W");
  EXPECT_GT(r.power_required_w,
            check_feasibility({10.0, 0.0, 0.0, 5.0}, phantom()).power_required_w);
}

TEST(RotorcraftFeasibility, AboveMaxSpeedIsRefused) {
  const PrimitiveFeasibility r = check_feasibility({25.0, 0.0, 0.0, 5.0}, phantom());
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("airspeed 25 m/s exceeds max speed 20 m/s"), std::string::npos)
      << r.reason;
  EXPECT_DOUBLE_EQ(*r.airspeed_margin_mps, -5.0);
}

TEST(RotorcraftFeasibility, VortexRingStateIsFlaggedAndJudgedOnPower) {
  // Vertical descent at 3 m/s: D = 0.5 * 1.225 * 9 * 0.02 = 0.11025 N, T = 13.61906 N,
  // v_h = sqrt(13.61906 / 0.4433416) = 5.542483 m/s; -2 v_h < V_perp = -3 < 0 with no edgewise
  // speed: vortex ring state. Reported power: hover power 1.15 * 13.61906 * 5.542483 = 86.80592 W.
  const PrimitiveFeasibility r = check_feasibility({3.0, -3.0, 0.0, 5.0}, phantom());
  EXPECT_TRUE(r.feasible) << r.reason;
  EXPECT_NE(r.note.find("outside momentum-theory range"), std::string::npos) << r.note;
  expect_rel(r.power_required_w, 86.80592, "VRS P");
  Vehicle weak = phantom();
  weak.max_power_w = 80.0;
  const PrimitiveFeasibility w = check_feasibility({3.0, -3.0, 0.0, 5.0}, weak);
  EXPECT_FALSE(w.feasible);
  EXPECT_NE(w.reason.find("power required"), std::string::npos) << w.reason;
  EXPECT_NE(w.note.find("outside momentum-theory range"), std::string::npos) << w.note;
  // A shallow descent in fast forward flight sweeps the wake away: ordinary momentum theory.
  const PrimitiveFeasibility forward = check_feasibility({15.0, -1.0, 0.0, 5.0}, phantom());
  EXPECT_TRUE(forward.note.empty()) << forward.note;
}

TEST(RotorcraftFeasibility, FastAxialDescentUsesWindmillBrakeBranch) {
  // kappa = 1, vertical descent at 15 m/s: D = 2.75625 N, T = W - D = 10.97306 N,
  // v_h^2 = 10.97306 / 0.4433416 = 24.75080 (v_h = 4.975018, so V_c = -15 < -2 v_h). Axial
  // windmill-brake state: v_i = -V_c / 2 - sqrt(V_c^2 / 4 - v_h^2) = 7.5 - 5.612414 = 1.887586,
  // P = T (v_i + V_c) = 10.97306 * (1.887586 - 15) = -143.8833 W (power extracted).
  Vehicle v = phantom();
  v.rotorcraft.induced_power_factor = 1.0;
  const PrimitiveFeasibility r = check_feasibility({15.0, -15.0, 0.0, 5.0}, v);
  EXPECT_TRUE(r.feasible) << r.reason;
  EXPECT_NE(r.note.find("windmill"), std::string::npos) << r.note;
  expect_rel(r.power_required_w, -143.8833, "windmill P");
}

TEST(RotorcraftFeasibility, DescentFasterThanDragAllowsIsRefusedWithoutNaN) {
  // Vertical descent at 40 m/s: D = 0.5 * 1.225 * 1600 * 0.02 = 19.6 N > W = 13.7 N.
  Vehicle v = phantom();
  v.rotorcraft.max_speed_mps = 50.0;
  const PrimitiveFeasibility r = check_feasibility({40.0, -40.0, 0.0, 5.0}, v);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("descent too fast"), std::string::npos) << r.reason;
  EXPECT_TRUE(std::isfinite(r.power_required_w));
  EXPECT_TRUE(std::isfinite(r.load_factor));
}

// ---------------------------------------------------------------- both

bool all_finite(const PrimitiveFeasibility& r) {
  const auto ok = [](const std::optional<double>& x) { return !x || std::isfinite(*x); };
  return std::isfinite(r.air_density_kgpm3) && std::isfinite(r.load_factor) &&
         std::isfinite(r.power_required_w) && std::isfinite(r.power_margin_w) &&
         ok(r.lift_coefficient) && ok(r.load_factor_margin) && ok(r.lift_coefficient_margin) &&
         ok(r.airspeed_margin_mps);
}

TEST(Feasibility, RandomPrimitivesNeverGiveNaN) {
  Rng rng(99);
  for (int i = 0; i < 2000; ++i) {
    const bool rotor = i % 2 == 0;
    const double speed = rotor && i % 10 == 0 ? 0.0 : rng.uniform(0.1, 45.0);
    const Primitive p{speed, speed * rng.uniform(-1.0, 1.0), rng.uniform(-2.0, 2.0), 5.0};
    const PrimitiveFeasibility r =
        check_feasibility(p, rotor ? phantom() : talon(), {rng.uniform(0.0, 4000.0)});
    EXPECT_TRUE(all_finite(r)) << "V " << p.airspeed_mps << " hdot " << p.climb_rate_mps
                               << " chidot " << p.turn_rate_radps;
    EXPECT_EQ(r.feasible, r.reason.empty());
  }
}

TEST(Feasibility, TrajectoryUsesHighestAltitudeOfEachPrimitive) {
  // h: 0 -> 100 (climb), 100 (level), 100 -> 50 (descent), 50 (level), from 1000 m MSL.
  const Trajectory trajectory({Vec3::Zero(), 0.0}, {{10.0, 2.0, 0.0, 50.0},
                                                    {10.0, 0.0, 0.1, 10.0},
                                                    {10.0, -1.0, 0.0, 50.0},
                                                    {0.0, 0.0, 0.0, 10.0}});
  const std::vector<PrimitiveFeasibility> r = check_feasibility(trajectory, phantom(), 1000.0);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_DOUBLE_EQ(r[0].air_density_kgpm3, isa_density_kgpm3(1100.0));
  EXPECT_DOUBLE_EQ(r[1].air_density_kgpm3, isa_density_kgpm3(1100.0));
  EXPECT_DOUBLE_EQ(r[2].air_density_kgpm3, isa_density_kgpm3(1100.0));
  EXPECT_NEAR(r[3].air_density_kgpm3, isa_density_kgpm3(1050.0), 1e-15);
  for (std::size_t k = 0; k < r.size(); ++k) {
    FlightConditions c;
    c.altitude_msl_m = 1000.0 + std::max(trajectory.primitive_start(k).altitude_m(),
                                         trajectory.primitive_start(k + 1).altitude_m());
    EXPECT_DOUBLE_EQ(r[k].power_required_w,
                     check_feasibility(trajectory.primitives()[k], phantom(), c).power_required_w);
  }
  try {
    check_feasibility(trajectory, phantom(), 10950.0);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("primitive 0"), std::string::npos) << e.what();
  }
}

TEST(Feasibility, InvalidInputIsRefused) {
  Vehicle bad = talon();
  bad.mass_kg = 0.0;
  EXPECT_THROW(check_feasibility({18.0, 0.0, 0.0, 5.0}, bad), InputError);
  EXPECT_THROW(check_feasibility({18.0, 19.0, 0.0, 5.0}, talon()), InputError);
  EXPECT_THROW(check_feasibility({18.0, 0.0, 0.0, 5.0}, talon(), {0.0, 0.0}), InputError);
  EXPECT_THROW(check_feasibility({18.0, 0.0, 0.0, 5.0}, talon(), {20000.0}), InputError);
  EXPECT_THROW(check_feasibility(Trajectory(), bad, 0.0), InputError);
}

}  // namespace
}  // namespace riskplan
