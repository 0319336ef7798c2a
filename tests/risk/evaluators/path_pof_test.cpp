// Tests of the path POF evaluator of 004 (risk/src/evaluators/path_pof.cpp).

#include "riskplan/risk/evaluators/path_pof.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "riskplan/core/error.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan/risk/descent/ballistic.hpp"
#include "riskplan/risk/descent/descent.hpp"
#include "riskplan/risk/harm/fatality.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

constexpr std::array<DescentEvent, 4> kEvents{DescentEvent::ballistic, DescentEvent::glide,
                                              DescentEvent::parachute, DescentEvent::flyaway};

// The Penguin C of the catalogue with every descent input fixed, so that each event's impact
// energy is a single number the test can compute from the descent model.
Vehicle fixed_penguin() {
  Vehicle v = catalogue_vehicle("Penguin C");
  v.descent.ballistic_drag_coef = Distribution::fixed(0.9);
  v.descent.initial_speed_mps = Distribution::fixed(21.0);
  v.descent.initial_vertical_speed_mps = Distribution::fixed(0.0);
  v.descent.glide_ratio = Distribution::fixed(12.0);
  v.descent.parachute_drag_coef = Distribution::fixed(1.14);
  return v;
}

// A square map of `size_m` centred on the origin, uniform density.
Layers uniform_layers(double size_m, double cell_m, double density_ppm2) {
  const auto n = static_cast<std::size_t>(size_m / cell_m);
  Layers l;
  l.population_ppm2 =
      Grid<double>(test::make_geometry(n, n, cell_m, size_m / 2, -size_m / 2), density_ppm2);
  return l;
}

// People per m^2 as a Gaussian mixture over a background (002 3.2.5), on a map of `size_m`.
Layers mixture_layers(double size_m, double cell_m, const Vec2& shift = Vec2::Zero()) {
  const auto n = static_cast<std::size_t>(size_m / cell_m);
  Layers l;
  l.population_ppm2 = Grid<double>(
      test::make_geometry(n, n, cell_m, size_m / 2 + shift.x(), -size_m / 2 + shift.y()), 0.0);
  const std::array<std::array<double, 4>, 4> towns{{{300.0, 200.0, 250.0, 0.004},
                                                    {-400.0, -300.0, 150.0, 0.008},
                                                    {900.0, -600.0, 400.0, 0.002},
                                                    {-1200.0, 800.0, 300.0, 0.003}}};
  const GridGeometry& g = l.population_ppm2.geometry();
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const Vec2 p = g.cell_center({r, c}) - shift;
      double rho = 5e-5;  // 50 people per km^2 of countryside
      for (const auto& t : towns)
        rho += t[3] * std::exp(-0.5 * (std::pow(p.x() - t[0], 2) + std::pow(p.y() - t[1], 2)) /
                               (t[2] * t[2]));
      l.population_ppm2(r, c) = rho;
    }
  }
  return l;
}

Trajectory straight(const Vec2& start_ne, double heading_rad, double altitude_m, double length_m) {
  Pose start;
  start.position_ned_m = Vec3(start_ne.x(), start_ne.y(), -altitude_m);
  start.heading_rad = heading_rad;
  return Trajectory(start, {Primitive{21.0, 0.0, 0.0, length_m / 21.0}});
}

// A route with a turn and a climb, over the mixture's towns.
Trajectory route(const Vec2& start_ne) {
  Pose start;
  start.position_ned_m = Vec3(start_ne.x(), start_ne.y(), -100.0);
  start.heading_rad = 0.3;
  return Trajectory(start, {Primitive{21.0, 0.0, 0.0, 60.0}, Primitive{21.0, 0.0, 0.05, 30.0},
                            Primitive{21.0, 1.0, 0.0, 40.0}});
}

FailureRates table4_rates() {
  return {1.0 / 125.0, 1.0 / 150.0, 1.0 / 100.0, 1.0 / 200.0};  // 004 Table 4
}

// 004 Table 3 wind: N(7, 3) m/s moving towards psi = 0.44 rad (ccw from east), sigma 0.17 rad.
Wind table3_wind() {
  Wind w;
  w.from_rad = meteorological_from_psi(0.44);
  w.from_std_rad = 0.17;
  w.speed_mps = 7.0;
  w.speed_std_mps = 3.0;
  return w;
}

// Coarse settings where a property does not depend on resolution (keeps the tests fast).
PathPofOptions coarse() {
  PathPofOptions o;
  for (PofEventOptions& e : o.events)
    e.kernel_nodes = 3;
  o.flyaway_max_range_m = 3000.0;
  o.flyaway_sigma_va_m = 300.0;
  return o;
}

double sum_events(const RiskResult& r) {
  double s = 0.0;
  for (const auto& [name, v] : r.events_per_flight_hour)
    s += v;
  return s;
}

TEST(PathPof, UniformPopulationAndShelteringGiveTheAnalyticValue) {
  const double rho = 2e-4;     // 200 people per km^2
  const double shelter = 6.0;  // 001 scale: 60% sheltered, 40% exposed
  Layers layers = uniform_layers(16000.0, 100.0, rho);
  layers.sheltering = Grid<double>(layers.geometry(), shelter);
  const Vehicle v = fixed_penguin();
  const RiskScene scene{layers, v, table3_wind(), table4_rates(), 0.0, 1};
  PathPofOptions o = coarse();
  o.event(DescentEvent::flyaway).kernel_cell_m = 50.0;  // 20 x 20 points per 1 km cell
  const PathPofEvaluator pof(o);
  const auto r = pof.evaluate_detailed(straight({-1000.0, 0.0}, 0.0, 100.0, 2000.0), scene);

  // Expected: rate x exposed fraction x A_person x rho x P(fatal | hit at the event's energy).
  const double rho_air = kSeaLevelDensity_kgpm3;  // ISA at the reference altitude 0
  DescentInput in;
  in.altitude_m = 100.0;
  in.airspeed_mps = 21.0;
  in.drag_coef = 0.9;
  in.glide_ratio = 12.0;
  in.parachute_drag_coef = 1.14;
  const BallisticDescent ballistic({16.0, 0.1, rho_air, kStandardGravity_mps2});
  const GlideDescent glide({16.0, 16.0});
  const ParachuteDescent chute({16.0, 0.1, 12.57, 2.0, rho_air, kStandardGravity_mps2});
  BluntCriterionParams bc_ballistic, bc_glide;
  bc_ballistic.impact_area_m2 = v.descent.impact_area_ballistic_m2;
  bc_glide.impact_area_m2 = v.descent.impact_area_glide_m2;
  const double e_glide = glide.descend(in).impact_energy_j;
  const std::array<double, 4> p_fatal{
      BluntCriterionFatality(bc_ballistic).probability(ballistic.descend(in).impact_energy_j, 0),
      BluntCriterionFatality(bc_glide).probability(e_glide, 0),
      AwkeFatality().probability(chute.descend(in).impact_energy_j, 0),
      BluntCriterionFatality(bc_glide).probability(e_glide, 0)};  // flyaway ends in a glide
  const std::array<double, 4> rates{1.0 / 125, 1.0 / 150, 1.0 / 100, 1.0 / 200};
  const double exposed = 1.0 - shelter / 10.0;
  double joint = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const double expected = rates[i] * exposed * o.events[i].person_area_m2 * rho * p_fatal[i];
    const double got = r.result.events_per_flight_hour.at(std::string(to_string(kEvents[i])));
    // Kernels conserve mass exactly (bilinear deposits) and lie inside the map: 1e-9. The
    // flyaway density is integrated by the midpoint rule on 50 m points, whose error at the
    // cone's kink and edge is below 1e-3 of the mass.
    const double tol = kEvents[i] == DescentEvent::flyaway ? 1e-3 : 1e-9;
    EXPECT_NEAR(got, expected, tol * expected) << to_string(kEvents[i]);
    EXPECT_GT(p_fatal[i], 0.0);
    joint += expected;
  }
  EXPECT_NEAR(r.result.fatalities_per_flight_hour, joint, 1e-3 * joint);
  EXPECT_NEAR(r.result.fatalities_per_flight_hour, sum_events(r.result), 1e-15 * joint);
  EXPECT_LT(r.result.lost_mass, 1e-3);  // the same quadrature bound for the flyaway share
  // Per mission = per hour x hours; per primitive sums to the total.
  EXPECT_NEAR(r.result.fatalities_per_mission,
              r.result.fatalities_per_flight_hour * r.result.duration_s / 3600.0, 1e-3 * joint);
}

TEST(PathPof, EventFactorSheltering) {
  // Without the layer (or with PofSheltering::event_factor) 004's S of each event applies.
  const double rho = 1e-4;
  Layers layers = uniform_layers(8000.0, 100.0, rho);
  layers.sheltering = Grid<double>(layers.geometry(), 9.0);
  const Vehicle v = fixed_penguin();
  const RiskScene scene{layers, v, Wind{}, {0.01, 0.0, 0.0, 0.0}, 0.0, 1};
  PathPofOptions o = coarse();
  o.event(DescentEvent::ballistic).fatality = PofFatality::certain;
  o.sheltering = PofSheltering::event_factor;
  const auto r = PathPofEvaluator(o).evaluate(straight({0, 0}, 1.0, 80.0, 500.0), scene);
  // 0.01 x S 0.3 x A_person 0.3 x rho, every hit fatal; mass exact to rounding.
  const double expected = 0.01 * 0.3 * 0.3 * rho;
  EXPECT_NEAR(r.events_per_flight_hour.at("ballistic"), expected, 1e-12 * expected);
  EXPECT_EQ(r.events_per_flight_hour.at("glide"), 0.0);
}

TEST(PathPof, DoublingAFailureRateDoublesThatEventOnly) {
  const Layers layers = mixture_layers(6000.0, 20.0);
  const Vehicle v = catalogue_vehicle("Penguin C");
  FailureRates rates = table4_rates();
  const RiskScene base{layers, v, table3_wind(), rates, 0.0, 1};
  rates.glide_per_h *= 2.0;
  const RiskScene doubled{layers, v, table3_wind(), rates, 0.0, 1};
  const PathPofEvaluator pof(coarse());
  const Trajectory t = route({-1500.0, -500.0});
  const RiskResult a = pof.evaluate(t, base), b = pof.evaluate(t, doubled);
  // The rate is a factor of eq 1; everything else is computed identically: rounding only.
  EXPECT_NEAR(b.events_per_flight_hour.at("glide"), 2.0 * a.events_per_flight_hour.at("glide"),
              1e-12 * a.events_per_flight_hour.at("glide"));
  for (const char* e : {"ballistic", "parachute", "flyaway"})
    EXPECT_EQ(b.events_per_flight_hour.at(e), a.events_per_flight_hour.at(e)) << e;
  EXPECT_GT(a.events_per_flight_hour.at("glide"), 0.0);
}

TEST(PathPof, TranslatingTheWholeSceneLeavesThePofUnchanged) {
  const Vec2 shift(1234.5, -777.25);
  const Layers here = mixture_layers(6000.0, 20.0);
  const Layers there = mixture_layers(6000.0, 20.0, shift);
  const Vehicle v = catalogue_vehicle("Penguin C");
  const RiskScene a{here, v, table3_wind(), table4_rates(), 0.0, 1};
  const RiskScene b{there, v, table3_wind(), table4_rates(), 0.0, 1};
  const PathPofEvaluator pof(coarse());
  const RiskResult ra = pof.evaluate(route({-1500.0, -500.0}), a);
  const RiskResult rb = pof.evaluate(route(Vec2(-1500.0, -500.0) + shift), b);
  for (const auto& [name, value] : ra.events_per_flight_hour) {
    // Same relative geometry; only rounding of the shifted coordinates differs, which can move
    // a kernel point that sits on a cell edge to the neighbouring cell of a smooth density.
    EXPECT_NEAR(rb.events_per_flight_hour.at(name), value, 1e-6 * value) << name;
    EXPECT_GT(value, 0.0) << name;
  }
  ASSERT_EQ(ra.primitives.size(), rb.primitives.size());
  for (std::size_t k = 0; k < ra.primitives.size(); ++k)
    EXPECT_NEAR(rb.primitives[k].fatalities_per_mission, ra.primitives[k].fatalities_per_mission,
                1e-6 * ra.primitives[k].fatalities_per_mission);
}

TEST(PathPof, HalvingThePerEventResolutionChangesThePathPofByLessThanTenPercent) {
  const Layers layers = mixture_layers(6000.0, 20.0);
  const Vehicle v = catalogue_vehicle("Penguin C");
  const RiskScene scene{layers, v, table3_wind(), table4_rates(), 0.0, 1};
  PathPofOptions o = coarse();
  PathPofOptions fine = o;
  for (PofEventOptions& e : fine.events) {
    e.sample_spacing_m /= 2.0;
    e.kernel_cell_m /= 2.0;
    e.population_cell_m /= 2.0;
  }
  const Trajectory t = route({-1500.0, -500.0});
  const RiskResult a = PathPofEvaluator(o).evaluate(t, scene);
  const RiskResult b = PathPofEvaluator(fine).evaluate(t, scene);
  std::printf("resolution: joint %.4g (Table 4 cells) vs %.4g (half)\n",
              a.fatalities_per_flight_hour, b.fatalities_per_flight_hour);
  // Issue 5: the POF must not scale with the cell area (people are conserved): < 10%.
  EXPECT_LT(std::abs(b.fatalities_per_flight_hour / a.fatalities_per_flight_hour - 1.0), 0.1);
  for (const auto& [name, value] : a.events_per_flight_hour) {
    std::printf("  %-9s %.4g vs %.4g\n", name.c_str(), value, b.events_per_flight_hour.at(name));
    EXPECT_LT(std::abs(b.events_per_flight_hour.at(name) / value - 1.0), 0.1) << name;
  }
}

TEST(PathPof, HalvingTheResolutionOnTheCityExampleChangesThePofByLessThanTenPercent) {
  const Mission m = load_mission(test::source_dir() / "missions/examples/city_center.yaml");
  const RiskScene scene{m.layers, m.vehicle, m.wind, m.failure_rates, m.reference.alt_m, m.seed};
  PathPofOptions o;
  for (PofEventOptions& e : o.events)
    e.kernel_nodes = std::min<std::size_t>(e.kernel_nodes, 4);  // coarse quadrature: fast
  PathPofOptions half = o;
  for (PofEventOptions& e : half.events) {
    e.sample_spacing_m /= 2.0;
    e.kernel_cell_m /= 2.0;
    e.population_cell_m /= 2.0;
  }
  for (const char* name : {"straight", "south_bypass"}) {
    const Trajectory& t = m.find_trajectory(name)->trajectory;
    const RiskResult a = PathPofEvaluator(o).evaluate(t, scene);
    const RiskResult b = PathPofEvaluator(half).evaluate(t, scene);
    std::printf("city %-12s joint %.4g (Table 4) vs %.4g (half)\n", name,
                a.fatalities_per_flight_hour, b.fatalities_per_flight_hour);
    // Issue 5: people are conserved, so the POF does not grow with finer cells: < 10%.
    EXPECT_LT(std::abs(b.fatalities_per_flight_hour / a.fatalities_per_flight_hour - 1.0), 0.1);
    for (const auto& [event, value] : a.events_per_flight_hour) {
      std::printf("  %-9s %.4g vs %.4g\n", event.c_str(), value,
                  b.events_per_flight_hour.at(event));
      EXPECT_GT(value, 0.0) << event;
      // The ballistic footprint (tens of metres) over 10 m city blocks whose sheltering
      // alternates between 7.5 and 2.5 sees a different exposed share in 25 m and 12.5 m
      // population cells: time_quality_study finds +16% for 25 m against a 12.5 m reference on
      // 'straight' and +2% on 'south_bypass', a resolution effect of that one event, not a
      // growth with the cell area (the joint POF above stays within 10%); 20% bounds it.
      const double bound = event == "ballistic" ? 0.2 : 0.1;
      EXPECT_LT(std::abs(b.events_per_flight_hour.at(event) / value - 1.0), bound) << event;
    }
  }
}

TEST(PathPof, ImpactsOffTheMapAreLostMassNotNan) {
  const double rho = 1e-4;
  const Layers layers = uniform_layers(3000.0, 50.0, rho);
  const Vehicle v = fixed_penguin();
  Wind east;  // strong wind from the west carries the glide off the east edge
  east.from_rad = 1.5 * std::acos(-1.0);
  east.speed_mps = 10.0;
  const RiskScene scene{layers, v, east, table4_rates(), 0.0, 1};
  const PathPofEvaluator pof(coarse());
  // Flying east 100 m from the east edge: the glide (1.2 km ahead) lands off the map.
  const auto edge =
      pof.evaluate_detailed(straight({0.0, 1300.0}, 0.5 * std::acos(-1.0), 100.0, 99.0), scene);
  const auto centre =
      pof.evaluate_detailed(straight({0.0, -1400.0}, 0.5 * std::acos(-1.0), 100.0, 99.0), scene);
  for (const auto& [name, value] : edge.result.events_per_flight_hour)
    EXPECT_TRUE(std::isfinite(value)) << name;
  EXPECT_TRUE(std::isfinite(edge.result.lost_mass));
  EXPECT_GT(edge.result.lost_mass, 0.1);
  const PofEventTotal& glide = edge.events[1];
  EXPECT_GT(glide.lost_mass, 0.99);  // 1.2 km glide + drift from 200 m short of the edge
  EXPECT_LT(edge.result.events_per_flight_hour.at("glide"),
            0.01 * centre.result.events_per_flight_hour.at("glide"));
  for (double lost : edge.series[1].lost_mass) {
    EXPECT_GE(lost, 0.0);
    EXPECT_LE(lost, 1.0);
  }
}

TEST(PathPof, SeriesCoverTheFlightAndAverageToTheEventTotals) {
  const Layers layers = mixture_layers(6000.0, 20.0);
  const Vehicle v = catalogue_vehicle("Penguin C");
  const RiskScene scene{layers, v, table3_wind(), table4_rates(), 0.0, 1};
  const Trajectory t = route({-1500.0, -500.0});
  const auto r = PathPofEvaluator(coarse()).evaluate_detailed(t, scene);
  ASSERT_EQ(r.series.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const PofSeries& s = r.series[i];
    double time = 0.0, weighted = 0.0;
    for (std::size_t j = 0; j < s.time_s.size(); ++j) {
      time += s.duration_s[j];
      weighted += s.fatalities_per_flight_hour[j] * s.duration_s[j];
      if (j > 0) {
        EXPECT_GT(s.time_s[j], s.time_s[j - 1]);
      }
    }
    EXPECT_NEAR(time, t.duration_s(), 1e-9 * t.duration_s());  // sums of exact fractions
    EXPECT_NEAR(weighted / time, r.events[i].fatalities_per_flight_hour,
                1e-12 * r.events[i].fatalities_per_flight_hour);
    EXPECT_EQ(s.time_s.size(), r.events[i].samples);
  }
  // 130 s at 21 m/s is 2730 m: ceil(length / 25 m) ballistic samples per primitive.
  EXPECT_EQ(r.events[0].samples, 51u + 26u + 34u);
  EXPECT_LT(r.events[0].kernels_built, r.events[0].samples);  // the cache is used
  double per_mission = 0.0;
  for (const PrimitiveRisk& p : r.result.primitives)
    per_mission += p.fatalities_per_mission;
  EXPECT_NEAR(per_mission, r.result.fatalities_per_mission, 1e-12 * per_mission);
}

TEST(PathPof, ConcurrentEvaluationsGiveTheSameResult) {
  const Layers layers = mixture_layers(6000.0, 20.0);
  const Vehicle v = catalogue_vehicle("Penguin C");
  const RiskScene scene{layers, v, table3_wind(), table4_rates(), 0.0, 1};
  const Trajectory t = route({-1500.0, -500.0});
  const PathPofEvaluator pof(coarse());
  RiskResult a, b;
  std::thread ta([&] { a = pof.evaluate(t, scene); });
  std::thread tb([&] { b = pof.evaluate(t, scene); });
  ta.join();
  tb.join();
  EXPECT_EQ(a.events_per_flight_hour, b.events_per_flight_hour);
  // Worker threads inside one evaluation fill per-sample slots: the same numbers, bit for bit.
  PathPofOptions threaded = coarse();
  threaded.threads = 3;
  const RiskResult c = PathPofEvaluator(threaded).evaluate(t, scene);
  EXPECT_EQ(c.events_per_flight_hour, a.events_per_flight_hour);
  EXPECT_EQ(c.lost_mass, a.lost_mass);
}

TEST(PathPof, RefusesBadInput) {
  PathPofOptions o;
  o.event(DescentEvent::glide).sample_spacing_m = 0.0;
  try {
    PathPofEvaluator bad(o);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("glide.sample_spacing_m"), std::string::npos);
  }
  o = PathPofOptions{};
  o.event(DescentEvent::parachute).exposure_factor = 1.5;
  EXPECT_THROW(PathPofEvaluator{o}, InputError);
  o = PathPofOptions{};
  o.cache.heading_rad = -1.0;
  EXPECT_THROW(PathPofEvaluator{o}, InputError);

  const Layers layers = uniform_layers(2000.0, 50.0, 1e-4);
  const Vehicle v = catalogue_vehicle("Penguin C");
  const RiskScene scene{layers, v, Wind{}, table4_rates(), 0.0, 1};
  const PathPofEvaluator pof(coarse());
  // Leaves the map (the east edge is at 1000 m).
  EXPECT_THROW(pof.evaluate(straight({0, 0}, 0.5 * std::acos(-1.0), 100.0, 1500.0), scene),
               InputError);
  EXPECT_THROW(pof.evaluate(Trajectory{}, scene), InputError);
  FailureRates negative = table4_rates();
  negative.parachute_per_h = -1.0;
  const RiskScene bad_rates{layers, v, Wind{}, negative, 0.0, 1};
  EXPECT_THROW(pof.evaluate(straight({0, 0}, 0.0, 100.0, 200.0), bad_rates), InputError);
  // Flyaway range from the endurance: a flight longer than it is refused, naming the time.
  Vehicle short_lived = v;
  short_lived.endurance_s = 5.0;
  const RiskScene tired{layers, short_lived, Wind{}, table4_rates(), 0.0, 1};
  PathPofOptions endurance = coarse();
  endurance.flyaway_max_range_m = 0.0;
  EXPECT_THROW(PathPofEvaluator(endurance).evaluate(straight({0, 0}, 0.0, 100.0, 400.0), tired),
               InputError);
}

TEST(PathPof, KoldingAalborgModifiedPathLowersTheSmallFootprintEvents) {
  const Mission m = load_mission(test::source_dir() / "missions/examples/kolding_aalborg.yaml");
  const RiskScene scene{m.layers, m.vehicle, m.wind, m.failure_rates, m.reference.alt_m, m.seed};
  // Coarser than Table 4 to keep the test fast (also under sanitizers): twice the spacing and
  // kernel cell, 3 quadrature nodes. time_quality_study puts each of these changes within 3% of
  // the Table 4 result on this flight, far below the factor 5 between the paths.
  PathPofOptions o;
  for (PofEventOptions& e : o.events) {
    e.sample_spacing_m *= 2.0;
    e.kernel_cell_m *= 2.0;
    e.kernel_nodes = std::min<std::size_t>(e.kernel_nodes, 3);
  }
  o.threads = 2;
  const PathPofEvaluator pof{o};
  const NamedTrajectory* original = m.find_trajectory("original");
  const NamedTrajectory* modified = m.find_trajectory("modified");
  ASSERT_NE(original, nullptr);
  ASSERT_NE(modified, nullptr);
  const RiskResult a = pof.evaluate(original->trajectory, scene);
  const RiskResult b = pof.evaluate(modified->trajectory, scene);
  std::printf("POF per flight hour  ballistic    glide        parachute    flyaway      joint\n");
  for (const auto& [name, r] : {std::pair{"original", &a}, std::pair{"modified", &b}}) {
    std::printf("%-20s %-12.3g %-12.3g %-12.3g %-12.3g %-12.3g\n", name,
                r->events_per_flight_hour.at("ballistic"), r->events_per_flight_hour.at("glide"),
                r->events_per_flight_hour.at("parachute"), r->events_per_flight_hour.at("flyaway"),
                r->fatalities_per_flight_hour);
  }
  // 004 Table 6: the modified path avoids the towns, so the events that land near the path drop.
  for (const char* e : {"ballistic", "glide", "parachute"})
    EXPECT_LT(b.events_per_flight_hour.at(e), 0.8 * a.events_per_flight_hour.at(e)) << e;
  // ... while the flyaway, whose footprint is tens of km, is nearly unchanged (004: equal to two
  // digits); 10% allows for the different flight times and routes.
  EXPECT_NEAR(b.events_per_flight_hour.at("flyaway"), a.events_per_flight_hour.at("flyaway"),
              0.1 * a.events_per_flight_hour.at("flyaway"));
  EXPECT_LT(b.fatalities_per_flight_hour, a.fatalities_per_flight_hour);
}

}  // namespace
}  // namespace riskplan
