#include "riskplan/missions/layer_windows.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "layer_cells.hpp"
#include "mission_format.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

// The cells of `window` of a grid held whole, on the window's geometry.
Grid<double> slice(const Grid<double>& whole, const RasterWindow& w) {
  GridGeometry g = whole.geometry();
  g.north_m -= static_cast<double>(w.row) * g.cell_m;
  g.west_m += static_cast<double>(w.col) * g.cell_m;
  g.rows = w.rows;
  g.cols = w.cols;
  Grid<double> out(g, 0.0);
  for (std::size_t r = 0; r < w.rows; ++r) {
    const double* row = &whole.values()[(w.row + r) * whole.cols() + w.col];
    std::copy(row, row + w.cols, &out.values()[r * w.cols]);
  }
  return out;
}

// The layer of `layers` a layer key names.
std::optional<Grid<double>>& slot(Layers& layers, const std::string& name) {
  if (name == "sheltering")
    return layers.sheltering;
  if (name == "obstacles")
    return layers.obstacle_height_m;
  if (name == "terrain")
    return layers.terrain_height_m;
  return layers.no_fly;
}

// The held (read whole) layers of `whole` on the window's cells.
Layers slice(const Layers& whole, const RasterWindow& w) {
  Layers out;
  if (!whole.population_ppm2.empty())
    out.population_ppm2 = slice(whole.population_ppm2, w);
  for (auto [from, to] : {std::pair{&whole.sheltering, &out.sheltering},
                          std::pair{&whole.obstacle_height_m, &out.obstacle_height_m},
                          std::pair{&whole.terrain_height_m, &out.terrain_height_m},
                          std::pair{&whole.no_fly, &out.no_fly}}) {
    if (*from)
      *to = slice(**from, w);
  }
  return out;
}

}  // namespace

LayerWindowReader::LayerWindowReader(const Mission& mission, const MemoryBudget& budget)
    : mission_(mission), budget_(budget) {
  for (const LayerSource& s : mission.layer_sources) {
    if (!s.by_window || !missions_detail::is_vector_file(s.file))
      continue;
    try {
      vectors_.push_back(
          {s.layer, read_polygons(s.file, mission.frame, s.value_field, mission.map_geometry())});
    } catch (const Error& e) {
      throw FileError("cannot read layer file " + s.file.string() + " (layers." + s.layer +
                      "): " + e.what());
    }
  }
}

Grid<double> LayerWindowReader::layer_window(const LayerSource& source,
                                             const RasterWindow& window) const {
  if (!missions_detail::is_vector_file(source.file))
    return missions_detail::read_layer_window(source, window, budget_);
  const auto it = std::find_if(vectors_.begin(), vectors_.end(),
                               [&](const UnreadVector& v) { return v.layer == source.layer; });
  return source.layer == "obstacles" ? rasterize_max_value(it->polygons, geometry(), window)
                                     : rasterize_mask(it->polygons, geometry(), window);
}

Layers LayerWindowReader::read(const RasterWindow& window) const {
  const GridGeometry& map = geometry();
  if (window.rows == 0 || window.cols == 0 || window.row + window.rows > map.rows ||
      window.col + window.cols > map.cols) {
    throw InputError("layer window of " + std::to_string(window.rows) + " x " +
                     std::to_string(window.cols) + " cells at row " + std::to_string(window.row) +
                     ", col " + std::to_string(window.col) +
                     " is empty or reaches outside the map (" + map.describe() + ")");
  }
  Layers layers = slice(mission_.layers, window);
  for (const LayerSource& source : mission_.layer_sources) {
    if (!source.by_window)
      continue;
    Grid<double> grid = layer_window(source, window);
    if (source.layer == "population")
      layers.population_ppm2 = std::move(grid);
    else
      slot(layers, source.layer) = std::move(grid);
  }
  layers.validate();
  return layers;
}

}  // namespace riskplan
