#pragma once
// Internal to the missions module: what the loader (mission_load.cpp) and LayerWindowReader
// (layer_windows.cpp) both do to a layer's cells, so that a layer read whole and the same layer
// read window by window give the same values and the same refusals.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/geoid.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/layers.hpp"
#include "riskplan/core/physical_ranges.hpp"
#include "riskplan/core/raster_io.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan::missions_detail {

/// The documented range of a layer's values beyond Layers::validate's (population density,
/// heights, sheltering 001 eq 8); nullopt for no_fly.
std::optional<PhysicalRange> layer_range(const std::string& layer);

/// The message refusing the first cell of `grid` outside the range of `layer`, naming the cell
/// by its row and column in the whole raster (the grid's cell (0, 0) is (row0, col0) there) and
/// its value; nullopt when every cell is in range.
std::optional<std::string> first_cell_outside_range(const std::string& layer,
                                                    const Grid<double>& grid, std::size_t row0 = 0,
                                                    std::size_t col0 = 0);

/// The optional layer of `layers` a layer key other than "population" names (sheltering,
/// obstacles, terrain, no_fly).
std::optional<Grid<double>>& layer_slot(Layers& layers, const std::string& layer);

/// A population raster in people_per_m2 / people_per_hectare / people_per_cell as density
/// [people/m^2]. Only people_per_cell checks its counts (InputError naming the cell for a
/// negative or non-finite one); the caller checks the densities of every unit against the
/// layer's range (first_cell_outside_range), as read_layer_window does.
Grid<double> to_density(const Grid<double>& grid, const std::string& units);

/// The vertical datums layers.terrain.vertical_datum accepts (LayerSource::vertical_datum).
inline constexpr std::array<std::string_view, 3> kVerticalDatums = {"reference", "ellipsoid",
                                                                    "egm96"};

/// The geoid a terrain source's heights need (vertical_datum "egm96"), else nullopt. Throws
/// FileError naming the geoid file when it cannot be read.
std::optional<Geoid> terrain_geoid(const LayerSource& source);

/// Terrain heights of `source`'s vertical datum, in place, as heights above the reference point
/// of `frame` [m]: each cell's centre is placed on the ellipsoid through the frame, h - alt_ref
/// ("ellipsoid") or H + N(lat, lon) - alt_ref ("egm96", `geoid` required); "reference" heights
/// stay. The grid's cell (0, 0) is cell (row0, col0) of `map`, whose cell centres are used, so
/// that a window gets the heights of the same cells read whole, bit for bit. Throws InputError
/// for another datum or a missing geoid.
void terrain_above_reference(Grid<double>& terrain, const LayerSource& source,
                             const GeoFrame& frame, const Geoid* geoid, const GridGeometry& map,
                             std::size_t row0 = 0, std::size_t col0 = 0);

/// True for the rasters LayerLoading::by_window leaves unread: GeoTIFFs (.tif, .tiff).
bool readable_by_window(const std::filesystem::path& file);

/// One window of an unread raster layer (LayerSource::by_window) in the layer's units of
/// Layers (population as density), its cells checked against the layer's range. Throws
/// FileError naming the file for an unreadable file or a cell outside the range.
Grid<double> read_layer_window(const LayerSource& source, const RasterWindow& window,
                               const MemoryBudget& budget = MemoryBudget::machine_default());

}  // namespace riskplan::missions_detail
