#pragma once
// Files written directly with GDAL, for inputs riskplan itself would never write (a CRS other
// than the mission frame's, NODATA, a vertical CRS).

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace riskplan::test {

/// Writes a one-band Float64 GeoTIFF of `cols` x `rows` values (row-major, row 0 north) with the
/// GDAL geotransform `gt`, an optional NODATA value and an optional CRS (any definition GDAL's
/// SetFromUserInput reads, e.g. "EPSG:4326+5773"); adds a test failure when GDAL refuses.
void write_tiff_with_gdal(const std::filesystem::path& path, const std::array<double, 6>& gt,
                          std::vector<double> values, int cols, int rows,
                          std::optional<double> nodata = std::nullopt, const std::string& crs = "");

}  // namespace riskplan::test
