#pragma once
// Vector layers (no-fly zones, obstacles) from GeoJSON, KML, Shapefile or GeoPackage, read with
// GDAL/OGR and rasterised onto a grid. Coordinates are read in the CRS the file declares
// (shapefile .prj, GeoPackage, GeoJSON's legacy `crs` member; KML and GeoJSON without one are
// WGS84 as RFC 7946 and KML require), transformed to WGS84 with OGR and placed in the local frame
// with GeoFrame. A CRS GDAL cannot read, or none where the format has no default, is refused.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/raster_io.hpp"

namespace riskplan {

/// A polygon in the local horizontal frame; ring points are (north_m, east_m), the first ring is
/// the outer boundary and later rings are holes. `value` carries an attribute such as the
/// obstacle height [m].
struct LocalPolygon {
  std::vector<std::vector<Vec2>> rings;
  double value = 0.0;
  std::string name;  ///< the feature's `name` attribute when it has one, else "" (for messages)
  /// Where it came from, for messages: "layer 'zones', feature 3" (empty when built in code).
  std::string feature;
};

/// Reads every polygon and multipolygon of every layer of a vector file; a multipolygon gives
/// one LocalPolygon per part. Points are placed at the frame's reference altitude before the
/// conversion to (north, east). When `value_field` is given, each feature's value is read from
/// that attribute (numeric, or text holding a number).
///
/// With `map`, each polygon is first clipped, in WGS84 longitude/latitude, to a window around
/// the map (its extent plus 10 %) and its edges split every map cell, so that a polygon much
/// larger than the map (up to the whole world) covers it as it does on the ground instead of
/// degenerating in the projection; a feature the window does not meet gives one LocalPolygon
/// without rings (so callers can say it covers no cell).
///
/// Throws FileError naming the file, layer and feature (counted from 0 in each layer) for
/// unreadable files, a CRS GDAL cannot read or a missing one (shapefile without .prj),
/// non-polygon geometry, rings of fewer than 3 points, coordinates out of range after the
/// transformation to WGS84 (latitude outside [-90, 90], longitude outside [-180, 360]: e.g. local
/// metres in a file read as degrees), or a missing or non-numeric attribute.
std::vector<LocalPolygon> read_polygons(const std::filesystem::path& path, const GeoFrame& frame,
                                        const std::optional<std::string>& value_field = {},
                                        const std::optional<GridGeometry>& map = std::nullopt);

/// How many cells of the grid the polygon touches (polygon_touches_cell), for warnings.
std::size_t touched_cell_count(const LocalPolygon& polygon, const GridGeometry& geometry);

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

/// The cells of `window` of rasterize_mask(polygons, geometry), on the window's geometry, without
/// rasterising the rest of the map: every cell is decided on the whole map's lattice, so the
/// values equal the same cells of the whole rasterisation exactly (tiled risk maps rely on it).
/// Throws InputError for an empty window or one reaching outside the grid, and as rasterize_mask.
Grid<double> rasterize_mask(const std::vector<LocalPolygon>& polygons, const GridGeometry& geometry,
                            const RasterWindow& window);

/// The cells of `window` of rasterize_max_value(polygons, geometry); as the windowed
/// rasterize_mask.
Grid<double> rasterize_max_value(const std::vector<LocalPolygon>& polygons,
                                 const GridGeometry& geometry, const RasterWindow& window);

}  // namespace riskplan
