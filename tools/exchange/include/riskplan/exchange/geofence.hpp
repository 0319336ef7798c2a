#pragma once
// Outlines of the no-fly cells of a mask, for geofences (.plan) and GIS polygons.

#include <cstddef>
#include <string_view>
#include <vector>

#include "riskplan/core/grid.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan::exchange {

/// How no-fly cells become polygons.
enum class GeofenceMode {
  merged,    ///< one outline per connected region (cells sharing an edge)
  per_cell,  ///< one square per no-fly cell
};

/// "merged" / "per_cell".
std::string_view to_string(GeofenceMode mode);
/// Inverse of to_string. Throws InputError naming the value.
GeofenceMode parse_geofence_mode(std::string_view text);

/// Polygons of the no-fly cells, in the local frame.
struct NoFlyOutlines {
  /// Counter-clockwise seen from above (east right, north up), unclosed rings of (north_m,
  /// east_m) along cell edges, collinear points removed.
  std::vector<std::vector<Vec2>> polygons;
  /// Allowed pockets enclosed by a no-fly region: a geofence polygon cannot hold a hole, so the
  /// outline covers them (the fence errs towards excluding more). Always 0 for per_cell.
  std::size_t holes_covered = 0;
};

/// The outlines of the cells whose value is 1. Regions touching only at a corner are separate.
/// Throws InputError naming the cell for a value other than 0 or 1.
NoFlyOutlines no_fly_outlines(const Grid<double>& no_fly, GeofenceMode mode);

}  // namespace riskplan::exchange
