#pragma once
// A mission's layers one window at a time, so that the risk map of a region (001 section 4,
// computed in tiles: risk/evaluators/risk_map.hpp compute_risk_map_tiled) never holds a whole
// layer.

#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/geoid.hpp"
#include "riskplan/core/layers.hpp"
#include "riskplan/core/memory_budget.hpp"
#include "riskplan/core/raster_io.hpp"
#include "riskplan/core/vector_io.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan {

/// Reads the layers of a mission window by window: the layers loading left unread
/// (LayerLoading::by_window) from their GeoTIFFs through GDAL window reads, or rasterised on the
/// window's cells from their polygons; the layers loading read whole, sliced. Either way a
/// window's values equal the same cells of the mission loaded with LayerLoading::whole, bit for
/// bit. The mission must outlive the reader. read() is const and may be called from threads.
class LayerWindowReader {
 public:
  /// Reads the polygons of the unread vector layers (once), and the geoid an unread terrain
  /// layer above mean sea level needs (LayerSource::vertical_datum). Throws FileError naming the
  /// file as load_mission does for a file that can no longer be read.
  explicit LayerWindowReader(const Mission& mission,
                             const MemoryBudget& budget = MemoryBudget::machine_default());

  /// The map grid (Mission::map_geometry).
  const GridGeometry& geometry() const { return mission_.map_geometry(); }

  /// The layers on the cells of `window` (rows and columns of the map grid), on the window's
  /// geometry. Throws InputError for an empty window or one reaching outside the map; FileError
  /// naming the file and the cell (row and column in the whole raster) for a cell outside its
  /// layer's range (the check load_mission makes of a layer read whole), and as Layers::validate.
  Layers read(const RasterWindow& window) const;

 private:
  struct UnreadVector {
    std::string layer;  ///< obstacles | no_fly
    std::vector<LocalPolygon> polygons;
  };

  Grid<double> layer_window(const LayerSource& source, const RasterWindow& window) const;

  const Mission& mission_;
  MemoryBudget budget_;
  std::vector<UnreadVector> vectors_;
  std::optional<Geoid> terrain_geoid_;  ///< for an unread terrain layer with vertical_datum egm96
};

}  // namespace riskplan
