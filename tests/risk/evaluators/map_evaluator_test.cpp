#include "riskplan/risk/evaluators/map_evaluator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan_test/support.hpp"
#include "riskplan_test/vehicles.hpp"

namespace riskplan {
namespace {

// 1 km square of 10 m cells with its north-west corner at (1000, 0).
GridGeometry square() {
  return test::make_geometry(100, 100, 10.0, 1000.0, 0.0);
}

// East along north = 500 m from east = 50 m: a 30 s leg and a 20 s right turn at 2 deg/s.
Trajectory leg_and_turn() {
  return Trajectory({Vec3(500.0, 50.0, -50.0), 0.5 * kPi},
                    {{18.0, 0.0, 0.0, 30.0}, {18.0, 0.0, deg_to_rad(2.0), 20.0}});
}

TEST(RiskMapEvaluatorTest, UniformMapGivesValueTimesFlightHours) {
  const double value = 3.7e-5;
  const RiskMapEvaluator evaluator(Grid<double>(square(), value), std::nullopt);
  EXPECT_EQ(evaluator.name(), "map");
  const Trajectory t = leg_and_turn();
  const RiskResult r = evaluator.evaluate(t);
  // The midpoint sum of a constant is exact up to rounding (~1e-16 per sample, 300 samples).
  EXPECT_NEAR(r.fatalities_per_mission, value * 50.0 / 3600.0, 1e-13 * value);
  EXPECT_NEAR(r.fatalities_per_flight_hour, value, 1e-12 * value);
  ASSERT_EQ(r.primitives.size(), 2u);
  EXPECT_NEAR(r.primitives[0].fatalities_per_mission, value * 30.0 / 3600.0, 1e-13 * value);
  EXPECT_NEAR(r.primitives[1].fatalities_per_mission, value * 20.0 / 3600.0, 1e-13 * value);
  EXPECT_NEAR(r.primitives[1].fatalities_per_flight_hour, value, 1e-12 * value);
  EXPECT_EQ(r.method, "map");
}

TEST(RiskMapEvaluatorTest, RiskFollowsTheCellsUnderTheTrack) {
  // Risk 1e-4 per hour east of 500 m, 0 west of it: the 30 s leg from east 50 m at 18 m/s ends
  // at east 590 m, so 90 m of its 540 m (5 s) lie over the risky half.
  Grid<double> map(square(), 0.0);
  for (std::size_t r = 0; r < map.rows(); ++r)
    for (std::size_t c = 50; c < map.cols(); ++c)
      map(r, c) = 1e-4;
  const RiskMapEvaluator evaluator(map, std::nullopt);
  const Trajectory t({Vec3(500.0, 50.0, -50.0), 0.5 * kPi}, {{18.0, 0.0, 0.0, 30.0}});
  // Samples every quarter cell (0.139 s): the boundary cell is resolved to one sample.
  EXPECT_NEAR(evaluator.evaluate(t).fatalities_per_mission, 1e-4 * 5.0 / 3600.0,
              1e-4 * 0.14 / 3600.0);
}

TEST(RiskMapEvaluatorTest, EventMapsAddUpToTheTotalAndBlockedSamplesAreReported) {
  RiskMap map;
  map.geometry = square();
  map.total_per_h = Grid<double>(map.geometry, 0.0);
  map.blocked = Grid<double>(map.geometry, 0.0);
  const double per_event[4] = {1e-5, 2e-5, 3e-5, 4e-5};
  for (std::size_t e = 0; e < 4; ++e) {
    map.events[e].event = kMapEvents[e];
    map.events[e].risk_per_h = Grid<double>(map.geometry, per_event[e]);
  }
  map.total_per_h = Grid<double>(map.geometry, 1e-4);
  // A blocked strip north-south at east 300-400 m, crossed by the leg (at 18 m/s: 5.6 s).
  for (std::size_t r = 0; r < 100; ++r)
    for (std::size_t c = 30; c < 40; ++c)
      map.blocked(r, c) = 1.0;
  const RiskMapEvaluator evaluator(map);
  const RiskResult r = evaluator.evaluate(leg_and_turn());
  double sum = 0.0;
  for (std::size_t e = 0; e < 4; ++e) {
    const std::string name(to_string(kMapEvents[e]));
    ASSERT_EQ(r.events_per_flight_hour.count(name), 1u);
    EXPECT_NEAR(r.events_per_flight_hour.at(name), per_event[e], 1e-12 * per_event[e]);
    sum += r.events_per_flight_hour.at(name);
  }
  EXPECT_NEAR(sum, r.fatalities_per_flight_hour, 1e-12 * sum);
  // 100 m of blocked cells at 4 samples per 10 m: about 40 samples.
  EXPECT_NE(r.report.find(" 40 of them"), std::string::npos) << r.report;
  EXPECT_EQ(&evaluator.risk_per_h(), &evaluator.risk_per_h());
  EXPECT_EQ(evaluator.blocked()(0, 35), 1.0);
  EXPECT_EQ(*evaluator.risk_at(Vec2(500.0, 500.0)), 1e-4);
}

TEST(RiskMapEvaluatorTest, ComputedMapCanBeEvaluatedThroughTheInterface) {
  const GridGeometry g = test::make_geometry(40, 40, 20.0, 800.0, 0.0);
  Layers layers;
  layers.population_ppm2 = Grid<double>(g, 1e-3);
  RiskMapOptions o;
  o.cell_m = 20.0;
  o.flyaway_max_range_m = 200.0;
  o.nodes_per_dimension = 6;
  const FailureRates rates{0.005, 0.005, 0.01, 0.004};
  const RiskMap map = compute_risk_map(layers, test::phantom(), Wind{}, rates, o);
  const RiskMapEvaluator evaluator(map);
  const Vehicle v = test::phantom();
  const RiskScene scene{layers, v, Wind{}, rates};
  const RiskEvaluator& base = evaluator;
  const Trajectory t({Vec3(400.0, 100.0, -50.0), 0.5 * kPi}, {{10.0, 0.0, 0.0, 50.0}});
  const RiskResult r = base.evaluate(t, scene);
  EXPECT_GT(r.fatalities_per_flight_hour, map.summary.final.min);
  EXPECT_LT(r.fatalities_per_flight_hour, map.summary.final.max);
}

TEST(RiskMapEvaluatorTest, BadMapsAndTrajectoriesOffTheMapAreRefused) {
  Grid<double> marked(square(), 1e-5);
  marked(3, 4) = -1.0;
  EXPECT_THROW(RiskMapEvaluator(marked, std::nullopt), InputError);
  EXPECT_THROW(RiskMapEvaluator(Grid<double>(square(), 1e-5),
                                Grid<double>(test::make_geometry(5, 5, 10.0), 0.0)),
               InputError);
  MapEvaluatorOptions bad;
  bad.max_step_s = 0.0;
  EXPECT_THROW(RiskMapEvaluator(Grid<double>(square(), 1e-5), std::nullopt, bad), InputError);
  const RiskMapEvaluator evaluator(Grid<double>(square(), 1e-5), std::nullopt);
  const Trajectory out({Vec3(500.0, 900.0, -50.0), 0.5 * kPi}, {{18.0, 0.0, 0.0, 30.0}});
  EXPECT_THROW(evaluator.evaluate(out), InputError);
}

TEST(RiskMapEvaluatorTest, LostMassIsTheTimeMeanOfTheMapsAndRateWeightedOverEvents) {
  RiskMap map;
  map.geometry = square();
  map.total_per_h = Grid<double>(map.geometry, 1e-4);
  map.blocked = Grid<double>(map.geometry, 0.0);
  const double rates[4] = {1.0, 3.0, 0.0, 0.0};
  for (std::size_t e = 0; e < 4; ++e) {
    map.events[e].event = kMapEvents[e];
    map.events[e].rate_per_h = rates[e];
    map.events[e].risk_per_h = Grid<double>(map.geometry, 2.5e-5);
    map.events[e].lost_mass = Grid<double>(map.geometry, 0.0);
  }
  // The first event loses 0.2 of its impacts over the west half of the map (east < 500 m).
  for (std::size_t r = 0; r < 100; ++r)
    for (std::size_t c = 0; c < 50; ++c)
      map.events[0].lost_mass(r, c) = 0.2;
  map.events[1].lost_mass = Grid<double>(map.geometry, 0.1);
  const RiskMapEvaluator evaluator(map);
  // Straight east from east 100 m to 900 m at 20 m/s: half the time over each half.
  const Trajectory t(Pose{Vec3(500.0, 100.0, -50.0), 0.5 * std::acos(-1.0)},
                     {Primitive{20.0, 0.0, 0.0, 40.0}});
  const RiskResult r = evaluator.evaluate(t);
  // Midpoint samples a quarter cell apart: the split at east 500 m falls between two samples,
  // so the time shares are exact to rounding.
  EXPECT_NEAR(r.lost_mass_by_event.at(std::string(to_string(kMapEvents[0]))), 0.1, 1e-12);
  EXPECT_NEAR(r.lost_mass_by_event.at(std::string(to_string(kMapEvents[1]))), 0.1, 1e-12);
  EXPECT_EQ(r.lost_mass_by_event.at(std::string(to_string(kMapEvents[2]))), 0.0);
  EXPECT_NEAR(r.lost_mass, (1.0 * 0.1 + 3.0 * 0.1) / 4.0, 1e-12);
  ASSERT_EQ(r.primitives.size(), 1u);
  EXPECT_NEAR(r.primitives[0].lost_mass, r.lost_mass, 1e-12);
  // A lost-mass grid on another geometry is refused.
  map.events[3].lost_mass = Grid<double>(test::make_geometry(10, 10, 10.0), 0.0);
  EXPECT_THROW(RiskMapEvaluator{map}, InputError);
}

}  // namespace
}  // namespace riskplan
