// Stencil costs are compared with the evaluators to 1e-9 relative: both sum the same clipped
// areas, only in a probe frame whose corner differs from the map's (rounding of coordinates of
// order 1e3 m, ~1e-13 relative per area).
#include "riskplan/optimizer/edge_cost.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "lattice_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"

namespace riskplan {
namespace {

// 60 x 60 cells of 10 m, north edge 300 m, west edge -300 m; lattice of 20 m with the origin
// 3 m below a cell's north edge and 7 m east of its west edge, so that no lattice point sits on
// a cell line.
struct Fixture {
  Vehicle vehicle = test::talon();
  PrimitiveLibrary library{vehicle, test::small_library_options()};
  Layers layers = test::flat_layers(60, 60, 10.0, 0.0, 300.0, -300.0);
  Lattice lattice{library, layers.geometry(), Vec2(-3.0, 7.0)};
  Fixture() { test::randomise(layers, 0.001, 0.02, 11); }
};

void expect_stencil_matches(const Fixture& f, const RiskEvaluator& evaluator,
                            const std::vector<LatticeState>& states) {
  const RiskScene scene = test::lattice_scene(f.layers, f.vehicle);
  const StencilCostModel model(f.lattice, evaluator, scene);
  std::size_t checked = 0;
  for (const LatticeState& s : states) {
    for (std::size_t m : f.library.moves_from(s.heading, s.layer)) {
      const double expected =
          evaluator.evaluate(f.lattice.trajectory(s, {m}), scene).fatalities_per_mission;
      const double got = model.risk(s, m).value();
      ASSERT_GT(expected, 0.0);
      EXPECT_NEAR(got, expected, 1e-9 * expected)
          << to_string(f.library.moves()[m].kind) << " from " << to_string(s);
      ++checked;
    }
  }
  EXPECT_GT(checked, 20u);
}

TEST(StencilCostModel, EqualsTheDlaRiskOfEveryMoveOverDensityAndSheltering) {
  const Fixture f;
  const DlaCorridorEvaluator dla;
  std::vector<LatticeState> states;
  for (unsigned k = 0; k < 16; ++k) {
    for (unsigned l = 0; l < 2; ++l) {
      states.push_back({0, 0, k, l});
      states.push_back({-4, 3, k, l});
    }
  }
  expect_stencil_matches(f, dla, states);
}

TEST(StencilCostModel, EqualsTheSifRiskOfMovesOverDensityAndSheltering) {
  const Fixture f;
  SifOptions o;
  o.samples = 400;  // enough for a footprint; the comparison is exact for any sample count
  const SifCorridorEvaluator sif(o);
  std::vector<LatticeState> states;
  for (unsigned k = 0; k < 4; ++k)
    states.push_back({2, -1, k, 1});
  expect_stencil_matches(f, sif, states);
}

// The stencil takes the evaluator's sheltering model (RiskEvaluator::sheltering_model), so with
// the DLA's sheltering off it costs the raw density: no option of its own can disagree.
TEST(StencilCostModel, IgnoresShelteringWhenTheEvaluatorDoes) {
  const Fixture f;
  CorridorOptions co;
  co.sheltering = ShelteringModel::none;
  const DlaCorridorEvaluator dla(co);
  const RiskScene scene = test::lattice_scene(f.layers, f.vehicle);
  ASSERT_TRUE(f.layers.sheltering.has_value());
  const StencilCostModel model(f.lattice, dla, scene);
  const LatticeState s{1, 1, 3, 0};
  const std::size_t m = f.library.moves_from(3, 0).front();
  const double expected = dla.evaluate(f.lattice.trajectory(s, {m}), scene).fatalities_per_mission;
  EXPECT_NEAR(model.risk(s, m).value(), expected, 1e-9 * expected);
  EXPECT_EQ(model.effective_density(), f.layers.population_ppm2);
}

// The path POF applies 1 - S/10 from the sheltering layer, and its own 004 Table 4 exposure
// factor (0.3 for the ballistic event) only where a map has no layer. The stencil applies the
// layer itself, so the probe map must hold S = 0, not lack the layer: otherwise the stencil
// costs 0.3 (1 - S/10) rho where the evaluator scores (1 - S/10) rho. On a uniform map the
// stencil's sum equals the evaluator's risk up to rounding (1e-9, as above): both integrate the
// same kernel over a constant density, aggregated to the event's 25 m population cells.
TEST(StencilCostModel, EqualsThePofRiskOverAShelteringLayerWithoutCountingItTwice) {
  Fixture f;
  f.layers = test::flat_layers(60, 60, 10.0, 0.01, 300.0, -300.0);
  f.layers.sheltering = Grid<double>(f.layers.geometry(), 5.0);
  PathPofOptions o;
  o.keep_cells = true;
  o.keep_series = false;
  const PathPofEvaluator pof(o);
  ASSERT_EQ(o.sheltering, PofSheltering::layer);
  const RiskScene scene = test::lattice_scene(f.layers, f.vehicle);  // ballistic only
  const StencilCostModel model(f.lattice, pof, scene);
  std::size_t checked = 0;
  for (unsigned k = 0; k < 16; k += 5) {
    const LatticeState s{0, 0, k, 1};
    for (std::size_t m : f.library.moves_from(k, 1)) {
      const double expected =
          pof.evaluate(f.lattice.trajectory(s, {m}), scene).fatalities_per_mission;
      ASSERT_GT(expected, 0.0);
      EXPECT_NEAR(model.risk(s, m).value(), expected, 1e-9 * expected)
          << to_string(f.library.moves()[m].kind) << " from " << to_string(s);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10u);
}

// The POF flyaway is charged per second from a straight flown on the real map from the lattice
// origin. From an origin 5 m below the map's north edge a northbound straight leaves the map at
// once (the path POF refuses that); the straight flies towards the map's centre instead, so the
// model builds from any origin and charges the flyaway its (positive) risk.
TEST(StencilCostModel, ChargesThePofFlyawayFromAnOriginAtTheMapBorder) {
  const Vehicle vehicle = test::talon();
  const PrimitiveLibrary library{vehicle, test::small_library_options()};
  const Layers layers = test::flat_layers(60, 60, 10.0, 0.01, 300.0, -300.0);
  for (const Vec2& origin : {Vec2(295.0, 7.0), Vec2(-3.0, -297.0), Vec2(-295.0, 293.0)}) {
    const Lattice lattice{library, layers.geometry(), origin};
    RiskScene scene = test::lattice_scene(layers, vehicle);
    scene.failure_rates.flyaway_per_h = 0.004;
    PathPofOptions o;
    o.keep_cells = true;
    o.keep_series = false;
    const PathPofEvaluator pof(o);
    std::optional<StencilCostModel> model;
    ASSERT_NO_THROW(model.emplace(lattice, pof, scene)) << origin.transpose();
    EXPECT_GT(model->flyaway_risk(0, 10.0), 0.0) << origin.transpose();
  }
}

// The smallest risk / ground length over every allowed edge, in units of the model's bound.
double tightest_ratio(const Fixture& f, const EdgeCostModel& model,
                      const TrackConstraints& constraints) {
  double tightest = std::numeric_limits<double>::infinity();
  for (int n = f.lattice.north_min(); n <= f.lattice.north_max(); ++n) {
    for (int e = f.lattice.east_min(); e <= f.lattice.east_max(); ++e) {
      for (unsigned k = 0; k < 16; ++k) {
        for (unsigned l = 0; l < 2; ++l) {
          const LatticeState s{n, e, k, l};
          for (std::size_t m : f.library.moves_from(k, l)) {
            const auto risk = model.risk(s, m);
            if (!constraints.allowed(s, m) || !risk)
              continue;
            const double per_m = *risk / f.library.moves()[m].ground_length_m;
            tightest = std::min(tightest, per_m / model.min_risk_per_m());
          }
        }
      }
    }
  }
  return tightest;
}

TEST(StencilCostModel, MinimumRiskPerMetreBoundsEveryAllowedEdge) {
  Fixture f;
  test::randomise(f.layers, 0.001, 0.02, 12, 5.0);  // rho (1 - S/10) in [0.0005, 0.02)
  const DlaCorridorEvaluator dla;
  const RiskScene scene = test::lattice_scene(f.layers, f.vehicle);
  const TrackConstraints constraints(f.lattice, f.layers);
  const StencilCostModel simple(f.lattice, dla, scene);
  StencilCostOptions so;
  so.scan_min_risk = true;
  const StencilCostModel scanned(f.lattice, dla, scene, so);
  ASSERT_GT(simple.min_risk_per_m(), 0.0);
  EXPECT_GT(scanned.min_risk_per_m(), simple.min_risk_per_m());
  const double t_simple = tightest_ratio(f, simple, constraints);
  const double t_scanned = tightest_ratio(f, scanned, constraints);
  EXPECT_GE(t_simple, 1.0 - 1e-12);  // rounding of the sums
  EXPECT_GE(t_scanned, 1.0 - 1e-12);
  // Not looser than the spread of the effective density (0.02 / 0.0005 = 40): the move with the
  // least weight per metre, anywhere, costs at most 40 times the bound.
  EXPECT_LE(t_simple, 40.0);

  const MapCostModel map(f.lattice, f.layers.population_ppm2);
  const MapCostModel map_scanned(f.lattice, f.layers.population_ppm2, true);
  EXPECT_GE(tightest_ratio(f, map, constraints), 1.0 - 1e-12);
  EXPECT_GE(tightest_ratio(f, map_scanned, constraints), 1.0 - 1e-12);
  EXPECT_GE(map_scanned.min_risk_per_m(), map.min_risk_per_m());
}

TEST(StencilCostModel, ForbidsEdgesWhoseFootprintLeavesTheMap) {
  const Fixture f;
  const DlaCorridorEvaluator dla;
  const StencilCostModel model(f.lattice, dla, test::lattice_scene(f.layers, f.vehicle));
  const TrackConstraints constraints(f.lattice, f.layers);
  // Heading north at the last row but two: the 20 m track stays on the map, the fall of about
  // 50 m ahead does not.
  const LatticeState s{f.lattice.north_max() - 2, 0, 0, 0};
  const std::size_t straight = f.library.moves_from(0, 0).front();
  ASSERT_TRUE(constraints.allowed(s, straight));
  EXPECT_FALSE(model.risk(s, straight).has_value());
  EXPECT_TRUE(model.risk({0, 0, 0, 0}, straight).has_value());
}

TEST(StencilCostModel, RefusesFatality001AndAnotherMap) {
  const Fixture f;
  const DlaCorridorEvaluator dla;
  const RiskScene scene = test::lattice_scene(f.layers, f.vehicle);
  CorridorOptions energy;
  energy.sheltering = ShelteringModel::fatality_001;
  EXPECT_THROW(StencilCostModel(f.lattice, DlaCorridorEvaluator(energy), scene), InputError);
  const Layers other = test::flat_layers(60, 60, 10.0, 0.001, 310.0, -300.0);
  EXPECT_THROW(StencilCostModel(f.lattice, dla, test::lattice_scene(other, f.vehicle)), InputError);
  CorridorOptions co;
  co.keep_cells = false;
  EXPECT_THROW(StencilCostModel(f.lattice, DlaCorridorEvaluator(co), scene), InputError);
}

TEST(MapCostModel, UniformMapCostsValueTimesFlightTime) {
  const Fixture f;
  const Grid<double> map(f.layers.geometry(), 2e-6);
  const MapCostModel model(f.lattice, map);
  for (std::size_t m : f.library.moves_from(5, 1)) {
    const double expected = 2e-6 * f.library.moves()[m].duration_s / 3600.0;
    EXPECT_NEAR(model.risk({0, 0, 5, 1}, m).value(), expected, 1e-12 * expected);
  }
  // Lower bound: value x hours per metre = 2e-6 / (3600 x top speed).
  EXPECT_NEAR(model.min_risk_per_m(), 2e-6 / (3600.0 * 18.0), 1e-12 * model.min_risk_per_m());
}

TEST(MapCostModel, IntegratesTheMapAlongTheTrackAndRefusesMarkedCells) {
  const Fixture f;
  Grid<double> map = f.layers.population_ppm2;  // any non-uniform non-negative values
  const MapCostModel model(f.lattice, map);
  const LatticeState s{-2, 1, 2, 0};
  for (std::size_t m : f.library.moves_from(2, 0)) {
    const Trajectory t = f.lattice.trajectory(s, {m});
    // Brute force: 1 ms samples. Both quadratures err by at most one sample interval of
    // residence per cell boundary crossed (here < 60 crossings, 0.028 s coarse interval at
    // 18 m/s), times the largest value.
    double expected = 0.0;
    const double dt = 1e-3;
    for (const State& st : t.sample_by_time(dt))
      expected += map.value_at(st.position_ne()).value() * dt / 3600.0;
    expected -= map.value_at(t.end().position_ne()).value() * dt / 3600.0;
    const double bound = 60.0 * (10.0 / 20.0 / 18.0 + dt) * 0.02 / 3600.0;
    EXPECT_NEAR(model.risk(s, m).value(), expected, bound);
  }
  const std::size_t straight = f.library.moves_from(2, 0).front();
  ASSERT_EQ(f.library.moves()[straight].kind, MoveKind::straight);
  const Vec2 mid =
      0.5 * (f.lattice.position_ne(s) + f.lattice.position_ne(f.lattice.apply(s, straight)));
  map[f.layers.geometry().cell_of(mid).value()] = -1.0;
  const MapCostModel marked(f.lattice, map);
  EXPECT_FALSE(marked.risk(s, straight).has_value());
  map.values()[0] = std::nan("");
  EXPECT_THROW(MapCostModel(f.lattice, map), InputError);
}

TEST(TrackConstraints, TrackCellsCoverEverySampleOfEveryMove) {
  const Fixture f;
  const TrackConstraints constraints(f.lattice, f.layers);
  const LatticeState base{0, 0, 0, 0};
  const auto [r0, c0] = f.lattice.cell_of(base);
  for (std::size_t m = 0; m < f.library.moves().size(); ++m) {
    const LatticeMove& mv = f.library.moves()[m];
    const LatticeState s{0, 0, mv.start_heading, mv.start_layer};
    std::set<std::pair<int, int>> cells;
    for (const TrackCell& c : constraints.track_cells(m))
      cells.insert({c.d_row, c.d_col});
    for (const State& st : f.lattice.trajectory(s, {m}).sample_by_distance(0.1)) {
      const auto cell = f.layers.geometry().cell_of(st.position_ne()).value();
      const std::pair<int, int> rel{static_cast<int>(cell.row) - static_cast<int>(r0),
                                    static_cast<int>(cell.col) - static_cast<int>(c0)};
      ASSERT_TRUE(cells.count(rel)) << to_string(mv.kind) << " move " << m;
      for (const TrackCell& c : constraints.track_cells(m)) {
        if (c.d_row == rel.first && c.d_col == rel.second) {
          EXPECT_LE(c.min_altitude_m, st.altitude_m() + 1e-9);
          EXPECT_GE(c.max_altitude_m, st.altitude_m() - 1e-9);
        }
      }
    }
  }
}

TEST(TrackConstraints, KeepTheAltitudeLimitsAboveEachCellsTerrain) {
  Fixture f;
  const LatticeState s{0, 0, 4, 0};  // heading east at 40 m
  const std::size_t straight = f.library.moves_from(4, 0).front();
  const CellIndex cell =
      f.layers.geometry().cell_of(f.lattice.position_ne(s) + Vec2(0.0, 10.0)).value();
  Layers layers = f.layers;
  layers.terrain_height_m = Grid<double>(layers.geometry(), 0.0);
  const AglLimits limits{30.0, 120.0};
  EXPECT_TRUE(TrackConstraints(f.lattice, layers, 0.0, limits).allowed(s, straight));
  // One cell of the track 15 m high: the flight at 40 m is 25 m above it.
  (*layers.terrain_height_m)[cell] = 15.0;
  const TrackConstraints low(f.lattice, layers, 0.0, limits);
  EXPECT_FALSE(low.allowed(s, straight));
  EXPECT_NE(low.blocked_reason(s, straight)
                .value()
                .find("altitude 40 m is 25 m above terrain 15 m, below altitude_limits.min_agl_m"),
            std::string::npos)
      << *low.blocked_reason(s, straight);
  EXPECT_TRUE(TrackConstraints(f.lattice, layers).allowed(s, straight));  // without the limits
  (*layers.terrain_height_m)[cell] = 5.0;
  EXPECT_TRUE(TrackConstraints(f.lattice, layers, 0.0, limits).allowed(s, straight));
  // A ceiling of 30 m above ground: 40 m over the flat cells is too high, 40 m over 15 m is not.
  const AglLimits ceiling{0.0, 30.0};
  const TrackConstraints high(f.lattice, layers, 0.0, ceiling);
  EXPECT_FALSE(high.allowed(s, straight));
  EXPECT_NE(high.blocked_reason(s, straight).value().find("above altitude_limits.max_agl_m 30 m"),
            std::string::npos)
      << *high.blocked_reason(s, straight);
  EXPECT_NE(high.point_blocked(s), std::nullopt);
  layers.terrain_height_m = Grid<double>(layers.geometry(), 15.0);
  EXPECT_TRUE(TrackConstraints(f.lattice, layers, 0.0, ceiling).allowed(s, straight));
  EXPECT_THROW(TrackConstraints(f.lattice, layers, 0.0, AglLimits{50.0, 40.0}), InputError);
  EXPECT_THROW(TrackConstraints(f.lattice, layers, 0.0, AglLimits{-1.0, 40.0}), InputError);
}

TEST(TrackConstraints, BlocksNoFlyObstaclesTerrainClearanceAndTheBorder) {
  Fixture f;
  const LatticeState s{0, 0, 4, 0};  // heading east at 40 m
  const std::size_t straight = f.library.moves_from(4, 0).front();
  ASSERT_EQ(f.library.moves()[straight].kind, MoveKind::straight);
  const Vec2 mid = f.lattice.position_ne(s) + Vec2(0.0, 10.0);
  const CellIndex cell = f.layers.geometry().cell_of(mid).value();
  Layers layers = f.layers;
  EXPECT_TRUE(TrackConstraints(f.lattice, layers, 10.0).allowed(s, straight));

  layers.no_fly = Grid<double>(layers.geometry(), 0.0);
  (*layers.no_fly)[cell] = 1.0;
  const TrackConstraints no_fly(f.lattice, layers);
  EXPECT_FALSE(no_fly.allowed(s, straight));
  EXPECT_NE(no_fly.blocked_reason(s, straight).value().find("no-fly zone in cell"),
            std::string::npos);

  layers.no_fly.reset();
  layers.obstacle_height_m = Grid<double>(layers.geometry(), 0.0);
  layers.terrain_height_m = Grid<double>(layers.geometry(), 0.0);
  (*layers.obstacle_height_m)[cell] = 10.0;
  (*layers.terrain_height_m)[cell] = 20.0;
  EXPECT_TRUE(TrackConstraints(f.lattice, layers, 10.0).allowed(s, straight));  // 40 = 20+10+10
  const TrackConstraints high(f.lattice, layers, 10.5);
  EXPECT_FALSE(high.allowed(s, straight));
  EXPECT_NE(high.blocked_reason(s, straight)
                .value()
                .find("altitude 40 m is below terrain 20 m + obstacle 10 m + clearance 10.5 m"),
            std::string::npos)
      << *high.blocked_reason(s, straight);
  EXPECT_TRUE(high.point_blocked(s) == std::nullopt);

  const LatticeState edge{0, f.lattice.east_max(), 4, 0};
  const TrackConstraints plain(f.lattice, f.layers);
  EXPECT_FALSE(plain.allowed(edge, straight));
  EXPECT_NE(plain.blocked_reason(edge, straight).value().find("leaves the map"), std::string::npos);
  EXPECT_THROW(TrackConstraints(f.lattice, f.layers, -1.0), InputError);
}

}  // namespace
}  // namespace riskplan
