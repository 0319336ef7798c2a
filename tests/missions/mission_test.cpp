// The coastal-town example (missions/examples/coastal_town.yaml) and Mission's own methods.

#include "riskplan/missions/mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

constexpr double kPerHectare = 1e4;  // m^2 in a hectare

Mission example() {
  return load_mission(test::source_dir() / "missions" / "examples" / "coastal_town.yaml");
}

// Mean population density under a trajectory's ground track [people per hectare].
double mean_density_pph(const Mission& m, const Trajectory& t) {
  double sum = 0.0;
  const auto states = t.sample_by_distance(10.0);
  for (const State& s : states)
    sum += m.layers.population_ppm2.value_at(s.position_ne()).value();
  return sum / static_cast<double>(states.size()) * kPerHectare;
}

TEST(CoastalTownExample, HasTheMapOf000) {
  const Mission m = example();
  const GridGeometry& g = m.layers.geometry();
  EXPECT_EQ(g.rows, 10u);
  EXPECT_EQ(g.cols, 10u);
  EXPECT_EQ(g.size(), 100u);
  EXPECT_EQ(g.cell_m, 100.0);
  const auto& values = m.layers.population_ppm2.values();
  const double max_pph = *std::max_element(values.begin(), values.end()) * kPerHectare;
  double min_land_pph = 1e9;
  for (double v : values) {
    if (v > 0.0)
      min_land_pph = std::min(min_land_pph, v * kPerHectare);
  }
  // 000 "Results": from above 50 down to below 5 people per hectare.
  EXPECT_GT(max_pph, 50.0);
  EXPECT_LT(min_land_pph, 5.0);
  // The sea along the east side is empty: the easternmost column has nobody.
  for (std::size_t row = 0; row < g.rows; ++row)
    EXPECT_EQ(m.layers.population_ppm2(row, 9), 0.0);
  EXPECT_TRUE(m.layers.sheltering.has_value());
  EXPECT_TRUE(m.layers.terrain_height_m.has_value());
  ASSERT_TRUE(m.layers.no_fly.has_value());
  EXPECT_NO_THROW(m.layers.validate());
}

// A mission file refuses duplicate names: a name to add a trajectory under is numbered when
// taken (the re-plan's "planned from 10 s" of a mission re-planned at 10 s before).
TEST(Mission, UnusedTrajectoryNameNumbersANameThatIsTaken) {
  Mission m = example();
  EXPECT_EQ(m.unused_trajectory_name("D"), "D");
  EXPECT_EQ(m.unused_trajectory_name("A"), "A (2)");
  m.trajectories.push_back(
      NamedTrajectory{"A (2)", m.trajectories.front().trajectory, "primitives", {}, {}});
  EXPECT_EQ(m.unused_trajectory_name("A"), "A (3)");
}

// A, B and C are 000's routes; around_hospital is the hand-made start-to-goal baseline of `plan`.
TEST(Mission, LayerSourceFindsTheEntryOfALayerByName) {
  const Mission m = example();
  const LayerSource* terrain = m.layer_source("terrain");
  ASSERT_NE(terrain, nullptr);
  EXPECT_EQ(terrain->layer, "terrain");
  EXPECT_EQ(terrain->file.filename(), "terrain.asc");
  EXPECT_EQ(m.layer_source("obstacles"), nullptr);  // the example has none
}

TEST(CoastalTownExample, HasTrajectoriesABCAndTheBaselineFlownByATalonAt20mpsAnd50m) {
  const Mission m = example();
  EXPECT_EQ(m.vehicle, catalogue_vehicle("Talon"));
  ASSERT_EQ(m.trajectories.size(), 4u);
  for (const char* name : {"A", "B", "C", "around_hospital"}) {
    const NamedTrajectory* t = m.find_trajectory(name);
    ASSERT_NE(t, nullptr) << name;
    for (const Primitive& p : t->trajectory.primitives()) {
      EXPECT_EQ(p.airspeed_mps, 20.0) << name;
      EXPECT_EQ(p.climb_rate_mps, 0.0) << name;
    }
    for (const State& s : t->trajectory.sample_by_distance(10.0)) {
      // Level flight: the closed form keeps the altitude to rounding (1e-9 m).
      EXPECT_NEAR(s.altitude_m(), 50.0, 1e-9) << name;
      EXPECT_TRUE(m.layers.geometry().contains(s.position_ne())) << name;
      EXPECT_FALSE(m.layers.is_no_fly(s.position_ne())) << name << " at t = " << s.time_s;
    }
  }
  EXPECT_EQ(m.find_trajectory("B")->source, "waypoints");
  // around_hospital flies from the planning start to the goal (within its tolerances).
  const Trajectory& h = m.find_trajectory("around_hospital")->trajectory;
  ASSERT_TRUE(m.goal.has_value());
  EXPECT_LE((h.start().position_ned_m - m.start.position_ned_m).norm(), 1e-9);
  EXPECT_LE((h.end().position_ne() - m.goal->pose.position_ned_m.head<2>()).norm(),
            m.goal->position_tolerance_m);
  EXPECT_LE(std::abs(h.end().heading_rad - m.goal->pose.heading_rad),
            *m.goal->heading_tolerance_rad);
}

TEST(CoastalTownExample, TrajectoriesFlySparseGradientAndDenseAreas) {
  const Mission m = example();
  const double a = mean_density_pph(m, m.find_trajectory("A")->trajectory);
  const double b = mean_density_pph(m, m.find_trajectory("B")->trajectory);
  const double c = mean_density_pph(m, m.find_trajectory("C")->trajectory);
  EXPECT_LT(a, 5.0);   // A: the sparse suburbs
  EXPECT_GT(c, 30.0);  // C: the town centre
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  // B crosses the gradient: it starts sparse and ends several times denser.
  const Trajectory& tb = m.find_trajectory("B")->trajectory;
  const double start_pph =
      m.layers.population_ppm2.value_at(tb.start().position_ned_m.head<2>()).value() * kPerHectare;
  const double end_pph =
      m.layers.population_ppm2.value_at(tb.end().position_ne()).value() * kPerHectare;
  EXPECT_LT(start_pph, 5.0);
  EXPECT_GT(end_pph, 3.0 * start_pph);
}

TEST(CoastalTownExample, HasWindRatesSeedStartAndGoal) {
  const Mission m = example();
  EXPECT_EQ(m.wind.from_rad, deg_to_rad(90.0));
  EXPECT_EQ(m.wind.speed_mps, 5.0);
  // 001 Table 3.
  EXPECT_EQ(m.failure_rates.ballistic_per_h, 1.0 / 200.0);
  EXPECT_EQ(m.failure_rates.glide_per_h, 1.0 / 200.0);
  EXPECT_EQ(m.failure_rates.parachute_per_h, 1.0 / 100.0);
  EXPECT_EQ(m.failure_rates.flyaway_per_h, 1.0 / 250.0);
  EXPECT_EQ(m.seed, 42u);
  ASSERT_TRUE(m.goal.has_value());
  EXPECT_TRUE(m.layers.geometry().contains(m.goal->pose.position_ned_m.head<2>()));
  EXPECT_TRUE(m.layers.geometry().contains(m.start.position_ned_m.head<2>()));
}

TEST(Mission, FindTrajectoryReturnsNullForUnknownNames) {
  const Mission m = example();
  EXPECT_EQ(m.find_trajectory("D"), nullptr);
  EXPECT_EQ(m.find_trajectory("a"), nullptr);  // names are case-sensitive
  EXPECT_EQ(m.find_trajectory("C")->name, "C");
}

}  // namespace
}  // namespace riskplan
