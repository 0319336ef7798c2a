#pragma once
// Internal to the missions module: names shared by the reader (mission_load.cpp) and the writer
// (mission_save.cpp) of the `riskplan-mission/1` format.

#include <array>
#include <filesystem>
#include <string_view>

namespace riskplan::missions_detail {

/// The value of the `format` key this version reads and writes.
inline constexpr std::string_view kMissionFormat = "riskplan-mission/1";

/// The layer keys under `layers`, in the order they are read and written.
inline constexpr std::array<std::string_view, 5> kLayerNames = {"population", "sheltering",
                                                                "obstacles", "terrain", "no_fly"};

/// Population units accepted under layers.population.units.
inline constexpr std::array<std::string_view, 3> kPopulationUnits = {
    "people_per_m2", "people_per_hectare", "people_per_cell"};

/// True for the vector formats read with read_polygons (.geojson, .json, .kml, .shp, .gpkg),
/// compared without regard to case.
bool is_vector_file(const std::filesystem::path& file);

/// True for the raster formats read with read_raster (.asc, .tif, .tiff, .csv).
bool is_raster_file(const std::filesystem::path& file);

}  // namespace riskplan::missions_detail
