// The lattice of issue 11 parts 3, 5 and 8 under the default flight limits: several airspeeds,
// flyable moves and concatenations (checked by tests/support's independent checker), 4, 8 and
// 16 headings, any start heading, an off-lattice goal pose and the lost-mass tolerance.
// Position tolerances of 1e-6 m are the rounding of a few primitives of order 100 m.
#include <gtest/gtest.h>

#include <cmath>

#include "lattice_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/optimizer/flight_margins.hpp"
#include "riskplan/optimizer/lattice_planner.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan_test/flyability.hpp"

namespace riskplan {
namespace {

PrimitiveLibraryOptions default_options(unsigned headings = 16) {
  PrimitiveLibraryOptions o;
  o.altitude_layers_m = {40.0, 60.0};
  o.lattice_spacing_m = 20.0;
  o.headings = headings;
  return o;
}

test::FlyabilityLimits checker_limits(const PrimitiveLibrary& lib) {
  const FlightLimits& l = lib.options().limits;
  test::FlyabilityLimits f;
  f.min_airspeed_mps = lib.min_airspeed_mps();
  f.max_airspeed_mps = lib.max_airspeed_mps();
  f.power_reserve_fraction = l.power_reserve_fraction;
  f.max_bank_deg = l.max_bank_deg;
  f.max_roll_rate_deg_s = l.max_roll_rate_deg_s;
  f.max_accel_mps2 = l.max_accel_mps2;
  f.min_primitive_s = l.min_primitive_s;
  return f;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v)
    out += s + "\n";
  return out;
}

TEST(FlyableLattice, DefaultLimitsGiveThreeAirspeedsInsideTheBand) {
  const PrimitiveLibrary lib(test::talon(), default_options());
  ASSERT_EQ(lib.speed_count(), 3u);
  // The band starts at 1.3 times the level stall speed sqrt(2 W / (rho S C_L,max)) at the
  // highest layer (60 m) and ends where turning at 30 degrees of bank needs 80 % of the
  // maximum power (bisection to 2^-60 of the bracket: 1e-9 relative holds).
  const Vehicle v = test::talon();
  const double g = 9.80665;
  const auto level = check_feasibility({15.0, 0.0, 0.0, 1.0}, v, {60.0, g});
  const double stall =
      std::sqrt(2.0 * v.mass_kg * g /
                (level.air_density_kgpm3 * v.fixed_wing.wing_area_m2 * v.fixed_wing.cl_max));
  EXPECT_NEAR(lib.min_airspeed_mps(), 1.3 * stall, 1e-9 * stall);
  const double top = lib.max_airspeed_mps();
  const auto turning =
      check_feasibility({top, 0.0, g * std::tan(kPi / 6) / top, 1.0}, v, {60.0, g});
  EXPECT_NEAR(turning.power_required_w, 0.8 * v.max_power_w, 1e-6 * v.max_power_w);
  EXPECT_DOUBLE_EQ(lib.airspeeds_mps().front(), lib.min_airspeed_mps());
  EXPECT_DOUBLE_EQ(lib.airspeeds_mps().back(), lib.max_airspeed_mps());
  bool speed_change = false;
  for (const LatticeMove& m : lib.moves())
    speed_change = speed_change || m.kind == MoveKind::speed_change;
  EXPECT_TRUE(speed_change);
}

TEST(FlyableLattice, EveryMoveAndEveryPairOfMovesIsFlyable) {
  for (unsigned headings : {4u, 8u, 16u}) {
    const PrimitiveLibrary lib(test::talon(), default_options(headings));
    const auto limits = checker_limits(lib);
    std::size_t pairs = 0;
    for (const LatticeMove& a : lib.moves()) {
      const double h = lib.layer_altitude_m(a.start_layer);
      const auto one = test::check_flyability(a.primitives, h, test::talon(), limits, 0.0);
      ASSERT_TRUE(one.empty()) << to_string(a.kind) << "\n" << joined(one);
      if (a.start_heading != 0)
        continue;  // the other start headings are rotations of these
      for (std::size_t j : lib.moves_from(a.end_heading, a.end_layer, a.end_speed)) {
        std::vector<Primitive> both = a.primitives;
        const auto& b = lib.moves()[j].primitives;
        both.insert(both.end(), b.begin(), b.end());
        const auto v = test::check_flyability(both, h, test::talon(), limits, 0.0);
        ASSERT_TRUE(v.empty()) << to_string(a.kind) << " then " << to_string(lib.moves()[j].kind)
                               << "\n"
                               << joined(v);
        ++pairs;
      }
    }
    EXPECT_GT(pairs, 100u) << headings;
  }
}

// A 1.2 km square with a dense blob between start and goal.
struct Scene {
  Vehicle vehicle = test::talon();
  PrimitiveLibrary library;
  Layers layers;
  Lattice lattice;
  DlaCorridorEvaluator dla;
  RiskScene scene;
  TrackConstraints constraints;
  StencilCostModel cost;
  explicit Scene(unsigned headings = 16, double max_lost = 0.001)
      : library(vehicle, default_options(headings)),
        layers(make_layers()),
        lattice(library, layers.geometry(), Vec2(-400.0, -400.0)),
        scene(test::lattice_scene(layers, vehicle)),
        constraints(lattice, layers),
        cost(lattice, dla, scene, cost_options(max_lost)) {}
  static Layers make_layers() {
    Layers l = test::flat_layers(120, 120, 10.0, 1e-5, 600.0, -600.0);
    test::add_blob(l, Vec2(0.0, 0.0), 150.0, 1e-2);
    return l;
  }
  static StencilCostOptions cost_options(double max_lost) {
    StencilCostOptions o;
    o.max_lost_mass_fraction = max_lost;
    return o;
  }
};

double lattice_speed(const Scene& s) {
  return s.library.airspeeds_mps()[1];
}

void expect_flyable(const Scene& s, const LatticePlan& p) {
  const auto v =
      test::check_flyability(p.trajectory.primitives(), -p.trajectory.start().position_ned_m.z(),
                             s.vehicle, checker_limits(s.library), 0.0);
  EXPECT_TRUE(v.empty()) << joined(v);
  const FlightMargins m =
      flight_margins(p.trajectory, s.vehicle, s.library.options().limits,
                     s.library.min_airspeed_mps(), s.library.max_airspeed_mps(), 0.0);
  EXPECT_TRUE(m.within) << m.tightest;
}

TEST(FlyableLattice, FourEightAndSixteenHeadingsPlanAroundTheBlob) {
  for (unsigned headings : {4u, 8u, 16u}) {
    const Scene s(headings);
    const LatticePlanner planner(s.lattice, s.constraints, s.cost);
    LatticeGoal goal;
    goal.pose = Pose{Vec3(400.0, 400.0, -40.0), 0.0};
    goal.position_tolerance_m = 20.0;
    const LatticePlan p = planner.plan(Pose{Vec3(-400.0, -400.0, -40.0), 0.0}, goal);
    ASSERT_EQ(p.status, LatticeStatus::found) << headings << ": " << p.message;
    EXPECT_LE(
        (p.trajectory.end().position_ned_m.head<2>() - goal.pose.position_ned_m.head<2>()).norm(),
        20.0 + 1e-6);
    expect_flyable(s, p);
    // The straight diagonal crosses the blob's 300 m at 1e-2 people/m^2; the plan goes round.
    const Trajectory straight(
        Pose{Vec3(-400.0, -400.0, -40.0), kPi / 4},
        {Primitive{lattice_speed(s), 0.0, 0.0, 800.0 * std::sqrt(2.0) / lattice_speed(s)}});
    EXPECT_LT(s.dla.evaluate(p.trajectory, s.scene).fatalities_per_mission,
              s.dla.evaluate(straight, s.scene).fatalities_per_mission)
        << headings;
  }
}

TEST(FlyableLattice, AnyStartHeadingAndAnOffLatticeGoalPose) {
  const Scene s;
  const LatticePlanner planner(s.lattice, s.constraints, s.cost);
  LatticeGoal goal;
  // 7.3 m and 3.1 m off the 20 m lattice, heading 100 degrees within 2 degrees: no lattice
  // state lies within these tolerances, so the goal connector must reach the exact pose.
  goal.pose = Pose{Vec3(307.3, 203.1, -40.0), 100.0 * kPi / 180.0};
  goal.position_tolerance_m = 0.5;
  goal.heading_tolerance_rad = 2.0 * kPi / 180.0;
  const Pose start{Vec3(-400.0, -400.0, -40.0), 0.37};
  const LatticePlan p = planner.plan(start, goal);
  ASSERT_EQ(p.status, LatticeStatus::found) << p.message;
  EXPECT_FALSE(p.start_connector.empty());
  EXPECT_FALSE(p.goal_connector.empty());
  EXPECT_DOUBLE_EQ(p.trajectory.start().heading_rad, 0.37);
  EXPECT_NEAR((p.trajectory.start().position_ned_m - start.position_ned_m).norm(), 0.0, 1e-9);
  const State end = p.trajectory.end();
  EXPECT_LE((end.position_ned_m.head<2>() - goal.pose.position_ned_m.head<2>()).norm(), 0.5);
  EXPECT_LE(std::abs(wrap_pi(end.heading_rad - goal.pose.heading_rad)), 2.0 * kPi / 180.0 + 1e-9);
  expect_flyable(s, p);
}

// A start heading just off a lattice heading needs a turn onto a neighbouring one; the lattice
// headings are those of whole cell steps (atan2(1, 2) = 26.6 degrees next to 0 with 16), not
// evenly spaced, so a connector must be found for every start heading, for 4, 8 and 16
// headings and every airspeed (a search that assumed 2 pi / 16 between them found none 1.2
// degrees off north: re-planning from a refined route's state failed).
TEST(FlyableLattice, EveryStartHeadingHasAStartConnector) {
  for (unsigned headings : {4u, 8u, 16u}) {
    const PrimitiveLibrary lib(test::talon(), default_options(headings));
    for (unsigned speed = 0; speed < lib.speed_count(); ++speed) {
      for (int deg = 0; deg < 360; ++deg) {
        const double heading = wrap_pi(deg * kPi / 180.0 + 0.021);
        EXPECT_TRUE(lib.start_connector(heading, 0, speed).has_value())
            << headings << " headings, speed " << speed << ", heading " << heading;
      }
    }
  }
}

TEST(FlyableLattice, LostMassToleranceDecidesEdgesAlongTheBorder) {
  // West-bound moves that end near the west border: their tracks stay on the map, but the DLA
  // footprint lies ahead of the vehicle (the impact point, plus (sqrt 7 - 1) d beyond it) and
  // reaches past the border.
  const Scene strict(16, 0.0);
  const Scene loose(16, 1.0);
  std::size_t forbidden = 0, allowed_loose = 0;
  for (int e = strict.lattice.east_min(); e <= strict.lattice.east_min() + 10; ++e) {
    for (unsigned speed = 0; speed < strict.library.speed_count(); ++speed) {
      const LatticeState st{0, e, 12, 1, speed};
      for (std::size_t m : strict.library.moves_from(st.heading, st.layer, st.speed)) {
        if (!strict.lattice.contains(strict.lattice.apply(st, m)) ||
            !strict.constraints.allowed(st, m))
          continue;
        const auto a = strict.cost.risk(st, m);
        const auto b = loose.cost.risk(st, m);
        ASSERT_TRUE(b.has_value());
        if (!a) {
          ++forbidden;
          ++allowed_loose;
        } else {
          // Where both allow the edge, they cost it alike.
          EXPECT_NEAR(*a, *b, 1e-12 * std::max(1.0, *b));
        }
      }
    }
  }
  EXPECT_GT(forbidden, 0u);
  EXPECT_EQ(forbidden, allowed_loose);
}

}  // namespace
}  // namespace riskplan
