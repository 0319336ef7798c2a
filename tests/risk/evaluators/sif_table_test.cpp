// Tolerances of 1e-6 and below (relative, or in m and m^2 for values of order 1-1000) are the
// floating-point rounding of constructions that are exact; every other tolerance says why where
// it is used.
#include "riskplan/risk/evaluators/sif_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "corridor_test_support.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

using test::corridor_scene;
using test::corridor_test_vehicle;

// Node spacing as in the default axes (sqrt(Pi) step 0.5, ln h_hat step 0.26, climb number
// step 0.5) over a smaller range, and fewer draws, to keep the test fast.
SifTableAxes test_axes() {
  SifTableAxes a;
  a.max_sqrt_pi = 6.0;
  a.sqrt_pi_nodes = 13;
  a.min_h_hat = 5.0;
  a.max_h_hat = 100.0;
  a.h_hat_nodes = 13;
  a.max_abs_climb_number = 1.0;
  a.climb_nodes = 5;
  return a;
}

SifOptions test_options() {
  SifOptions o;
  o.samples = 1000;
  return o;
}

const SifTable& test_table() {
  static const SifTable table = [] {
    const Layers layers = test::uniform_layers(2, 2, 10.0, 0.0);
    const Vehicle v = corridor_test_vehicle();
    return SifTable::build(sif_table_spec(test_options(), corridor_scene(layers, v), test_axes()));
  }();
  return table;
}

SifState state_at(double sqrt_pi, double h_hat, double climb_number) {
  const double h0 = h_hat * 1.8;
  const double scale = std::sqrt(kStandardGravity_mps2 * h0);
  return {sqrt_pi * scale, h0, climb_number * scale};
}

TEST(SifTable, NodesReproduceTheMonteCarlo) {
  const SifTable& table = test_table();
  const ParabolicDescent fall({1.0});
  const SifOptions o = test_options();
  // sqrt(Pi) node 4 (2.0), h_hat node 6 (ln-midpoint of 5..100), climb node 3 (0.5).
  const SifState st = state_at(2.0, std::sqrt(5.0 * 100.0), 0.5);
  const SifStats mc = sif_monte_carlo(st, o, fall, 0.0, table.spec().seed);
  const auto looked = table.lookup(st);
  ASSERT_TRUE(looked.has_value());
  // Same draws; only the rounding of the node coordinates and of the ratio round trip differ.
  EXPECT_NEAR(looked->sigma_along_m, mc.sigma_along_m, 1e-9 * mc.sigma_along_m);
  EXPECT_NEAR(looked->sigma_cross_m, mc.sigma_cross_m, 1e-9 * mc.sigma_cross_m);
  EXPECT_NEAR(looked->mean_along_m, mc.mean_along_m, 1e-9 * mc.mean_along_m);
  EXPECT_NEAR(looked->correlation, mc.correlation, 1e-9);
}

TEST(SifTable, InterpolationErrorIsSmallAgainstFreshMonteCarlo) {
  const SifTable& table = test_table();
  const ParabolicDescent fall({1.0});
  const SifOptions o = test_options();
  Rng rng(99);
  double worst_x = 0.0, worst_y = 0.0, worst_mu = 0.0, worst_rho = 0.0;
  for (int i = 0; i < 200; ++i) {
    const SifState st =
        state_at(rng.uniform(0.0, 6.0), std::exp(rng.uniform(std::log(5.0), std::log(100.0))),
                 rng.uniform(-1.0, 1.0));
    // The same seed as the table: the Monte Carlo noise is common, what differs is the
    // interpolation.
    const SifStats mc = sif_monte_carlo(st, o, fall, 0.0, table.spec().seed);
    const auto t = table.lookup(st);
    ASSERT_TRUE(t.has_value());
    worst_x = std::max(worst_x, std::abs(t->sigma_along_m / mc.sigma_along_m - 1.0));
    worst_y = std::max(worst_y, std::abs(t->sigma_cross_m / mc.sigma_cross_m - 1.0));
    // Relative to the mean throw, or to sigma_x near hover where the mean vanishes.
    worst_mu = std::max(worst_mu, std::abs(t->mean_along_m - mc.mean_along_m) /
                                      std::max(mc.mean_along_m, mc.sigma_along_m));
    worst_rho = std::max(worst_rho, std::abs(t->correlation - mc.correlation));
  }
  std::cout << "  200 random states: largest interpolation error sigma_x " << 100 * worst_x
            << "%, sigma_y " << 100 * worst_y << "%, mu_x " << 100 * worst_mu << "%, correlation "
            << worst_rho << "\n";
  // Small against the Monte Carlo's own noise at 2000 draws (sigma / sqrt(2N) = 1.6%).
  EXPECT_LT(worst_x, 0.01);
  EXPECT_LT(worst_y, 0.01);
  EXPECT_LT(worst_mu, 0.005);
  EXPECT_LT(worst_rho, 0.01);
}

TEST(SifTable, OutsideTheAxesIsAMiss) {
  const SifTable& table = test_table();
  EXPECT_FALSE(table.lookup(state_at(6.5, 20.0, 0.0)).has_value());
  EXPECT_FALSE(table.lookup(state_at(1.0, 4.0, 0.0)).has_value());
  EXPECT_FALSE(table.lookup(state_at(1.0, 120.0, 0.0)).has_value());
  EXPECT_FALSE(table.lookup(state_at(1.0, 20.0, 1.5)).has_value());
  EXPECT_TRUE(table.lookup(state_at(0.0, 20.0, -1.0)).has_value());  // hover is a node
  EXPECT_THROW(table.lookup({10.0, 0.0, 0.0}), InputError);
  EXPECT_THROW(table.lookup({NAN, 10.0, 0.0}), InputError);
}

TEST(SifTable, SerialisationRoundTripsExactly) {
  const SifTable& table = test_table();
  const std::string text = table.to_string();
  const SifTable back = SifTable::from_string(text);
  EXPECT_EQ(back.spec().key(), table.spec().key());
  EXPECT_EQ(back.node_count(), table.node_count());
  EXPECT_EQ(back.to_string(), text);
  for (const SifState& st : {state_at(1.3, 17.0, 0.2), state_at(5.9, 90.0, -0.9)}) {
    EXPECT_EQ(back.lookup(st)->sigma_along_m, table.lookup(st)->sigma_along_m);
    EXPECT_EQ(back.lookup(st)->mean_along_m, table.lookup(st)->mean_along_m);
  }
}

TEST(SifTable, RefusesMalformedText) {
  const std::string text = test_table().to_string();
  auto error_of = [](const std::string& t) {
    try {
      SifTable::from_string(t);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("something else\n").find("line 1"), std::string::npos);
  EXPECT_NE(error_of(text.substr(0, text.size() / 2)).find("line"), std::string::npos);
  std::string nan = text;
  const auto first_node = nan.find('\n', nan.find("\nnodes ") + 1) + 1;
  nan.replace(first_node, nan.find(' ', first_node) - first_node, "nan");
  EXPECT_NE(error_of(nan).find("finite"), std::string::npos);
  std::string count = text;
  const auto at = count.find("\nnodes ") + 1;
  count.replace(at, count.find('\n', at) - at, "nodes 3");
  EXPECT_NE(error_of(count).find("node count"), std::string::npos);
  std::string field = text;
  field.replace(field.find("seed"), 4, "sead");
  EXPECT_NE(error_of(field).find("unknown field"), std::string::npos);
  std::string twice = text;
  twice.replace(twice.find("seed"), 4, "samples");
  EXPECT_NE(error_of(twice).find("appears twice"), std::string::npos);
  std::string model = text;
  model.replace(model.find("fall_model parabolic"), 20, "fall_model glider");
  EXPECT_NE(error_of(model).find("line 9"), std::string::npos) << error_of(model);
}

TEST(SifTable, ADamagedButWellFormedTableFailsItsChecksum) {
  const std::string text = test_table().to_string();
  auto error_of = [](const std::string& t) {
    try {
      SifTable::from_string(t);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ASSERT_EQ(error_of(text), "");
  // One hex digit of the first node changed: still five finite numbers, so only the checksum
  // can tell.
  std::string damaged = text;
  const auto first_node = damaged.find('\n', damaged.find("\nnodes ") + 1) + 1;
  const auto digit = damaged.find_first_of("123456789abcdef", damaged.find("0x", first_node) + 3);
  damaged[digit] = damaged[digit] == '1' ? '2' : '1';
  EXPECT_NE(error_of(damaged).find("checksum mismatch"), std::string::npos) << error_of(damaged);
  const std::string no_checksum = text.substr(0, text.rfind("checksum"));
  EXPECT_NE(error_of(no_checksum).find("checksum line"), std::string::npos);
  EXPECT_NE(error_of(text + "more\n").find("after the checksum"), std::string::npos);
}

TEST(SifTable, KeyNamesEveryInput) {
  const Layers layers = test::uniform_layers(2, 2, 10.0, 0.0);
  const Vehicle v = corridor_test_vehicle();
  const RiskScene scene = corridor_scene(layers, v);
  const SifTableSpec base = sif_table_spec(test_options(), scene, test_axes());
  EXPECT_EQ(base.key_hash().size(), 16u);
  SifOptions other = test_options();
  other.sigma_cross_speed_mps = 0.6;
  EXPECT_NE(sif_table_spec(other, scene, test_axes()).key(), base.key());
  SifTableAxes axes = test_axes();
  axes.climb_nodes = 7;
  EXPECT_NE(sif_table_spec(test_options(), scene, axes).key_hash(), base.key_hash());
  const RiskScene seeded = corridor_scene(layers, v, 0.01, 8);
  EXPECT_NE(sif_table_spec(test_options(), seeded, test_axes()).key(), base.key());
  // The parabola does not depend on the vehicle's drag data; the drag fall does.
  Vehicle heavier = v;
  heavier.mass_kg = 5.0;
  const RiskScene heavy = corridor_scene(layers, heavier);
  EXPECT_EQ(sif_table_spec(test_options(), heavy, test_axes()).key(), base.key());
  SifOptions drag = test_options();
  drag.corridor.fall_model = FallModel::ballistic;
  EXPECT_NE(sif_table_spec(drag, heavy, test_axes()).key(),
            sif_table_spec(drag, scene, test_axes()).key());
}

TEST(SifTable, DragFallTableReproducesItsMonteCarlo) {
  const Layers layers = test::uniform_layers(2, 2, 10.0, 0.0);
  const Vehicle v = corridor_test_vehicle();
  SifOptions o = test_options();
  o.samples = 200;
  o.corridor.fall_model = FallModel::ballistic;
  SifTableAxes a = test_axes();
  a.sqrt_pi_nodes = 3;
  a.h_hat_nodes = 3;
  a.climb_nodes = 2;
  const SifTable table = SifTable::build(sif_table_spec(o, corridor_scene(layers, v), a));
  BallisticParams p;
  p.mass_kg = 3.75;
  p.frontal_area_m2 = 0.1;
  const BallisticDescent fall(p);
  const SifState st = state_at(3.0, std::sqrt(500.0), 1.0);
  const SifStats mc = sif_monte_carlo(st, o, fall, 0.9, table.spec().seed);
  const auto t = table.lookup(st);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->sigma_along_m, mc.sigma_along_m, 1e-9 * mc.sigma_along_m);
  // Drag shortens the throw against the parabola.
  EXPECT_LT(t->mean_along_m, sif_linearised_parabolic(st, o).mean_along_m);
}

TEST(SifTable, EvaluatorWithTheTableMatchesFreshMonteCarlo) {
  const Layers layers = test::random_layers(60, 60, 10.0, 2e-3, 17);
  const Vehicle v = corridor_test_vehicle();
  const RiskScene scene = corridor_scene(layers, v);
  const auto table = std::make_shared<const SifTable>(test_table());
  const Trajectory t = test::climbing_test_trajectory({-560.0, 100.0}, 0.3);
  const RiskResult fresh = SifCorridorEvaluator(test_options()).evaluate(t, scene);
  const RiskResult tabled = SifCorridorEvaluator(test_options(), table).evaluate(t, scene);
  const double change = std::abs(tabled.fatalities_per_mission / fresh.fatalities_per_mission - 1);
  std::cout << "  climbing trajectory, table against fresh Monte Carlo: " << 100 * change << "%\n  "
            << tabled.report << "\n";
  // Interpolation errors of < 1% in the sigmas move the total by less than that.
  EXPECT_LT(change, 0.01);
  EXPECT_NE(tabled.report.find("from the table"), std::string::npos);
  // A table for other inputs is refused.
  SifOptions other = test_options();
  other.sigma_altitude_m = 3.0;
  EXPECT_THROW(SifCorridorEvaluator(other, table).evaluate(t, scene), InputError);
}

}  // namespace
}  // namespace riskplan
