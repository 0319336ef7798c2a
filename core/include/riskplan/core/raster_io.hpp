#pragma once
// Reading and writing rasters. The file type follows the extension:
//   .tif / .tiff  GeoTIFF through GDAL (band 1, north-up, square cells, no rotation)
//   .asc          ESRI ASCII grid (ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter,
//                 cellsize, optional NODATA_value)
//   .csv          one row per cell centre: header "east_m,north_m,value", any row order, a full
//                 regular grid
// Raster coordinates are metres in the mission's local horizontal frame: x (easting) = east_m and
// y (northing) = north_m of the local NED frame. Rasters in other CRSs must be reprojected first.

#include <filesystem>
#include <optional>

#include "riskplan/core/grid.hpp"

namespace riskplan {

/// What to do with NODATA cells when reading.
struct RasterReadOptions {
  /// Replace NODATA cells by this value; when empty, a NODATA cell is an error naming the cell.
  std::optional<double> nodata_fill;
};

/// Reads a raster. Throws FileError naming the path (and line, for text formats) when the file is
/// missing, unreadable, malformed, rotated, has non-square cells, or holds NaN without a fill.
Grid<double> read_raster(const std::filesystem::path& path, const RasterReadOptions& options = {});

/// Writes a raster in the format given by the extension. Throws FileError on failure or an
/// unknown extension.
void write_raster(const std::filesystem::path& path, const Grid<double>& grid);

}  // namespace riskplan
