#pragma once
// Scenes shared by the corridor evaluator tests (DLA, SIF, SIF table).

#include <cstdint>
#include <vector>

#include "riskplan/core/layers.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/primitives/trajectory.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {

/// A small fixed wing like the Talon of the coastal example (span 1.718 m, 3.75 kg).
inline Vehicle corridor_test_vehicle() {
  Vehicle v;
  v.name = "corridor test wing";
  v.type = VehicleType::fixed_wing;
  v.mass_kg = 3.75;
  v.max_power_w = 300.0;
  v.cruise_speed_mps = 20.0;
  v.fixed_wing = {0.43, 1.718, 0.035, 0.0618, 1.2, 3.0};
  v.descent.frontal_area_m2 = 0.1;
  v.descent.ballistic_drag_coef = Distribution::normal(0.9, 0.2);
  v.descent.characteristic_radius_m = 0.859;
  return v;
}

/// Layers of rows x cols cells of cell_m with uniform density [people/m^2].
inline Layers uniform_layers(std::size_t rows, std::size_t cols, double cell_m, double density,
                             double north_m = 0.0, double west_m = 0.0) {
  Layers layers;
  layers.population_ppm2 =
      Grid<double>(make_geometry(rows, cols, cell_m, north_m, west_m), density);
  return layers;
}

/// Layers with a seeded random density in [0, 2 mean) per cell.
inline Layers random_layers(std::size_t rows, std::size_t cols, double cell_m, double mean,
                            std::uint64_t seed, double north_m = 0.0, double west_m = 0.0) {
  Layers layers = uniform_layers(rows, cols, cell_m, 0.0, north_m, west_m);
  Rng rng(seed);
  for (double& v : layers.population_ppm2.values())
    v = rng.uniform(0.0, 2.0 * mean);
  return layers;
}

/// A scene with only the ballistic failure rate set.
inline RiskScene corridor_scene(const Layers& layers, const Vehicle& vehicle,
                                double ballistic_per_h = 0.01, std::uint64_t seed = 7) {
  RiskScene scene{layers, vehicle, {}, {}, 0.0, seed};
  scene.failure_rates.ballistic_per_h = ballistic_per_h;
  return scene;
}

/// A level trajectory at 50 m with straight legs and turns both ways at 20 m/s.
inline Trajectory level_test_trajectory(const Vec2& start_ne, double heading_rad) {
  return Trajectory({Vec3(start_ne.x(), start_ne.y(), -50.0), heading_rad},
                    {{20.0, 0.0, 0.0, 6.0},
                     {20.0, 0.0, 0.15, 8.0},
                     {20.0, 0.0, 0.0, 4.0},
                     {20.0, 0.0, -0.2, 6.0},
                     {20.0, 0.0, 0.0, 5.0}});
}

/// A trajectory that also climbs and descends, in straight flight and in turns.
inline Trajectory climbing_test_trajectory(const Vec2& start_ne, double heading_rad) {
  return Trajectory({Vec3(start_ne.x(), start_ne.y(), -40.0), heading_rad},
                    {{20.0, 2.0, 0.0, 8.0},
                     {20.0, 1.5, 0.12, 10.0},
                     {20.0, -2.5, 0.0, 6.0},
                     {20.0, -1.0, -0.18, 8.0}});
}

/// The population layer turned by 90 degrees clockwise about the origin: (n, e) -> (-e, n).
inline Layers rotated(const Layers& in) {
  const GridGeometry& g = in.geometry();
  GridGeometry r;
  r.cell_m = g.cell_m;
  r.rows = g.cols;
  r.cols = g.rows;
  r.north_m = -g.west_m;
  r.west_m = g.north_m - g.cell_m * static_cast<double>(g.rows);
  Layers out;
  out.population_ppm2 = Grid<double>(r, 0.0);
  for (std::size_t row = 0; row < g.rows; ++row)
    for (std::size_t col = 0; col < g.cols; ++col)
      out.population_ppm2(col, g.rows - 1 - row) = in.population_ppm2(row, col);
  return out;
}

/// The trajectory turned like rotated(Layers).
inline Trajectory rotated(const Trajectory& t) {
  const Vec3 p = t.start().position_ned_m;
  return Trajectory({Vec3(-p.y(), p.x(), p.z()), t.start().heading_rad + 0.5 * kPi},
                    t.primitives());
}

/// The population layer moved by `shift` (north, east).
inline Layers translated(const Layers& in, const Vec2& shift) {
  GridGeometry g = in.geometry();
  g.north_m += shift.x();
  g.west_m += shift.y();
  Layers out;
  out.population_ppm2 = Grid<double>(g, in.population_ppm2.values());
  return out;
}

/// The trajectory moved by `shift`.
inline Trajectory translated(const Trajectory& t, const Vec2& shift) {
  Vec3 p = t.start().position_ned_m;
  p.head<2>() += shift;
  return Trajectory({p, t.start().heading_rad}, t.primitives());
}

}  // namespace riskplan::test
