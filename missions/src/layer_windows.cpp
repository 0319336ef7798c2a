#include "riskplan/missions/layer_windows.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "layer_cells.hpp"
#include "mission_format.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan {
LayerWindowReader::LayerWindowReader(const Mission& mission, const MemoryBudget& budget)
    : mission_(mission), budget_(budget) {
  for (const LayerSource& s : mission.layer_sources) {
    if (s.by_window && s.layer == "terrain")
      terrain_geoid_ = missions_detail::terrain_geoid(s);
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
  if (!missions_detail::is_vector_file(source.file)) {
    Grid<double> grid = missions_detail::read_layer_window(source, window, budget_);
    if (source.layer == "terrain") {
      missions_detail::terrain_above_reference(grid, source, mission_.frame,
                                               terrain_geoid_ ? &*terrain_geoid_ : nullptr,
                                               geometry(), window.row, window.col);
    }
    return grid;
  }
  const auto it = std::find_if(vectors_.begin(), vectors_.end(),
                               [&](const UnreadVector& v) { return v.layer == source.layer; });
  return source.layer == "obstacles" ? rasterize_max_value(it->polygons, geometry(), window)
                                     : rasterize_mask(it->polygons, geometry(), window);
}

Layers LayerWindowReader::read(const RasterWindow& window) const {
  window_geometry(geometry(), window, "the map");  // refuses a window outside the map
  // The held (read whole) layers on the window's cells, then the unread ones read.
  Layers layers = slice(mission_.layers, window);
  for (const LayerSource& source : mission_.layer_sources) {
    if (!source.by_window)
      continue;
    Grid<double> grid = layer_window(source, window);
    if (source.layer == "population")
      layers.population_ppm2 = std::move(grid);
    else
      missions_detail::layer_slot(layers, source.layer) = std::move(grid);
  }
  layers.validate();
  return layers;
}

}  // namespace riskplan
