// region_bench: the tiled risk map of 001 (issue 17) over a regional population GeoTIFF made by
// make_region_population, with all four events for the city example's vehicle, wind and failure
// rates (Talon). The population is read window by window through GDAL (read_raster_window) and
// the final map is written tile by tile (MapGeoTiffTileWriter), so memory follows the tile, not
// the region. Prints the region line: cells, wall time, cells per second, peak memory.
//
// The flyaway's reach is set to R_max = 2 km, sigma_va = 200 m (the default, half the Talon's
// range, would make a kernel wider than the region at 10 m, which max_kernel_cells refuses): a
// parameter of the benchmark, not of the model.
//
// Usage: region_bench POPULATION.tif [tile_cells = 0: from the budget] [final.tif] [mission.yaml]

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "riskplan/core/file_io.hpp"
#include "riskplan/core/raster_io.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"

#include "bench_main.hpp"

namespace {

using namespace riskplan;

double peak_rss_gb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0 / 1e9;  // ru_maxrss is in kB on Linux
}

}  // namespace

static int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: region_bench POPULATION.tif [tile_cells] [final.tif] [mission]\n");
    return 2;
  }
  const std::filesystem::path population = argv[1];
  const std::size_t tile_cells = argc > 2 ? static_cast<std::size_t>(std::atoll(argv[2])) : 0;
  const std::filesystem::path mission_file = argc > 4
                                                 ? std::filesystem::path(argv[4])
                                                 : std::filesystem::path(__FILE__).parent_path() /
                                                       "../../missions/examples/city_center.yaml";
  const Mission m = load_mission(mission_file);
  RiskMapOptions o;
  if (m.risk_map.altitude_m)
    o.altitude_m = *m.risk_map.altitude_m;
  o.airspeed_mps = m.risk_map.airspeed_mps;
  o.threshold_per_h = m.risk_map.threshold_per_h;
  o.flyaway_max_range_m = 2000.0;
  o.flyaway_sigma_va_m = 200.0;

  const auto t0 = std::chrono::steady_clock::now();
  RiskMapLayerSource source;
  source.geometry = read_raster_geometry(population);
  double read_s = 0.0;
  source.read = [&](const MapWindow& w) {
    const auto r0 = std::chrono::steady_clock::now();
    Layers l;
    l.population_ppm2 = read_raster_window(population, {w.row, w.col, w.rows, w.cols});
    read_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    return l;
  };
  OutputSet outputs;
  std::unique_ptr<MapGeoTiffTileWriter> writer;
  if (argc > 3) {
    writer = std::make_unique<MapGeoTiffTileWriter>(outputs.stage(argv[3]), source.geometry,
                                                    MapGeoTiffOptions{m.frame.crs_wkt(), -1.0});
  }
  double write_s = 0.0;
  const TiledRiskMap map = compute_risk_map_tiled(
      source, m.vehicle, m.wind, m.failure_rates, o, tile_cells, [&](const RiskMapTile& t) {
        if (!writer)
          return;
        const auto w0 = std::chrono::steady_clock::now();
        writer->write(t.final_per_h);
        write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      });
  if (writer) {
    const auto w0 = std::chrono::steady_clock::now();
    writer->finish();
    outputs.commit();
    write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const GridGeometry& g = map.geometry;
  const double cells = static_cast<double>(g.size());
  std::printf("region_bench kernels (cells, halo):");
  for (std::size_t e = 0; e < 4; ++e) {
    std::printf(" %s %zux%zu/%zu", std::string(to_string(kMapEvents[e])).c_str(),
                map.kernel_rows[e], map.kernel_cols[e], map.halo_cells[e]);
  }
  std::printf("\n");
  std::printf(
      "region_bench %zu x %zu cells of %g m (%.1f km x %.1f km), 4 events, Talon: %.3g cells, "
      "wall %.1f s (read %.1f s, write %.1f s), %.3g cells/s, peak memory %.2f GB (estimate "
      "%.2f GB), %zu tiles of %zu cells, mean final risk %.3g /h\n",
      g.cols, g.rows, g.cell_m, g.cell_m * static_cast<double>(g.cols) / 1000.0,
      g.cell_m * static_cast<double>(g.rows) / 1000.0, cells, wall, read_s, write_s, cells / wall,
      peak_rss_gb(), map.estimated_bytes / 1e9, map.tiles, map.tile_cells, map.summary.final.mean);
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("region_bench", [&] { return run(argc, argv); });
}
