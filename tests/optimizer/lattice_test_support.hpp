#pragma once
// Scenes and lattices shared by the lattice-search tests (primitive library, lattice, edge
// costs, planner).

#include <cstdint>
#include <memory>
#include <vector>

#include "riskplan/core/layers.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/optimizer/edge_cost.hpp"
#include "riskplan/optimizer/lattice.hpp"
#include "riskplan/optimizer/primitive_library.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan_test/support.hpp"
#include "riskplan_test/vehicles.hpp"

namespace riskplan::test {

/// Flight limits that leave the lattice geometry as in issue 6 (one arc per turn at the
/// feasible turn rate, one-step straights): the tests of the geometry, costs and search use
/// them; the flyability tests (flyable_lattice_test.cpp) use the defaults of issue 11.
inline FlightLimits geometry_limits() {
  FlightLimits l;
  l.min_airspeed_mps = 1.0;
  l.max_airspeed_mps = 100.0;
  l.power_reserve_fraction = 0.0;
  l.max_bank_deg = 89.0;
  l.max_roll_rate_deg_s = 1e6;
  l.max_accel_mps2 = 1e6;
  l.min_primitive_s = 1e-3;
  return l;
}

/// Library options for the small test lattices: 16 headings, layers at 40 and 60 m, 20 m
/// spacing, one airspeed (the vehicle's cruise speed), geometry_limits().
inline PrimitiveLibraryOptions small_library_options() {
  PrimitiveLibraryOptions o;
  o.airspeed_count = 1;
  o.limits = geometry_limits();
  o.altitude_layers_m = {40.0, 60.0};
  o.lattice_spacing_m = 20.0;
  return o;
}

/// Layers of rows x cols cells of cell_m, north edge at `north_m`, west edge at `west_m`, with
/// uniform density [people/m^2].
inline Layers flat_layers(std::size_t rows, std::size_t cols, double cell_m, double density,
                          double north_m, double west_m) {
  Layers layers;
  layers.population_ppm2 =
      Grid<double>(make_geometry(rows, cols, cell_m, north_m, west_m), density);
  return layers;
}

/// Adds a seeded random density in [lo, hi) and sheltering in [0, max_sheltering) to every cell.
inline void randomise(Layers& layers, double lo, double hi, std::uint64_t seed,
                      double max_sheltering = 10.0) {
  Rng rng(seed);
  for (double& v : layers.population_ppm2.values())
    v = rng.uniform(lo, hi);
  Grid<double> s(layers.geometry(), 0.0);
  for (double& v : s.values())
    v = rng.uniform(0.0, max_sheltering);
  layers.sheltering = s;
}

/// A scene with the ballistic failure rate 0.01 per hour (the corridor evaluators' p_F).
inline RiskScene lattice_scene(const Layers& layers, const Vehicle& vehicle) {
  RiskScene scene{layers, vehicle, {}, {}, 0.0, 7};
  scene.failure_rates.ballistic_per_h = 0.01;
  return scene;
}

/// Sets the density of every cell whose centre lies within `radius_m` of `centre_ne`.
inline void add_blob(Layers& layers, const Vec2& centre_ne, double radius_m, double density) {
  const GridGeometry& g = layers.geometry();
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      if ((g.cell_center({r, c}) - centre_ne).norm() <= radius_m)
        layers.population_ppm2(r, c) = density;
    }
  }
}

/// Marks no-fly every cell whose centre lies strictly inside north (north_lo, north_hi) and east
/// (east_lo, east_hi) [m], creating the layer if needed.
inline void add_no_fly_box(Layers& layers, double north_lo, double north_hi, double east_lo,
                           double east_hi) {
  const GridGeometry& g = layers.geometry();
  if (!layers.no_fly)
    layers.no_fly = Grid<double>(g, 0.0);
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const Vec2 p = g.cell_center({r, c});
      if (p.x() > north_lo && p.x() < north_hi && p.y() > east_lo && p.y() < east_hi)
        (*layers.no_fly)(r, c) = 1.0;
    }
  }
}

/// Sets the obstacle height of every cell whose centre lies within `radius_m` of `centre_ne`,
/// creating the layer if needed.
inline void add_tower(Layers& layers, const Vec2& centre_ne, double radius_m, double height_m) {
  const GridGeometry& g = layers.geometry();
  if (!layers.obstacle_height_m)
    layers.obstacle_height_m = Grid<double>(g, 0.0);
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      if ((g.cell_center({r, c}) - centre_ne).norm() < radius_m)
        (*layers.obstacle_height_m)(r, c) = height_m;
    }
  }
}

}  // namespace riskplan::test
