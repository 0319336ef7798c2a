#pragma once
// Example missions with their raster layers rewritten as GeoTIFFs, for the tests of layers read
// window by window (missions/layer_windows.hpp, `mission-planner map` of a region).

#include <filesystem>
#include <string>

namespace riskplan::test {

/// Writes a copy of missions/examples/`example` (e.g. "coastal_town.yaml") into `dir`: each
/// `file:` layer that is an ESRI ASCII grid becomes a GeoTIFF of the same cells (write_raster:
/// Float64, no CRS, as the examples' `layers.crs: local` reads them), other layer files (vector
/// no-fly zones) are copied. Returns the new mission file. Fails the test on a missing file.
std::filesystem::path write_geotiff_example(const std::string& example,
                                            const std::filesystem::path& dir);

}  // namespace riskplan::test
