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
  std::string name;  ///< the feature's `name` attribute when it has one, else "" (for messages)
};

/// Reads every polygon and multipolygon of every layer of a vector file; a multipolygon gives
/// one LocalPolygon per part. Points are placed at the frame's reference altitude before the
/// conversion to (north, east). When `value_field` is given, each feature's value is read from
/// that attribute (numeric, or text holding a number). Throws FileError naming the file, layer
/// and feature (counted from 0 in each layer) for unreadable files, non-polygon geometry, rings
/// of fewer than 3 points, coordinates that are not longitude/latitude after the CRS
/// transformation, or a missing or non-numeric attribute.
std::vector<LocalPolygon> read_polygons(const std::filesystem::path& path, const GeoFrame& frame,
                                        const std::optional<std::string>& value_field = {});

/// True when the closed polygon (outer ring minus the inside of its holes) and the closed cell
/// share any point: contact of zero area (an edge lying on a cell edge, a vertex on a cell
/// corner) counts, which errs towards marking a cell. A cell wholly inside a hole is not
/// touched. Throws InputError for a cell outside the grid or non-finite vertices.
bool polygon_touches_cell(const LocalPolygon& polygon, const GridGeometry& geometry,
                          CellIndex cell);

/// Mask with 1 where polygon_touches_cell holds for any polygon, else 0 (no-fly rasterisation).
/// Visits only the cells of each polygon's bounding box. Throws InputError naming the polygon
/// for non-finite vertices or value.
Grid<double> rasterize_mask(const std::vector<LocalPolygon>& polygons,
                            const GridGeometry& geometry);

/// Per cell, the largest `value` of the polygons touching it, else 0 (obstacle heights [m]).
/// Same touching rule and errors as rasterize_mask.
Grid<double> rasterize_max_value(const std::vector<LocalPolygon>& polygons,
                                 const GridGeometry& geometry);

}  // namespace riskplan
