// Tolerances of 1e-9 (m, rad) are the rounding of sums of a few primitives of order 100 m whose
// construction is exact; every other tolerance says why where it is used.
#include "riskplan/optimizer/primitive_library.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "lattice_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/primitives/feasibility.hpp"

namespace riskplan {
namespace {

PrimitiveLibraryOptions three_layers(std::vector<double> speeds) {
  PrimitiveLibraryOptions o;
  o.airspeed_count = 1;
  o.limits = test::geometry_limits();
  o.airspeeds_mps = std::move(speeds);
  o.altitude_layers_m = {30.0, 60.0, 90.0};
  o.lattice_spacing_m = 25.0;
  o.reference_alt_msl_m = 200.0;
  return o;
}

TEST(PrimitiveLibrary, EveryPrimitiveOfEveryMoveIsFeasible) {
  for (const Vehicle& v : {test::talon(), test::phantom()}) {
    const auto speeds = v.type == VehicleType::fixed_wing ? std::vector<double>{16.0, 22.0}
                                                          : std::vector<double>{6.0, 12.0};
    const PrimitiveLibrary lib(v, three_layers(speeds));
    ASSERT_GT(lib.moves().size(), 100u) << v.name;
    for (const LatticeMove& m : lib.moves()) {
      const double top =
          std::max(lib.layer_altitude_m(m.start_layer), lib.layer_altitude_m(m.end_layer));
      for (const Primitive& p : m.primitives) {
        const auto f = check_feasibility(p, v, {200.0 + top});
        EXPECT_TRUE(f.feasible) << v.name << " " << to_string(m.kind) << ": " << f.reason;
      }
      EXPECT_GT(m.min_power_margin_w, 0.0);
    }
  }
}

TEST(PrimitiveLibrary, EveryMoveEndsExactlyOnItsLatticePointHeadingAndLayer) {
  for (const Vehicle& v : {test::talon(), test::phantom()}) {
    const PrimitiveLibrary lib(v, three_layers({}));
    const double s = lib.spacing_m();
    for (const LatticeMove& m : lib.moves()) {
      const Trajectory t(
          {Vec3(0.0, 0.0, -lib.layer_altitude_m(m.start_layer)), lib.heading_rad(m.start_heading)},
          m.primitives);
      const State end = t.end();
      EXPECT_NEAR(end.position_ned_m.x(), m.d_north * s, 1e-9) << to_string(m.kind);
      EXPECT_NEAR(end.position_ned_m.y(), m.d_east * s, 1e-9) << to_string(m.kind);
      EXPECT_NEAR(end.altitude_m(), lib.layer_altitude_m(m.end_layer), 1e-9);
      EXPECT_NEAR(wrap_pi(end.heading_rad - lib.heading_rad(m.end_heading)), 0.0, 1e-9);
      EXPECT_NEAR(t.duration_s(), m.duration_s, 1e-9);
      EXPECT_NEAR(t.length_m(), m.ground_length_m, 1e-9);
    }
  }
}

TEST(PrimitiveLibrary, SixteenHeadingsPointAtSmallIntegerOffsets) {
  const PrimitiveLibrary lib(test::talon(), three_layers({}));
  ASSERT_EQ(lib.heading_count(), 16u);
  EXPECT_NEAR(lib.heading_rad(0), 0.0, 1e-15);
  EXPECT_NEAR(lib.heading_rad(1), std::atan2(1.0, 2.0), 1e-15);
  EXPECT_NEAR(lib.heading_rad(2), kPi / 4, 1e-15);
  EXPECT_NEAR(lib.heading_rad(8), kPi, 1e-15);
  for (unsigned k = 0; k < 16; ++k) {
    EXPECT_NEAR(wrap_pi(lib.heading_rad((k + 4) % 16) - lib.heading_rad(k)), kPi / 2, 1e-12);
    const auto [n, e] = lib.heading_offset(k);
    EXPECT_NEAR(std::atan2(static_cast<double>(e), static_cast<double>(n)), lib.heading_rad(k),
                1e-15);
    EXPECT_EQ(lib.nearest_heading(lib.heading_rad(k) + 0.05), k);
  }
  EXPECT_FALSE(lib.heading_index(0.1).has_value());
  EXPECT_EQ(lib.layer_index(60.0), 1u);
  EXPECT_FALSE(lib.layer_index(61.0).has_value());
}

TEST(PrimitiveLibrary, HasEveryMoveKindFromEveryHeadingAndOnlyRotorcraftHoverTurn) {
  for (const Vehicle& v : {test::talon(), test::phantom()}) {
    const PrimitiveLibrary lib(v, three_layers({}));
    for (unsigned l = 0; l < 3; ++l) {
      for (unsigned k = 0; k < 16; ++k) {
        std::set<MoveKind> kinds;
        std::set<int> turns;
        for (std::size_t i : lib.moves_from(k, l)) {
          const LatticeMove& m = lib.moves()[i];
          EXPECT_EQ(m.start_heading, k);
          EXPECT_EQ(m.start_layer, l);
          kinds.insert(m.kind);
          if (m.kind == MoveKind::turn)
            turns.insert((static_cast<int>(m.end_heading) - static_cast<int>(k) + 24) % 16 - 8);
        }
        EXPECT_TRUE(kinds.count(MoveKind::straight));
        EXPECT_EQ(turns, (std::set<int>{-2, -1, 1, 2})) << v.name << " heading " << k;
        EXPECT_EQ(kinds.count(MoveKind::climb), l < 2 ? 1u : 0u);
        EXPECT_EQ(kinds.count(MoveKind::descent), l > 0 ? 1u : 0u);
        EXPECT_EQ(kinds.count(MoveKind::hover_turn), v.type == VehicleType::rotorcraft ? 1u : 0u);
      }
    }
  }
}

TEST(PrimitiveLibrary, TurnsAreOneArcBetweenStraightsAtAFeasibleFractionOfTheTurnLimit) {
  const Vehicle v = test::talon();
  const PrimitiveLibrary lib(v, three_layers({}));
  for (const LatticeMove& m : lib.moves()) {
    if (m.kind != MoveKind::turn)
      continue;
    int arcs = 0;
    for (const Primitive& p : m.primitives) {
      if (p.turn_rate_radps != 0.0) {
        ++arcs;
        EXPECT_NEAR(p.heading_change_rad(),
                    wrap_pi(lib.heading_rad(m.end_heading) - lib.heading_rad(m.start_heading)),
                    1e-12);
        // The rate is 0.8 of the largest feasible level turn rate at the top layer (290 m MSL)
        // unless the 0.6 rad/s cap applied: 0.1% either side of rate / 0.8 is feasible /
        // infeasible (the bisection is exact to 1e-16 rad/s).
        const double w = std::abs(p.turn_rate_radps);
        if (w != 0.6) {
          EXPECT_TRUE(
              check_feasibility({p.airspeed_mps, 0.0, 0.999 * w / 0.8, 1.0}, v, {290.0}).feasible);
          EXPECT_FALSE(
              check_feasibility({p.airspeed_mps, 0.0, 1.001 * w / 0.8, 1.0}, v, {290.0}).feasible);
        }
      } else {
        EXPECT_GT(p.duration_s, 0.0);
      }
    }
    EXPECT_EQ(arcs, 1);
  }
}

TEST(PrimitiveLibrary, YamlAndTableListTheMoves) {
  const PrimitiveLibrary lib(test::phantom(), three_layers({}));
  const std::string yaml = lib.to_yaml();
  std::size_t count = 0;
  for (std::size_t pos = 0; (pos = yaml.find("    - {kind: ", pos)) != std::string::npos; ++pos)
    ++count;
  EXPECT_EQ(count, lib.moves().size());
  EXPECT_NE(yaml.find("primitive_library:\n  headings: 16\n"), std::string::npos);
  const Primitive& p = lib.moves().back().primitives.back();
  EXPECT_NE(yaml.find("turn_rate_radps: " + format_exact(p.turn_rate_radps)), std::string::npos);
  EXPECT_NE(yaml.find("kind: hover_turn"), std::string::npos);
  const std::string table = lib.table();
  EXPECT_NE(table.find(std::to_string(lib.moves().size()) + " moves"), std::string::npos);
  for (const char* kind : {"straight", "turn", "climb", "descent", "hover_turn"})
    EXPECT_NE(table.find(kind), std::string::npos) << kind;
}

// A lattice route must lie inside the NLP's bounds, or the NLP refuses to start from it: every
// climb stays within climb_rate_bound_mps. Before, a re-plan's layer 58 m above the start's gave
// a 5.6 m/s descent at 29 m/s (the bound: a quarter of cruise, 4.5 m/s) and a route the planner
// could neither refine nor pass as its own.
TEST(PrimitiveLibrary, ClimbsAndDescentsStayWithinTheNlpsClimbRateBound) {
  const Vehicle v = test::talon();
  auto o = three_layers({16.0, 22.0, 26.0});
  o.altitude_layers_m = {50.0, 108.5};
  for (const double set_mps : {0.0, 2.5}) {
    o.max_climb_rate_mps = set_mps;
    const double bound = climb_rate_bound_mps(set_mps, v.cruise_speed_mps);
    const PrimitiveLibrary lib(v, o);
    std::size_t climbs = 0;
    for (const LatticeMove& m : lib.moves()) {
      for (const Primitive& p : m.primitives)
        EXPECT_LE(std::abs(p.climb_rate_mps), bound * (1.0 + 1e-12)) << to_string(m.kind);
      climbs += m.kind == MoveKind::climb || m.kind == MoveKind::descent;
    }
    EXPECT_GT(climbs, 0u) << set_mps;  // the layers are still joined, by longer moves
  }
  EXPECT_DOUBLE_EQ(climb_rate_bound_mps(0.0, 18.0), 4.5);
  o.max_climb_rate_mps = -1.0;
  EXPECT_THROW(PrimitiveLibrary(v, o), InputError);
}

TEST(PrimitiveLibrary, NamesTheMovesItLeavesOut) {
  // 40 m/s needs about 940 W of parasite power alone (q S C_D0 V), above the Talon's 500 W.
  const PrimitiveLibrary lib(test::talon(), three_layers({18.0, 40.0}));
  ASSERT_FALSE(lib.notes().empty());
  EXPECT_NE(lib.notes().front().find("40 m/s left out"), std::string::npos) << lib.notes().front();
  for (const LatticeMove& m : lib.moves())
    EXPECT_EQ(m.airspeed_mps, 18.0);
  EXPECT_DOUBLE_EQ(lib.top_ground_speed_mps(), 18.0);
}

TEST(PrimitiveLibrary, RefusesBadOptionsAndImpossibleVehicles) {
  auto o = three_layers({});
  o.headings = 12;
  EXPECT_THROW(PrimitiveLibrary(test::talon(), o), InputError);
  o = three_layers({});
  o.altitude_layers_m = {};
  EXPECT_THROW(PrimitiveLibrary(test::talon(), o), InputError);
  o.altitude_layers_m = {60.0, 30.0};
  EXPECT_THROW(PrimitiveLibrary(test::talon(), o), InputError);
  o = three_layers({-1.0});
  EXPECT_THROW(PrimitiveLibrary(test::talon(), o), InputError);
  o = three_layers({});
  o.lattice_spacing_m = std::nan("");
  EXPECT_THROW(PrimitiveLibrary(test::talon(), o), InputError);
  o = three_layers({});
  o.max_heading_steps = 8;
  EXPECT_THROW(PrimitiveLibrary(test::talon(), o), InputError);
  // 5 m/s is far below the Talon's stall speed: nothing can be flown.
  try {
    PrimitiveLibrary(test::talon(), three_layers({5.0}));
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no flyable move from heading 0 in layer 0"),
              std::string::npos)
        << e.what();
  }
}

TEST(PrimitiveLibrary, EightAndFourHeadingLatticesUseAxisAndDiagonalSteps) {
  auto o = three_layers({});
  o.headings = 8;
  o.max_heading_steps = 1;
  const PrimitiveLibrary eight(test::talon(), o);
  EXPECT_NEAR(eight.heading_rad(1), kPi / 4, 1e-15);
  o.headings = 4;
  const PrimitiveLibrary four(test::talon(), o);
  EXPECT_NEAR(four.heading_rad(3), -kPi / 2, 1e-15);
  for (const LatticeMove& m : four.moves()) {
    if (m.kind == MoveKind::straight) {
      EXPECT_EQ(std::abs(m.d_north) + std::abs(m.d_east), 1);
    }
  }
}

}  // namespace
}  // namespace riskplan
