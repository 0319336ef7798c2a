#pragma once
// Reading and writing rasters. The file type follows the extension:
//   .tif / .tiff  GeoTIFF through GDAL (band 1, north-up, square cells, no rotation)
//   .asc          ESRI ASCII grid (ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter,
//                 cellsize, optional NODATA_value)
//   .csv          one row per cell centre: header "east_m,north_m,value", any row order, a full
//                 regular grid
// Raster coordinates are metres in the mission's local horizontal frame: x (easting) = east_m and
// y (northing) = north_m of the local NED frame. Rasters in other CRSs must be reprojected first.
//
// Round trips: GeoTIFF (Float64, geotransform (west, cell, 0, north, 0, -cell)) is bitwise.
// The text formats are written with the shortest digits that read back to the same double, so
// values are bitwise too; .asc stores the south edge, so north = south + rows * cell comes back
// exactly when that sum can hold it (e.g. whole-metre corners) and otherwise within one ulp of
// the span; CSV re-derives cell and corner from the centres (exact for binary-exact centres).

#include <filesystem>
#include <optional>

#include "riskplan/core/grid.hpp"

namespace riskplan {

/// What to do with NODATA cells when reading.
struct RasterReadOptions {
  /// Replace NODATA cells by this value; when empty, a NODATA cell is an error naming the cell.
  std::optional<double> nodata_fill;
};

/// Reads a raster (GeoTIFF: band 1). NaN cells, cells equal to the file's NODATA value and, in
/// CSV, empty value fields are NODATA. Throws FileError naming the path (and line, for text
/// formats) when the file is missing, unreadable, malformed, rotated, south-up, has non-square
/// cells, holds an infinite value, or NODATA without a fill; InputError for a non-finite fill.
Grid<double> read_raster(const std::filesystem::path& path, const RasterReadOptions& options = {});

/// Writes a raster in the format given by the extension (no CRS, no NODATA marker). Throws
/// FileError naming the path on failure, an unknown extension, an empty grid or a non-finite
/// value (naming its cell).
void write_raster(const std::filesystem::path& path, const Grid<double>& grid);

}  // namespace riskplan
