#include "layer_cells.hpp"

#include <algorithm>
#include <cctype>
#include <utility>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/layers.hpp"

namespace riskplan::missions_detail {

std::optional<PhysicalRange> layer_range(const std::string& layer) {
  if (layer == "population")
    return ranges::population_ppm2;
  if (layer == "obstacles")
    return PhysicalRange{0.0, ranges::height_m.hi, "m"};
  if (layer == "terrain")
    return ranges::height_m;
  if (layer == "sheltering")
    return PhysicalRange{0.0, 10.0, ""};  // 001 eq 8: S in [0, 10]
  return std::nullopt;
}

std::optional<std::string> first_cell_outside_range(const std::string& layer,
                                                    const Grid<double>& grid, std::size_t row0,
                                                    std::size_t col0) {
  const auto range = layer_range(layer);
  if (!range)
    return std::nullopt;
  const std::vector<double>& values = grid.values();
  const auto bad =
      std::find_if(values.begin(), values.end(), [&](double v) { return !range->contains(v); });
  if (bad == values.end())
    return std::nullopt;
  const auto i = static_cast<std::size_t>(bad - values.begin());
  const char* unit = layer == "population"   ? " people/m^2 after unit conversion"
                     : layer == "sheltering" ? ""
                                             : " m";
  return "cell (row " + std::to_string(row0 + i / grid.cols()) + ", col " +
         std::to_string(col0 + i % grid.cols()) + ") holds " + format_exact(*bad) + unit +
         ", outside the accepted range " + range->describe() + " for layers." + layer;
}

std::optional<Grid<double>>& layer_slot(Layers& layers, const std::string& layer) {
  if (layer == "sheltering")
    return layers.sheltering;
  if (layer == "obstacles")
    return layers.obstacle_height_m;
  if (layer == "terrain")
    return layers.terrain_height_m;
  return layers.no_fly;
}

Grid<double> to_density(const Grid<double>& grid, const std::string& units) {
  if (units == "people_per_m2")
    return grid;
  if (units == "people_per_cell")
    return people_per_cell_to_density(grid);
  std::vector<double> values = grid.values();
  for (double& v : values)
    v /= 1e4;  // one hectare is 10^4 m^2
  return Grid<double>(grid.geometry(), std::move(values));
}

bool readable_by_window(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".tif" || ext == ".tiff";
}

std::optional<Geoid> terrain_geoid(const LayerSource& source) {
  if (source.vertical_datum != "egm96")
    return std::nullopt;
  const std::filesystem::path file = source.geoid_file.value_or(kDefaultGeoidFile);
  try {
    return Geoid::load(file);
  } catch (const Error& e) {
    throw FileError("layers." + source.layer + ".geoid_file: " + e.what());
  }
}

void terrain_above_reference(Grid<double>& terrain, const LayerSource& source,
                             const GeoFrame& frame, const Geoid* geoid, const GridGeometry& map,
                             std::size_t row0, std::size_t col0) {
  if (source.vertical_datum == "reference")
    return;
  const bool egm96 = source.vertical_datum == "egm96";
  if (!egm96 && source.vertical_datum != "ellipsoid")
    throw InputError("unknown terrain vertical_datum '" + source.vertical_datum + "'");
  if (egm96 && geoid == nullptr)
    throw InputError("terrain heights above the EGM96 geoid need the geoid grid");
  const double reference_alt_m = frame.reference().alt_m;
  const GridGeometry& g = terrain.geometry();
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      double height_m = terrain(r, c) - reference_alt_m;
      if (egm96) {
        const Vec2 ne = map.cell_center({row0 + r, col0 + c});
        const GeoPoint at = frame.to_geo(Vec3(ne.x(), ne.y(), 0.0));
        height_m += geoid->undulation_m(at.lat_deg, at.lon_deg);
      }
      terrain(r, c) = height_m;
    }
  }
}

Grid<double> read_layer_window(const LayerSource& source, const RasterWindow& window,
                               const MemoryBudget& budget) {
  const std::string where = "layer file " + source.file.string() + " (layers." + source.layer + ")";
  try {
    Grid<double> grid =
        read_raster_window(source.file, window, RasterReadOptions{source.nodata_fill}, budget);
    if (source.layer == "population")
      grid = to_density(grid, source.units);
    if (auto message = first_cell_outside_range(source.layer, grid, window.row, window.col))
      throw FileError(where + ": " + *message);
    return grid;
  } catch (const FileError&) {
    throw;
  } catch (const Error& e) {
    throw FileError(where + ": " + e.what());
  }
}

}  // namespace riskplan::missions_detail
