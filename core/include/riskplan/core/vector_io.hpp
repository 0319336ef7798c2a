#pragma once
// Vector layers (no-fly zones, obstacles) from GeoJSON, KML or Shapefile, read with GDAL/OGR and
// rasterised onto a grid. Coordinates are taken from the file's CRS (WGS84 when it declares none,
// as GeoJSON and KML require) and converted to the local frame with GeoFrame.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/grid.hpp"

namespace riskplan {

/// A polygon in the local horizontal frame; ring points are (north_m, east_m), the first ring is
/// the outer boundary and later rings are holes. `value` carries an attribute such as the
/// obstacle height [m].
struct LocalPolygon {
  std::vector<std::vector<Vec2>> rings;
  double value = 0.0;
};

/// Reads every polygon and multipolygon of every layer of a vector file. When `value_field` is
/// given, each feature's value is read from that numeric attribute (error when missing).
/// Throws FileError naming the file (and feature) for unreadable files, non-polygon geometry or
/// a missing attribute.
std::vector<LocalPolygon> read_polygons(const std::filesystem::path& path, const GeoFrame& frame,
                                        const std::optional<std::string>& value_field = {});

/// True when any part of the polygon (outer ring minus holes) overlaps the axis-aligned cell.
bool polygon_touches_cell(const LocalPolygon& polygon, const GridGeometry& geometry,
                          CellIndex cell);

/// Mask with 1 where any part of a cell is inside any polygon, else 0 (no-fly rasterisation).
Grid<double> rasterize_mask(const std::vector<LocalPolygon>& polygons,
                            const GridGeometry& geometry);

/// Per cell, the largest `value` of the polygons touching it, else 0 (obstacle heights [m]).
Grid<double> rasterize_max_value(const std::vector<LocalPolygon>& polygons,
                                 const GridGeometry& geometry);

}  // namespace riskplan
