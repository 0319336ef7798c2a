#pragma once
// Reading and writing rasters. The file type follows the extension:
//   .tif / .tiff  GeoTIFF through GDAL (band 1, north-up, square cells, no rotation)
//   .asc          ESRI ASCII grid (ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter,
//                 cellsize, optional NODATA_value)
//   .csv          one row per cell centre: header "east_m,north_m,value", any row order, a full
//                 regular grid
// read_raster/write_raster take coordinates as metres in the mission's local horizontal frame: x
// (easting) = east_m and y (northing) = north_m of the local NED frame. read_raster_onto reads a
// raster in the CRS it declares and reprojects it onto a mission grid with GDAL's warper;
// write_map_geotiff writes a georeferenced Cloud Optimized GeoTIFF for GIS users.
//
// Round trips: GeoTIFF (Float64, geotransform (west, cell, 0, north, 0, -cell)) is bitwise.
// The text formats are written with the shortest digits that read back to the same double, so
// values are bitwise too; .asc stores the south edge, so north = south + rows * cell comes back
// exactly when that sum can hold it (e.g. whole-metre corners) and otherwise within one ulp of
// the span; CSV re-derives cell and corner from the centres (exact for binary-exact centres).

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/memory_budget.hpp"

namespace riskplan {

/// What to do with NODATA cells when reading.
struct RasterReadOptions {
  /// Replace NODATA cells by this value; when empty, a NODATA cell is an error naming the cell.
  std::optional<double> nodata_fill;
};

/// Reads a raster (GeoTIFF: band 1). NaN cells, cells equal to the file's NODATA value and, in
/// CSV, empty value fields are NODATA. Throws FileError naming the path (and line, for text
/// formats) when the file is missing, unreadable, malformed, rotated, south-up, has non-square
/// cells, holds an infinite value, or NODATA without a fill; InputError for a non-finite fill;
/// ResourceError (before allocating) when the header's size exceeds `budget`.
Grid<double> read_raster(const std::filesystem::path& path, const RasterReadOptions& options = {},
                         const MemoryBudget& budget = MemoryBudget::machine_default());

/// The CRS a raster file declares (GeoTIFF keys, or the .prj beside an .asc), as WKT;
/// std::nullopt when it declares none (always for .csv). Throws FileError naming the file when it
/// cannot be opened or its CRS cannot be interpreted.
std::optional<std::string> raster_crs_wkt(const std::filesystem::path& path);

/// The name of the vertical CRS a CRS definition (WKT or PROJ string) holds, e.g. "EGM96
/// height" of a compound EPSG:4326+5773; std::nullopt for a horizontal CRS. Throws InputError
/// naming a definition GDAL cannot read.
std::optional<std::string> vertical_crs_name(const std::string& crs);

/// True when the two CRS definitions (WKT or PROJ strings) describe the same CRS (GDAL's
/// OGRSpatialReference::IsSame). Throws InputError naming a definition GDAL cannot read.
bool same_crs(const std::string& a, const std::string& b);

/// What the cells of a raster read by read_raster_onto hold, which decides the resampling.
enum class RasterQuantity {
  /// People per source cell: warped with GDAL's `sum` (people-conserving); the result is people
  /// per mission cell.
  people_per_cell,
  /// People per square metre times `density_scale` (1 for people/m^2, 1e-4 for people/hectare):
  /// converted to people per source cell with each source cell's true area on the ellipsoid,
  /// warped with `sum`; the result is people per mission cell.
  people_density,
  /// A value per area such as sheltering or terrain height: area-weighted average.
  average,
  /// A value where any part of a cell counts, such as obstacle height or a no-fly flag: maximum.
  maximum,
};

/// Options of read_raster_onto.
struct ReprojectOptions {
  RasterQuantity quantity = RasterQuantity::average;
  double density_scale = 1.0;         ///< people_density: people/m^2 per unit of the file's values
  std::optional<double> nodata_fill;  ///< value of NODATA source cells; empty: NODATA is an error
};

/// A raster reprojected onto a mission grid.
struct ReprojectedRaster {
  Grid<double> grid;                ///< on the target geometry, in the mission frame
  std::string source_crs_wkt;       ///< the CRS the file declares
  double source_people = 0.0;       ///< people quantities: people in the whole source raster
  double people_outside_map = 0.0;  ///< people quantities: source people the map does not hold
};

/// Reads a raster in the CRS it declares and reprojects it onto `target` (a grid in the mission
/// frame `frame`) with GDAL's warper. Every target cell must reach into the source raster (its
/// centre or a corner, transformed to the source CRS, inside the source extent); a cell wholly
/// outside is an error naming it, unless `nodata_fill` is set, which it then gets (a cell partly
/// inside keeps what the warp gives it: for people, those of its covered part). NODATA source
/// cells are an error naming the cell unless `nodata_fill` is set. Throws FileError naming the
/// file for a file without a CRS or the errors of read_raster; ResourceError before allocating
/// anything sized by the file beyond `budget`.
ReprojectedRaster read_raster_onto(const std::filesystem::path& path, const GeoFrame& frame,
                                   const GridGeometry& target, const ReprojectOptions& options,
                                   const MemoryBudget& budget = MemoryBudget::machine_default());

/// A grid of `cell_m` cells inside the footprint of a raster in another CRS, in the mission
/// frame: its north-west corner on the footprint's inner west and north edges, as many whole
/// cells east and south as fit (under one cell of the footprint is left at the east and south).
/// cell_m <= 0 takes the source's cell size at its centre, rounded to 3 significant digits. Throws
/// FileError naming the file when it declares no CRS or the footprint holds no cell.
GridGeometry footprint_grid(const std::filesystem::path& path, const GeoFrame& frame,
                            double cell_m);

/// Writes a raster in the format given by the extension (no CRS, no NODATA marker). Throws
/// FileError naming the path on failure, an unknown extension, an empty grid or a non-finite
/// value (naming its cell).
void write_raster(const std::filesystem::path& path, const Grid<double>& grid);

/// How write_map_geotiff georeferences and marks a map.
struct MapGeoTiffOptions {
  std::string crs_wkt;  ///< the grid's horizontal CRS (GeoFrame::crs_wkt()); required
  /// Value written as the band's NoData marker (the risk map's -1 no-fly/obstacle cells).
  std::optional<double> nodata;
};

/// Writes a map as a Cloud Optimized GeoTIFF (GDAL's COG driver): Float32 (values rounded to the
/// nearest float), DEFLATE, tiled, with averaged overviews while the map is larger than one tile
/// (tiles of 512 pixels, smaller for small maps so that they get overviews too), the CRS and the
/// NoData value of `options`. Written to a temporary file beside `path` and renamed. Throws
/// FileError naming the path for an empty grid, a non-finite value or one beyond Float32 (naming
/// its cell), a CRS GDAL cannot read, or a failed write (`path` keeps its previous content).
void write_map_geotiff(const std::filesystem::path& path, const Grid<double>& grid,
                       const MapGeoTiffOptions& options);

/// A window of a raster's cells (grid.hpp's GridWindow).
using RasterWindow = GridWindow;

/// The geometry of a GeoTIFF (band 1) without reading its cells. Throws FileError naming the path
/// for another format or the header errors of read_raster.
GridGeometry read_raster_geometry(const std::filesystem::path& path);

/// Reads one window of a GeoTIFF's band 1 through GDAL (only that window is read and held),
/// on the window's geometry (the file's lattice). Equals the same cells of read_raster, NODATA
/// handled alike (an error names the cell's row and column in the whole raster). Throws
/// FileError naming the path for another format, the header errors of read_raster or a window
/// that is empty or reaches outside the raster; ResourceError before allocating beyond `budget`.
Grid<double> read_raster_window(const std::filesystem::path& path, const RasterWindow& window,
                                const RasterReadOptions& options = {},
                                const MemoryBudget& budget = MemoryBudget::machine_default());

/// Writes a map GeoTIFF one tile at a time, so that no whole-map grid is held: tiles go to a
/// tiled, DEFLATE-compressed Float32 GeoTIFF beside `path` (hidden, removed afterwards), and
/// finish() turns it into the Cloud Optimized GeoTIFF of write_map_geotiff at `path` (GDAL's COG
/// driver reads the tiled file block by block). `path` is written directly: give it a staged
/// temporary (OutputSet::stage) for an atomic output.
class MapGeoTiffTileWriter {
 public:
  /// Creates the tiled file for a map of `map` geometry. Throws FileError naming `path` as
  /// write_map_geotiff.
  MapGeoTiffTileWriter(const std::filesystem::path& path, const GridGeometry& map,
                       const MapGeoTiffOptions& options);
  ~MapGeoTiffTileWriter();
  MapGeoTiffTileWriter(const MapGeoTiffTileWriter&) = delete;
  MapGeoTiffTileWriter& operator=(const MapGeoTiffTileWriter&) = delete;

  /// Writes a tile: a grid on the map's lattice inside the map. Throws FileError naming the path
  /// for a tile off the lattice or outside the map, a non-finite value or one beyond Float32
  /// (naming its cell in the map), or a failed write.
  void write(const Grid<double>& tile);
  /// Writes the Cloud Optimized GeoTIFF at `path` from the tiles (cells never written hold 0).
  /// Throws FileError naming the path on failure.
  void finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace riskplan
