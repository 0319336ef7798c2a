#pragma once
// The map layers a risk evaluation needs, all on one grid geometry.

#include <optional>

#include "riskplan/core/grid.hpp"

namespace riskplan {

/// Population is required; the others are optional. All present layers share one geometry.
struct Layers {
  Grid<double> population_ppm2;                   ///< population density [people/m^2], >= 0
  std::optional<Grid<double>> sheltering;         ///< sheltering factor S in [0, 10] (001 eq 8)
  std::optional<Grid<double>> obstacle_height_m;  ///< obstacle height above terrain [m], >= 0
  std::optional<Grid<double>> terrain_height_m;   ///< terrain height above the reference [m]
  std::optional<Grid<double>> no_fly;             ///< 1 = no-fly cell, 0 = allowed

  const GridGeometry& geometry() const { return population_ppm2.geometry(); }

  /// Throws InputError naming the layer for mismatched geometry, NaN, negative density or
  /// height, sheltering outside [0, 10] or a no-fly value other than 0/1.
  void validate() const;

  /// Terrain height at a point [m]: the value of the cell containing it (no interpolation), 0
  /// without a terrain layer; std::nullopt outside the map (GridGeometry::cell_of edge rule).
  std::optional<double> terrain_at(const Vec2& point_ne) const;
  /// True when the point is inside the map and in a no-fly cell (value 1).
  bool is_no_fly(const Vec2& point_ne) const;
};

/// The layers on a window of their grid: every present layer sliced (grid.hpp's slice); an empty
/// population layer (not read yet, as in a mission loaded by window) stays empty. Throws
/// InputError as window_geometry.
Layers slice(const Layers& layers, const GridWindow& window);

/// Converts a raster of people per cell (as WorldPop/GHSL publish it) to density [people/m^2].
/// Throws InputError naming the cell for a negative or non-finite count.
Grid<double> people_per_cell_to_density(const Grid<double>& people_per_cell);

}  // namespace riskplan
