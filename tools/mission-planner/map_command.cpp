// `mission-planner map MISSION --out DIR [--cell-m X] [--tile-cells N] [--json]`: the ground risk
// map of 001 for the mission's vehicle, wind, failure rates and layers. Writes one GeoTIFF per
// event and the final map (-1 where 001 eq 12 forbids flight) in DIR, a PNG heat map of each, and
// prints the summary of 001 Table 4 (min, max, mean over the flyable cells; -1 cells excluded and
// counted) with the share of flyable cells under the mission's threshold.
//
// With --tile-cells, or when the whole map would exceed the memory budget, the map is computed in
// tiles with halos (compute_risk_map_tiled) and the GeoTIFFs are written tile by tile; the PNGs,
// which need the whole map, are then not drawn. The mission's GeoTIFF and vector layers are not
// read by the mission loader (LayerLoading::by_window): each tile reads its window of them
// through GDAL (LayerWindowReader), so no whole layer is held.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "evaluator_setup.hpp"
#include "figures.hpp"
#include "mpi_session.hpp"
#include "progress.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/raster_io.hpp"
#include "riskplan/missions/layer_windows.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/plot/figure.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"

namespace riskplan::cli {
namespace {

namespace fs = std::filesystem;

struct MapArgs {
  std::string mission_file;
  std::string out_dir;
  std::optional<double> cell_m;
  std::optional<std::size_t> tile_cells;
  bool no_png = false;
  int png_pixels = 1000;
  std::optional<std::string> format;  // --format: png (default), svg or pdf
  CommonOptions common;
};

/// Cloud Optimized GeoTIFFs in the mission CRS with -1 (no-fly / obstacle cells) as NoData,
/// staged in `outputs` (committed by the caller with the PNGs, all or nothing).
std::vector<fs::path> write_rasters(const RiskMap& map, const Mission& m, const fs::path& dir,
                                    OutputSet& outputs) {
  const MapGeoTiffOptions tiff{m.frame.crs_wkt(), -1.0};
  std::vector<fs::path> files;
  const auto put = [&](const fs::path& file, const Grid<double>& grid) {
    files.push_back(file);
    outputs.stage_with(file, [&](const fs::path& temp) { write_map_geotiff(temp, grid, tiff); });
  };
  for (const EventMap& e : map.events)
    put(dir / (std::string(to_string(e.event)) + ".tif"), e.risk_per_h);
  put(dir / "final.tif", map.final_per_h);
  return files;
}

// Mean of a map layer along each primitive's ground track (blocked -1 cells and cells off the
// map left out): how the track crosses that layer, primitive by primitive.
std::vector<double> layer_along(const Grid<double>& grid,
                                const std::vector<std::vector<Vec2>>& pieces) {
  std::vector<double> out;
  for (const auto& piece : pieces) {
    double sum = 0.0;
    int n = 0;
    for (const Vec2& p : piece) {
      if (const auto v = grid.value_at(p); v && *v >= 0.0) {
        sum += *v;
        ++n;
      }
    }
    out.push_back(n > 0 ? sum / n : 0.0);
  }
  return out;
}

/// One figure per event map and the final map, each on its own colour scale (log where the
/// layer spans decades), the TLS marked on the bar, the mission's trajectories coloured by the
/// layer's mean along each primitive, no-fly zones and obstacles hatched and named.
/// `layers`: the mission's layers as the map read them (its no-fly and obstacle masks are drawn).
std::vector<fs::path> write_figures(const RiskMap& map, const Mission& m, const Layers& layers,
                                    const fs::path& dir, const MapArgs& args, OutputSet& outputs) {
  const plot::Format format = figure_format(dir / "final.png", args.format);
  const std::string ext = figure_extension(format);
  std::vector<fs::path> files;
  const auto draw = [&](const Grid<double>& grid, const std::string& what,
                        const std::string& name) {
    plot::MapFigure fig(map.geometry, args.png_pixels);
    plot::MapFigure* figure = &fig;
    figure->set_title(figure_title(m, "risk map (001)"));
    figure->set_subtitle(what + ", fatalities per flight hour at " +
                         format_number(map.flight_altitude_m) +
                         " m; tracks: the layer's mean "
                         "along each primitive");
    plot::ColourScale scale = plot::scale_for(grid.values(), "fatalities per flight hour");
    scale.marks.push_back({kTargetLevelPerHour, "TLS 1e-6"});
    figure->add_raster(grid, scale, "no-fly or obstacle at flight altitude (-1)");
    for (const NamedTrajectory& t : m.trajectories) {
      const auto pieces = primitive_tracks(t.trajectory, map.geometry.cell_m);
      add_trajectory(*figure, t, layer_along(grid, pieces), std::nullopt, map.geometry.cell_m);
    }
    add_mission_context(*figure, m, layers, map.flight_altitude_m);
    files.push_back(dir / (name + ext));
    outputs.stage_with(files.back(),
                       [&fig, format](const fs::path& temp) { fig.save(temp, format); });
  };
  for (const EventMap& e : map.events) {
    const std::string event(to_string(e.event));
    draw(e.risk_per_h, "event " + event, event);
  }
  draw(map.final_per_h, "final map (001 eqs 12-13)", "final");
  return files;
}

nlohmann::json stats_json(const MapStats& s) {
  return {{"min", number_or_null(s.min)},
          {"max", number_or_null(s.max)},
          {"mean", number_or_null(s.mean)}};
}

nlohmann::json summary_json(const RiskMap& map, const Mission& m,
                            const std::vector<fs::path>& files) {
  const RiskMapSummary& s = map.summary;
  nlohmann::json events = nlohmann::json::object(), lost = nlohmann::json::object();
  for (std::size_t e = 0; e < 4; ++e) {
    const std::string name(to_string(kMapEvents[e]));
    events[name] = stats_json(s.events[e]);
    lost[name] = number_or_null(s.mean_lost_mass[e]);
  }
  nlohmann::json final = stats_json(s.final);
  final["share_below_threshold"] = number_or_null(s.share_below_threshold);
  nlohmann::json names = nlohmann::json::array();
  for (const fs::path& f : files)
    names.push_back(f.string());
  return {{"cells", s.cells},
          {"seconds", number_or_null(map.seconds)},
          {"events", events},
          {"final", final},
          {"vehicle", m.vehicle.name},
          {"cell_m", map.geometry.cell_m},
          {"rows", map.geometry.rows},
          {"cols", map.geometry.cols},
          {"flight_altitude_m", map.flight_altitude_m},
          {"threshold_per_h", s.threshold_per_h},
          {"flyable_cells", s.flyable_cells},
          {"no_fly_cells", s.no_fly_cells},
          {"obstacle_cells", s.obstacle_cells},
          {"lost_mass", lost},
          {"warnings", m.warnings},
          {"files", names}};
}

/// 001 Table 4's layout: one column per event and the final risk, rows min / max / mean.
void print_table(const RiskMap& map, const Mission& m, const std::vector<fs::path>& files) {
  const RiskMapSummary& s = map.summary;
  std::cout << "Risk map of " << m.name << " for " << m.vehicle.name << ": " << map.geometry.cols
            << " x " << map.geometry.rows << " cells of " << format_number(map.geometry.cell_m)
            << " m at " << format_number(map.flight_altitude_m) << " m, "
            << format_number(map.seconds, 3) << " s\n";
  std::cout << "fatalities per flight hour over " << s.flyable_cells << " flyable cells ("
            << s.no_fly_cells << " no-fly and " << s.obstacle_cells
            << " obstacle cells excluded, -1 in final.tif)\n";
  std::cout << std::left << std::setw(6) << "" << std::right;
  for (DescentEvent e : kMapEvents)
    std::cout << std::setw(12) << to_string(e);
  std::cout << std::setw(12) << "final"
            << "\n";
  const auto row = [&](const char* label, auto get) {
    std::cout << std::left << std::setw(6) << label << std::right;
    for (const MapStats& e : s.events)
      std::cout << std::setw(12) << format_number(get(e));
    std::cout << std::setw(12) << format_number(get(s.final)) << "\n";
  };
  row("min", [](const MapStats& x) { return x.min; });
  row("max", [](const MapStats& x) { return x.max; });
  row("mean", [](const MapStats& x) { return x.mean; });
  std::cout << std::left << std::setw(6) << "lost" << std::right;
  for (double l : s.mean_lost_mass)
    std::cout << std::setw(12) << format_number(l, 3);
  std::cout << "   (mean impact probability off the map)\n";
  std::cout << "share of flyable cells below " << format_number(s.threshold_per_h)
            << " per flight hour: " << format_number(100.0 * s.share_below_threshold, 3) << "%\n";
  for (const fs::path& f : files)
    std::cout << "wrote " << f.string() << "\n";
}

// The names `map --out` writes, so an input among them is refused before the map is computed.
void check_outputs(const MapArgs& args, const Mission& m, const fs::path& dir) {
  const OutputSet outputs(inputs_of(m, args.common));
  std::vector<std::string> stems{"final"};
  for (DescentEvent e : kMapEvents)
    stems.emplace_back(to_string(e));
  for (const std::string& stem : stems) {
    outputs.require_not_input(dir / (stem + ".tif"));
    if (!args.no_png)
      outputs.require_not_input(
          dir / (stem + figure_extension(figure_format(dir / "final.png", args.format))));
  }
}

/// The mission's layers handed out by window (GDAL window reads of the unread layers).
RiskMapLayerSource window_source(const LayerWindowReader& reader) {
  RiskMapLayerSource source;
  source.geometry = reader.geometry();
  source.read = [&reader](const MapWindow& w) { return reader.read(w); };
  return source;
}

/// True when the map is computed in tiles: asked for, or the whole map does not fit the budget
/// while the layers are on the map cell (tiles do not resample).
bool use_tiles(const MapArgs& args, const Mission& m, const RiskMapOptions& o) {
  if (args.tile_cells || mpi::size() > 1)
    return true;
  const GridGeometry& g = m.map_geometry();
  const bool same_cell = o.cell_m <= 0.0 || std::abs(o.cell_m - g.cell_m) <= 1e-9 * g.cell_m;
  return same_cell && risk_map_bytes(g, o.cell_m, 4) > static_cast<double>(o.memory.bytes);
}

int run_tiled_map(const MapArgs& args, const Mission& m, const RiskMapOptions& options,
                  const fs::path& dir) {
  // Under mpirun, rank r computes the tiles t with t mod N = r and sends them to rank 0, which
  // takes them in tile order (its own when their turn comes), writes the one set of GeoTIFFs and
  // summarises: the files and the summary are those of one process for any number of ranks.
  const int rank = mpi::rank(), ranks = mpi::size();
  const auto filter = [rank, ranks](std::size_t t) {
    return static_cast<int>(t % static_cast<std::size_t>(ranks)) == rank;
  };
  const GridGeometry& g = m.map_geometry();
  const LayerWindowReader reader(m, options.memory);
  if (rank != 0) {
    compute_risk_map_tiled(
        window_source(reader), m.vehicle, m.wind, m.failure_rates, options,
        args.tile_cells.value_or(0), [](const RiskMapTile& t) { mpi::send_tile(t, 0); },
        "--tile-cells", {}, filter);
    return kOk;
  }
  args.common.stage("computing the risk map in tiles");
  OutputSet outputs(inputs_of(m, args.common));
  const MapGeoTiffOptions tiff{m.frame.crs_wkt(), -1.0};
  std::vector<fs::path> files;
  std::vector<std::unique_ptr<MapGeoTiffTileWriter>> writers;
  for (DescentEvent e : kMapEvents)
    files.push_back(dir / (std::string(to_string(e)) + ".tif"));
  files.push_back(dir / "final.tif");
  for (const fs::path& f : files)
    writers.push_back(std::make_unique<MapGeoTiffTileWriter>(outputs.stage(f), g, tiff));
  RiskMapSummaryAccumulator summary(options.threshold_per_h);
  // The bar counts the tiles written; it starts when the first progress report gives the total.
  std::optional<Progress> bar;
  std::size_t next = 0, shown = 0;  // the next tile to write (row-major), the tiles on the bar
  const auto show = [&] {
    if (bar) {
      bar->advance(next - shown);
      shown = next;
    }
  };
  const auto take = [&](const RiskMapTile& t) {
    for (std::size_t e = 0; e < 4; ++e)
      writers[e]->write(t.risk_per_h[e]);
    writers[4]->write(t.final_per_h);
    summary.add(t);
    ++next;
    show();
  };
  // Tiles of other ranks up to (not including) tile `upto`.
  const auto receive_until = [&](std::size_t upto) {
    while (next < upto) {
      const int from = static_cast<int>(next % static_cast<std::size_t>(ranks));
      take(mpi::receive_tile(from, g));
    }
  };
  std::size_t own = 0;
  const TiledRiskMap tiled = compute_risk_map_tiled(
      window_source(reader), m.vehicle, m.wind, m.failure_rates, options,
      args.tile_cells.value_or(0),
      [&](const RiskMapTile& t) {
        // Rank 0's k-th tile is tile k * ranks.
        receive_until(own * static_cast<std::size_t>(ranks));
        take(t);
        ++own;
      },
      "--tile-cells",
      [&](std::size_t, std::size_t total) {
        if (!bar)
          bar.emplace("risk map tiles", total, args.common);
        show();
      },
      filter);
  receive_until(tiled.tiles);
  bar.reset();
  args.common.stage("writing the maps");
  for (auto& w : writers)
    w->finish();
  writers.clear();
  RiskMap shell;  // the summary's fields, for the whole-map printers
  shell.geometry = tiled.geometry;
  shell.flight_altitude_m = tiled.flight_altitude_m;
  shell.summary = summary.summary();
  shell.seconds = tiled.seconds;
  nlohmann::json json = summary_json(shell, m, files);
  json["tile_cells"] = tiled.tile_cells;
  json["tiles"] = tiled.tiles;
  json["ranks"] = ranks;
  require_finite_json(json, "the risk map summary");
  outputs.commit();
  if (args.common.json) {
    print_json(json);
  } else if (!args.common.quiet) {
    print_table(shell, m, files);
    std::cout << "computed in " << tiled.tiles << " tiles of " << tiled.tile_cells << " x "
              << tiled.tile_cells << " cells on " << ranks << (ranks == 1 ? " rank" : " ranks")
              << " (no PNG maps: they need the whole map)\n";
  }
  return kOk;
}

int run_map(const MapArgs& args) {
  args.common.stage("loading the mission");
  // GeoTIFF and vector layers stay on disk until the map reads them, tile by tile or whole.
  MissionLoadOptions load;
  load.layers = LayerLoading::by_window;
  const Mission m = load_mission(args.mission_file, load);
  for (const std::string& w : m.warnings)
    std::cerr << "warning: " << w << "\n";
  const RiskMapOptions options = risk_map_options(m, args.common, args.cell_m);
  const fs::path dir(args.out_dir);
  check_outputs(args, m, dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw FileError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
  if (use_tiles(args, m, options))
    return run_tiled_map(args, m, options, dir);
  // The mission's layers as loaded, unless some were left on disk: then one window, the map.
  std::optional<Layers> read;
  if (m.has_unread_layers())
    read = LayerWindowReader(m, options.memory).read(whole_window(m.map_geometry()));
  const Layers& layers = read ? *read : m.layers;
  RiskMap map;
  {
    args.common.stage("computing the risk map");
    Progress bar("risk map", kMapEvents.size(), args.common);
    map = compute_risk_map(layers, m.vehicle, m.wind, m.failure_rates, options,
                           [&bar](std::size_t, std::size_t) { bar.advance(); });
  }
  require_finite_json(summary_json(map, m, {}), "the risk map summary");
  args.common.stage("writing the maps");
  OutputSet outputs(inputs_of(m, args.common));
  std::vector<fs::path> files = write_rasters(map, m, dir, outputs);
  if (!args.no_png) {
    for (fs::path& f : write_figures(map, m, layers, dir, args, outputs))
      files.push_back(std::move(f));
  }
  outputs.commit();
  if (args.common.json)
    print_json(summary_json(map, m, files));
  else if (!args.common.quiet)
    print_table(map, m, files);
  return kOk;
}

}  // namespace

void register_map_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* cmd = app.add_subcommand(
      "map",
      "Ground risk map of Primatesta et al. (001): per-event maps and the final map as GeoTIFF "
      "and PNG, with the min / max / mean summary of its Table 4 (exit 0 ok, 2 bad input)");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  cmd->add_option("--out", args->out_dir, "Folder for the maps (created if missing)")->required();
  add_number_option(
      *cmd, "--cell-m", args->cell_m,
      "Map cell side [m] (default: risk_map.cell_m of the mission, else the population cell)",
      Domain::positive)
      ->check(in_range(ranges::cell_m));
  add_whole_option(*cmd, "--tile-cells", args->tile_cells,
                   "Compute the map in tiles of N x N cells with halos as wide as the kernels "
                   "(default: whole, or tiles sized to the memory budget when the map does not "
                   "fit); the GeoTIFFs are written by tile and no PNG is drawn",
                   1, 1'000'000);
  cmd->add_flag("--no-png", args->no_png, "Write the GeoTIFFs only (no figures)");
  add_format_option(*cmd, args->format);
  add_whole_option(*cmd, "--png-size", args->png_pixels, "Longer side of the PNG maps [pixels]", 64,
                   8000)
      ->capture_default_str();
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Example:\n  mission-planner map missions/examples/city_center.yaml --out city-map\n"
      "  mission-planner map missions/examples/city_center.yaml --out coarse --cell-m 40 --json");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_map(*args); });
  });
}

}  // namespace riskplan::cli
