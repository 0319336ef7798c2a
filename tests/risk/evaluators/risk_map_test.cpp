#include "riskplan/risk/evaluators/risk_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/harm/fft_convolution.hpp"
#include "riskplan/risk/harm/impact_probability.hpp"
#include "riskplan_test/support.hpp"
#include "riskplan_test/vehicles.hpp"

namespace riskplan {
namespace {

// 001 Table 3.
const FailureRates kTable3{1.0 / 200.0, 1.0 / 200.0, 1.0 / 100.0, 1.0 / 250.0};

Wind breeze() {
  Wind w;
  w.from_rad = deg_to_rad(300.0);
  w.from_std_rad = deg_to_rad(10.0);
  w.speed_mps = 5.0;
  w.speed_std_mps = 1.0;
  return w;
}

/// Options that keep the test maps small: a flyaway that stays within a few hundred metres.
RiskMapOptions small_options(double cell_m) {
  RiskMapOptions o;
  o.cell_m = cell_m;
  o.flyaway_max_range_m = 300.0;
  o.flyaway_sigma_va_m = 40.0;
  o.nodes_per_dimension = 8;
  o.max_descent_evaluations = 1024;
  return o;
}

/// Layers with every kind of content, each a function of the position (north, east) [m].
Layers layers_from(const GridGeometry& g, const std::function<double(const Vec2&)>& density,
                   const std::function<double(const Vec2&)>& shelter,
                   const std::function<double(const Vec2&)>& obstacle,
                   const std::function<double(const Vec2&)>& no_fly) {
  Layers l;
  l.population_ppm2 = Grid<double>(g, 0.0);
  l.sheltering = l.obstacle_height_m = l.no_fly = Grid<double>(g, 0.0);
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const Vec2 p = g.cell_center({r, c});
      l.population_ppm2(r, c) = density(p);
      (*l.sheltering)(r, c) = shelter(p);
      (*l.obstacle_height_m)(r, c) = obstacle(p);
      (*l.no_fly)(r, c) = no_fly(p);
    }
  }
  return l;
}

/// A rich small scene: random density over a background, sheltering from 0 to 10, a tower and
/// a no-fly square.
Layers rich_layers(const GridGeometry& g) {
  Rng rng(77);
  Grid<double> noise(g, 0.0);
  for (double& v : noise.values())
    v = rng.uniform(0.0, 1.0);
  const auto cell = [&](const Vec2& p) { return *g.cell_of(p); };
  return layers_from(
      g, [&](const Vec2& p) { return 1e-4 + 4e-3 * noise[cell(p)]; },
      [&](const Vec2& p) { return std::floor(10.0 * noise[cell(p)]); },
      [&](const Vec2& p) { return std::hypot(p.x() - 300.0, p.y() - 200.0) < 30.0 ? 80.0 : 10.0; },
      [&](const Vec2& p) { return p.x() < 150.0 && p.y() > 550.0 ? 1.0 : 0.0; });
}

double max_of(const Grid<double>& g) {
  return *std::max_element(g.values().begin(), g.values().end());
}

TEST(RiskMapTest, FftMapEqualsDirectPerCellComputationIncludingBorders) {
  // 26 x 24 cells of 25 m: smaller than the Talon's glide kernel (about 1.4 km across), so every
  // cell's kernel reaches past some border and wrap-around would show everywhere.
  const GridGeometry g = test::make_geometry(26, 24, 25.0, 650.0, 0.0);
  const Layers layers = rich_layers(g);
  const RiskMapOptions o = small_options(25.0);
  const RiskMap fft = compute_risk_map(layers, test::talon(), breeze(), kTable3, o);
  const RiskMap direct = compute_risk_map_direct(layers, test::talon(), breeze(), kTable3, o);
  std::size_t relative_cells = 0, compared = 0;
  for (std::size_t e = 0; e < 4; ++e) {
    const Grid<double>& a = fft.events[e].risk_per_h;
    const Grid<double>& b = direct.events[e].risk_per_h;
    ASSERT_GT(max_of(b), 0.0) << to_string(kMapEvents[e]);
    // 1e-9 relative where the value is at least 1e-3 of the map's largest; below that the FFT's
    // absolute round-off (~1e-15 of the largest sums) dominates, and 1e-12 of the largest is
    // still a thousand times that round-off and far below any wrap-around term (those carry
    // whole kernel cells, >= 1e-6 of the largest here).
    const double big = max_of(b);
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double d = b.values()[i];
      const double tol = d >= 1e-3 * big ? 1e-9 * d : 1e-12 * big;
      relative_cells += d >= 1e-3 * big ? 1 : 0;
      ++compared;
      ASSERT_NEAR(a.values()[i], d, tol)
          << to_string(kMapEvents[e]) << " cell " << i / g.cols << ", " << i % g.cols;
      ASSERT_NEAR(fft.events[e].lost_mass.values()[i], direct.events[e].lost_mass.values()[i],
                  1e-9);  // probabilities of order 1, FFT round-off ~1e-15
    }
  }
  std::printf("compared %zu cells, %zu of them to 1e-9 relative\n", compared, relative_cells);
  EXPECT_GT(relative_cells, compared / 2);
  for (std::size_t i = 0; i < g.size(); ++i)
    EXPECT_EQ(fft.final_per_h.values()[i] < 0.0, direct.final_per_h.values()[i] < 0.0);
}

TEST(RiskMapTest, UniformScenesGiveTheAnalyticValueAwayFromTheBorders) {
  // 2.4 km square of 20 m cells, 2000 people / km^2, S = 5 everywhere.
  const GridGeometry g = test::make_geometry(120, 120, 20.0, 2400.0, 0.0);
  const double density = 2e-3, shelter = 5.0;
  const Layers layers = layers_from(
      g, [&](const Vec2&) { return density; }, [&](const Vec2&) { return shelter; },
      [](const Vec2&) { return 0.0; }, [](const Vec2&) { return 0.0; });
  const RiskMapOptions o = small_options(20.0);
  const Vehicle v = test::talon();
  const RiskMap map = compute_risk_map(layers, v, breeze(), kTable3, o);
  const ExposedArea001 area(v.descent.characteristic_radius_m, o.person);
  const Fatality001 fatality(o.fatality);
  for (std::size_t e = 0; e < 4; ++e) {
    const auto kernel = risk_map_kernel(kMapEvents[e], v, breeze(), o, g);
    ASSERT_TRUE(kernel.has_value());
    // Analytic value over a uniform scene: rate x D x E[A_exp] x P_fat(E[E], S) (001 eqs 7-9).
    double sum_pa = 0.0;
    const auto& p = kernel->probability().values();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p[i] > 0.0)
        sum_pa += p[i] * area.area_m2(kernel->mean_angle_rad().values()[i]);
    }
    const double expected = map.events[e].rate_per_h * density * sum_pa *
                            fatality.probability(kernel->expected_energy_j(), shelter);
    ASSERT_GT(expected, 0.0);
    // Interior: cells whose whole kernel lies on the map.
    const KernelOffsets k = kernel_offsets(kernel->geometry(), 20.0);
    const long r0 = std::max(0L, -k.first_row), c0 = std::max(0L, -k.first_col);
    const long r1 = static_cast<long>(g.rows) - 1 -
                    std::max(0L, k.first_row + static_cast<long>(kernel->geometry().rows) - 1);
    const long c1 = static_cast<long>(g.cols) - 1 -
                    std::max(0L, k.first_col + static_cast<long>(kernel->geometry().cols) - 1);
    ASSERT_LT(r0, r1) << to_string(kMapEvents[e]);
    ASSERT_LT(c0, c1) << to_string(kMapEvents[e]);
    for (long r = r0; r <= r1; ++r) {
      for (long c = c0; c <= c1; ++c) {
        // FFT round-off relative to these sums is ~1e-14.
        ASSERT_NEAR(map.events[e].risk_per_h(r, c), expected, 1e-9 * expected)
            << to_string(kMapEvents[e]) << " " << r << ", " << c;
        ASSERT_NEAR(map.events[e].lost_mass(r, c), kernel->lost_mass(), 1e-9);
      }
    }
    // At some corner a good part of the kernel falls off the map: less risk, more lost mass.
    double lost = 0.0, risk = 0.0;
    for (const auto& [r, c] :
         {std::pair<std::size_t, std::size_t>{0, 0}, {0, 119}, {119, 0}, {119, 119}}) {
      if (map.events[e].lost_mass(r, c) > lost)
        lost = map.events[e].lost_mass(r, c), risk = map.events[e].risk_per_h(r, c);
    }
    EXPECT_GT(lost, kernel->lost_mass() + 0.1) << to_string(kMapEvents[e]);
    EXPECT_LT(risk, 0.9 * expected) << to_string(kMapEvents[e]);
  }
}

TEST(RiskMapTest, MovingTheWholeSceneMovesTheMapWithIt) {
  // A compact town (a bump of radius 250 m) with a sheltered core and a no-fly square, flown by
  // the Phantom, whose kernels reach up to about 500 m in this wind: moved by (2, -3) cells
  // inside a 3 km map, so that every kernel touching the town lies wholly on the map in both.
  const GridGeometry g = test::make_geometry(150, 150, 20.0, 3000.0, 0.0);
  const auto scene = [&](const Vec2& centre) {
    const auto bump = [centre](const Vec2& p) {
      return std::max(0.0, 1.0 - (p - centre).squaredNorm() / (250.0 * 250.0));
    };
    return layers_from(
        g, [=](const Vec2& p) { return 5e-3 * bump(p); },
        [=](const Vec2& p) { return 2.5 + 5.0 * bump(p); },
        [=](const Vec2& p) { return 60.0 * bump(p); },
        [=](const Vec2& p) {
          const Vec2 d = p - centre - Vec2(100.0, 0.0);
          return std::abs(d.x()) < 30.0 && std::abs(d.y()) < 30.0 ? 1.0 : 0.0;
        });
  };
  RiskMapOptions o = small_options(20.0);
  o.flyaway_max_range_m = 150.0;
  o.flyaway_sigma_va_m = 20.0;
  const Vec2 c(1500.0, 1500.0);
  const RiskMap a = compute_risk_map(scene(c), test::phantom(), breeze(), kTable3, o);
  const RiskMap b =
      compute_risk_map(scene(c + Vec2(-40.0, -60.0)), test::phantom(), breeze(), kTable3, o);
  const double big = max_of(a.total_per_h);
  ASSERT_GT(big, 0.0);
  std::size_t blocked = 0;
  for (std::size_t r = 0; r + 2 < g.rows; ++r) {
    for (std::size_t c2 = 3; c2 < g.cols; ++c2) {
      // Same sums in another order: FFT round-off only (1e-12 of the largest value).
      ASSERT_NEAR(b.total_per_h(r + 2, c2 - 3), a.total_per_h(r, c2), 1e-12 * big);
      ASSERT_EQ(b.final_per_h(r + 2, c2 - 3) < 0.0, a.final_per_h(r, c2) < 0.0);
      blocked += a.final_per_h(r, c2) < 0.0 ? 1 : 0;
    }
  }
  EXPECT_GT(blocked, 20u);  // the no-fly square and the tall core are marked
}

TEST(RiskMapTest, DoublingAFailureRateDoublesThatEventOnly) {
  const GridGeometry g = test::make_geometry(30, 30, 20.0, 600.0, 0.0);
  const Layers layers = rich_layers(g);
  const RiskMapOptions o = small_options(20.0);
  const RiskMap a = compute_risk_map(layers, test::talon(), breeze(), kTable3, o);
  FailureRates doubled = kTable3;
  doubled.glide_per_h *= 2.0;
  const RiskMap b = compute_risk_map(layers, test::talon(), breeze(), doubled, o);
  for (std::size_t e = 0; e < 4; ++e) {
    const double factor = kMapEvents[e] == DescentEvent::glide ? 2.0 : 1.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      // The rate multiplies the finished cell value; only the last-bit rounding may differ.
      ASSERT_NEAR(b.events[e].risk_per_h.values()[i], factor * a.events[e].risk_per_h.values()[i],
                  1e-14 * max_of(a.events[e].risk_per_h));
    }
  }
  EXPECT_GT(b.summary.final.mean, a.summary.final.mean);
}

TEST(RiskMapTest, ImpactsOutsideTheMapAreLostMassNotNaN) {
  // 10 x 10 cells of 20 m: the Talon glides 600 m, so most of its glide kernel is off the map.
  const GridGeometry g = test::make_geometry(10, 10, 20.0, 200.0, 0.0);
  const Layers layers = rich_layers(g);
  const RiskMap map =
      compute_risk_map(layers, test::talon(), breeze(), kTable3, small_options(20.0));
  for (const EventMap& e : map.events) {
    for (std::size_t i = 0; i < g.size(); ++i) {
      ASSERT_TRUE(std::isfinite(e.risk_per_h.values()[i]));
      ASSERT_TRUE(std::isfinite(e.expected_energy_j.values()[i]));
      ASSERT_GE(e.lost_mass.values()[i], 0.0);
      ASSERT_LE(e.lost_mass.values()[i], 1.0);
    }
  }
  const std::size_t glide = 1;
  EXPECT_GT(map.summary.mean_lost_mass[glide], 0.8);
  EXPECT_LT(map.summary.mean_lost_mass[0], map.summary.mean_lost_mass[glide]);
  EXPECT_TRUE(std::isfinite(map.summary.final.mean));
}

TEST(RiskMapTest, ParachuteImpactBelowBetaHasZeroFatalityProbability) {
  // A Phantom with a 2 m^2 canopy drops at about 3.5 m/s: 9 J in calm air, below beta = 34 J,
  // so eq 8 gives exactly zero although people are hit. The Talon's 1 m^2 canopy (7 m/s, 90 J)
  // on the same map is not zero.
  const GridGeometry g = test::make_geometry(40, 40, 10.0, 400.0, 0.0);
  const Layers layers = rich_layers(g);
  Vehicle soft = test::phantom();
  soft.descent.parachute_area_m2 = 2.0;
  const RiskMapOptions o = small_options(10.0);
  const RiskMap slow = compute_risk_map(layers, soft, Wind{}, kTable3, o);
  const EventMap& p = slow.event(DescentEvent::parachute);
  EXPECT_GT(max_of(p.p_impact), 0.0);
  EXPECT_LT(max_of(p.expected_energy_j), o.fatality.beta_j);
  EXPECT_EQ(max_of(p.p_fatality), 0.0);
  EXPECT_EQ(max_of(p.risk_per_h), 0.0);
  EXPECT_EQ(slow.summary.events[2].max, 0.0);
  const RiskMap talon = compute_risk_map(layers, test::talon(), Wind{}, kTable3, o);
  EXPECT_GT(talon.summary.events[2].mean, 0.0);
}

TEST(RiskMapTest, CoarserMapCellsResampleLayersAndKeepBlockedCells) {
  const GridGeometry g = test::make_geometry(36, 32, 20.0, 720.0, 0.0);
  const Layers layers = rich_layers(g);
  const RiskMap map =
      compute_risk_map(layers, test::talon(), breeze(), kTable3, small_options(40.0));
  EXPECT_EQ(map.geometry.cell_m, 40.0);
  EXPECT_EQ(map.geometry.rows, 18u);
  EXPECT_EQ(map.geometry.cols, 16u);
  // People are conserved by the resampling (relative rounding ~1e-15).
  EXPECT_NEAR(integrate(map.layers.population_ppm2), integrate(layers.population_ppm2),
              1e-9 * integrate(layers.population_ppm2));
  // The tower (80 m > 50 m) and the no-fly square are blocked on the coarse grid too.
  EXPECT_GT(map.summary.no_fly_cells, 0u);
  EXPECT_GT(map.summary.obstacle_cells, 0u);
  EXPECT_EQ(map.summary.flyable_cells + map.summary.no_fly_cells + map.summary.obstacle_cells,
            map.summary.cells);
  EXPECT_LT(*map.final_per_h.value_at(Vec2(300.0, 200.0)), 0.0);
  EXPECT_LT(*map.final_per_h.value_at(Vec2(100.0, 600.0)), 0.0);
}

TEST(RiskMapTest, InvalidOptionsAreRefusedNamingTheField) {
  RiskMapOptions o;
  o.cell_m = -1.0;
  try {
    o.validate();
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cell_m"), std::string::npos);
  }
  o = RiskMapOptions{};
  o.flyaway_beta = 2.0;
  EXPECT_THROW(o.validate(), InputError);
  o = RiskMapOptions{};
  o.altitude_m = Distribution::fixed(-5.0);
  EXPECT_THROW(o.validate(), InputError);
  const GridGeometry g = test::make_geometry(5, 5, 20.0);
  FailureRates bad = kTable3;
  bad.flyaway_per_h = -1.0;
  EXPECT_THROW(compute_risk_map(rich_layers(g), test::talon(), Wind{}, bad, small_options(20.0)),
               InputError);
}

// ---------------------------------------------------------------------------------------------
// The city example (missions/examples/city_center.yaml).

const Mission& city() {
  static const Mission m = load_mission(test::source_dir() / "missions/examples/city_center.yaml");
  return m;
}

RiskMapOptions city_options(const Mission& m, double cell_m) {
  RiskMapOptions o;
  if (m.risk_map.altitude_m)
    o.altitude_m = *m.risk_map.altitude_m;
  o.airspeed_mps = m.risk_map.airspeed_mps;
  o.cell_m = cell_m;
  o.threshold_per_h = m.risk_map.threshold_per_h;
  return o;
}

TEST(RiskMapCityTest, TalonIsRiskierThanPhantomForEveryEventAndFinalIsTheSum) {
  const Mission& m = city();
  const RiskMapOptions o = city_options(m, 50.0);
  Vehicle phantom = test::phantom();
  const RiskMap talon = compute_risk_map(m.layers, m.vehicle, m.wind, m.failure_rates, o);
  const RiskMap quad = compute_risk_map(m.layers, phantom, m.wind, m.failure_rates, o);
  std::printf("%-10s %-8s %12s %12s %12s\n", "vehicle", "", "min", "max", "mean");
  for (const auto* map : {&talon, &quad}) {
    for (std::size_t e = 0; e < 4; ++e) {
      std::printf("%-10s %-10s %12.4g %12.4g %12.4g\n", map == &talon ? "Talon" : "Phantom",
                  std::string(to_string(kMapEvents[e])).c_str(), map->summary.events[e].min,
                  map->summary.events[e].max, map->summary.events[e].mean);
    }
    std::printf("%-10s %-10s %12.4g %12.4g %12.4g  below 1e-6: %.3f\n",
                map == &talon ? "Talon" : "Phantom", "final", map->summary.final.min,
                map->summary.final.max, map->summary.final.mean,
                map->summary.share_below_threshold);
  }
  for (std::size_t e = 0; e < 4; ++e) {
    EXPECT_GT(talon.summary.events[e].mean, quad.summary.events[e].mean)
        << to_string(kMapEvents[e]);
  }
  EXPECT_GT(talon.summary.no_fly_cells, 0u);
  for (const RiskMap* map : {&talon, &quad}) {
    for (std::size_t i = 0; i < map->geometry.size(); ++i) {
      const bool no_fly = map->layers.no_fly && map->layers.no_fly->values()[i] > 0.5;
      if (no_fly) {
        EXPECT_EQ(map->final_per_h.values()[i], -1.0);
        continue;
      }
      if (map->final_per_h.values()[i] < 0.0)
        continue;  // an obstacle at the flight altitude
      double sum = 0.0;
      for (const EventMap& e : map->events)
        sum += e.risk_per_h.values()[i];
      ASSERT_EQ(map->final_per_h.values()[i], sum);
    }
  }
}

TEST(RiskMapCityTest, HalvingTheCellSizeChangesTheMeanByLessThanTenPercent) {
  const Mission& m = city();
  // 40 m and 20 m: at 50 m the ballistic kernel (about 120 m across) spans only two or three
  // cells and its event mean moves by 11% on halving, although the final mean moves by 3%.
  const RiskMap coarse =
      compute_risk_map(m.layers, m.vehicle, m.wind, m.failure_rates, city_options(m, 40.0));
  const RiskMap fine =
      compute_risk_map(m.layers, m.vehicle, m.wind, m.failure_rates, city_options(m, 20.0));
  std::printf("final mean: %.5g at 40 m, %.5g at 20 m\n", coarse.summary.final.mean,
              fine.summary.final.mean);
  ASSERT_GT(coarse.summary.final.mean, 0.0);
  // Dividing by the cell area would make it 4x (the peers' error); 10% is the bound.
  EXPECT_LT(std::abs(fine.summary.final.mean / coarse.summary.final.mean - 1.0), 0.1);
  for (std::size_t e = 0; e < 4; ++e) {
    const double a = coarse.summary.events[e].mean, b = fine.summary.events[e].mean;
    EXPECT_LT(std::abs(b / a - 1.0), 0.1) << to_string(kMapEvents[e]);
  }
}

// ---------------------------------------------------------------------------------------------
// Tiled maps.

/// A layer source that slices whole layers, counting the cells it hands out.
RiskMapLayerSource slicing_source(const Layers& whole, std::size_t& cells_read) {
  RiskMapLayerSource s;
  s.geometry = whole.geometry();
  s.read = [&whole, &cells_read](const MapWindow& w) {
    const Layers l = slice(whole, w);
    cells_read += w.rows * w.cols;
    return l;
  };
  return s;
}

TEST(RiskMapTiledTest, TiledMapEqualsTheUntiledMapForTileSizesThatDoNotDivideTheMap) {
  // 61 x 47 cells of 10 m with a 600 m flyaway box and a glide kernel of ~1 km: every tile's
  // halo matters, and the tile sizes (7, 16, 25, 47 and the whole map) leave partial tiles.
  const GridGeometry g = test::make_geometry(61, 47, 10.0, 650.0, 0.0);
  const Layers layers = rich_layers(g);
  RiskMapOptions o = small_options(10.0);
  o.flyaway_max_range_m = 150.0;
  o.flyaway_sigma_va_m = 20.0;
  const RiskMap whole = compute_risk_map(layers, test::talon(), breeze(), kTable3, o);
  for (std::size_t tile : {7u, 16u, 25u, 47u, 0u}) {
    std::size_t cells_read = 0, tiles_seen = 0, cells_seen = 0;
    double worst = 0.0;
    const TiledRiskMap tiled = compute_risk_map_tiled(
        slicing_source(layers, cells_read), test::talon(), breeze(), kTable3, o, tile,
        [&](const RiskMapTile& t) {
          ++tiles_seen;
          for (std::size_t r = 0; r < t.window.rows; ++r) {
            for (std::size_t c = 0; c < t.window.cols; ++c) {
              ++cells_seen;
              const std::size_t i = (t.window.row + r) * g.cols + t.window.col + c;
              for (std::size_t e = 0; e < 4; ++e) {
                const double a = t.risk_per_h[e](r, c);
                const double b = whole.events[e].risk_per_h.values()[i];
                const double big = max_of(whole.events[e].risk_per_h);
                // 1e-9 relative; below 1e-3 of the event's largest value the FFTs' absolute
                // round-off (~1e-15 of the largest sums, differing between transform sizes)
                // dominates, and 1e-12 of the largest is a thousand times that round-off.
                const double tol = b >= 1e-3 * big ? 1e-9 * b : 1e-12 * big;
                ASSERT_NEAR(a, b, tol) << "tile " << tile << " event " << e << " cell " << i;
                if (b >= 1e-3 * big)
                  worst = std::max(worst, std::abs(a - b) / b);
              }
              ASSERT_EQ(t.final_per_h(r, c) < 0.0, whole.final_per_h.values()[i] < 0.0);
              ASSERT_NEAR(t.total_per_h(r, c), whole.total_per_h.values()[i],
                          1e-9 * max_of(whole.total_per_h));
            }
          }
        });
    std::printf("tile %zu: %zu tiles, worst relative difference %.1e, %zu cells read\n",
                tiled.tile_cells, tiled.tiles, worst, cells_read);
    EXPECT_EQ(tiles_seen, tiled.tiles);
    EXPECT_EQ(cells_seen, g.size());
    const std::size_t side = tile == 0 ? 61 : tile;
    EXPECT_EQ(tiled.tiles, ((61 + side - 1) / side) * ((47 + side - 1) / side));
    // The summary is the untiled one (means summed in another order: 1e-12 relative).
    EXPECT_EQ(tiled.summary.flyable_cells, whole.summary.flyable_cells);
    EXPECT_EQ(tiled.summary.no_fly_cells, whole.summary.no_fly_cells);
    EXPECT_EQ(tiled.summary.obstacle_cells, whole.summary.obstacle_cells);
    EXPECT_NEAR(tiled.summary.final.mean, whole.summary.final.mean,
                1e-12 * whole.summary.final.mean);
    EXPECT_NEAR(tiled.summary.final.max, whole.summary.final.max, 1e-9 * whole.summary.final.max);
    EXPECT_DOUBLE_EQ(tiled.summary.share_below_threshold, whole.summary.share_below_threshold);
  }
}

TEST(RiskMapTiledTest, TileSideFollowsTheMemoryBudgetAndTooSmallABudgetIsRefused) {
  const GridGeometry g = test::make_geometry(40, 30, 10.0, 400.0, 0.0);
  const Layers layers = rich_layers(g);
  RiskMapOptions o = small_options(10.0);
  std::size_t cells_read = 0;
  // The whole map fits the default budget: one tile.
  const TiledRiskMap one = compute_risk_map_tiled(slicing_source(layers, cells_read), test::talon(),
                                                  breeze(), kTable3, o, 0, {});
  EXPECT_EQ(one.tiles, 1u);
  EXPECT_LE(one.estimated_bytes, static_cast<double>(o.memory.bytes));
  // A budget below the smallest tile is refused naming the option.
  o.memory.bytes = 1000;
  try {
    compute_risk_map_tiled(slicing_source(layers, cells_read), test::talon(), breeze(), kTable3, o,
                           0, {});
    ADD_FAILURE() << "no ResourceError";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("--tile-cells"), std::string::npos) << e.what();
  }
  // Another map cell than the layers' is refused.
  o = small_options(20.0);
  EXPECT_THROW(compute_risk_map_tiled(slicing_source(layers, cells_read), test::talon(), breeze(),
                                      kTable3, o, 8, {}),
               InputError);
}

}  // namespace
}  // namespace riskplan
