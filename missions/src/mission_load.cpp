// Reading and validating `riskplan-mission/1` files (missions/README.md lists every key).

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "layer_cells.hpp"
#include "mission_format.hpp"
#include "mission_settings.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/raster_io.hpp"
#include "riskplan/core/vector_io.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "vehicle_yaml.hpp"
#include "yaml_support.hpp"

namespace riskplan {
namespace {

namespace fs = std::filesystem;
using missions_detail::YamlValue;

// Numbers in messages: enough digits to recognise the value, not a full round-trip dump.
std::string num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string point_text(const Vec2& ne) {
  return "north " + num(ne.x()) + " m, east " + num(ne.y()) + " m";
}

// Runs `action`; a riskplan::Error it throws is re-thrown as InputError at `where`.
template <typename Action>
auto wrapped(const YamlValue& where, const std::string& context, Action&& action) {
  try {
    return action();
  } catch (const Error& e) {
    where.fail(context + e.what());
  }
}

// ---- format, reference, vehicle --------------------------------------------------------------

void check_format(const YamlValue& doc) {
  if (!doc.is_map())
    doc.fail("a mission file must be a mapping of keys, starting with format");
  const YamlValue format = doc.at("format");
  const std::string text = format.text();
  if (text != missions_detail::kMissionFormat) {
    format.fail("unsupported format '" + text + "'; this version reads '" +
                std::string(missions_detail::kMissionFormat) + "'");
  }
}

GeoPoint read_reference(const YamlValue& v) {
  v.expect_map({"lat_deg", "lon_deg", "alt_m"});
  GeoPoint p;
  p.lat_deg = v.at("lat_deg").number_in(-90.0, 90.0);
  p.lon_deg = v.at("lon_deg").number_in(-180.0, 180.0);
  if (auto alt = v.find("alt_m"))
    p.alt_m = alt->in(ranges::reference_alt_m);
  return p;
}

void read_vehicle_spec(const YamlValue& v, Mission& m) {
  if (v.is_scalar()) {
    const std::string name = v.text();
    m.vehicle = wrapped(v, "", [&] { return catalogue_vehicle(name); });
    m.vehicle_source = name;
    return;
  }
  if (v.is_map() && v.has("catalogue")) {
    v.expect_map({"catalogue", "override"});
    const YamlValue name_value = v.at("catalogue");
    const std::string name = name_value.text();
    m.vehicle = wrapped(name_value, "", [&] { return catalogue_vehicle(name); });
    m.vehicle_source = name;
    if (auto changes = v.find("override")) {
      missions_detail::read_vehicle_into(*changes, missions_detail::VehicleKeys::partial,
                                         m.vehicle);
      m.vehicle_source.clear();  // no longer the catalogue's vehicle
    }
    return;
  }
  m.vehicle = missions_detail::read_vehicle(v);
}

// ---- layers ----------------------------------------------------------------------------------

fs::path resolve(const fs::path& base_dir, const std::string& file) {
  return (base_dir / fs::path(file)).lexically_normal();
}

Grid<double> read_layer_raster(const YamlValue& file_value, const fs::path& path,
                               std::optional<double> fill) {
  if (!fs::is_regular_file(path)) {
    file_value.fail_file("layer file '" + file_value.text() + "' not found (looked for " +
                         path.string() + ")");
  }
  try {
    return read_raster(path, RasterReadOptions{fill});
  } catch (const Error& e) {
    file_value.fail_file("cannot read layer file '" + file_value.text() + "': " + e.what());
  }
}

std::vector<LocalPolygon> read_layer_vector(const YamlValue& file_value, const fs::path& path,
                                            const GeoFrame& frame,
                                            const std::optional<std::string>& value_field,
                                            const GridGeometry& map) {
  if (!fs::is_regular_file(path)) {
    file_value.fail_file("layer file '" + file_value.text() + "' not found (looked for " +
                         path.string() + ")");
  }
  try {
    return read_polygons(path, frame, value_field, map);
  } catch (const Error& e) {
    file_value.fail_file("cannot read layer file '" + file_value.text() + "': " + e.what());
  }
}

struct LayerRead {
  Grid<double> grid;      // empty when the cells are left unread (source.by_window)
  GridGeometry geometry;  // the layer's grid, read or not
  LayerSource source;
};

// Refuses the first cell outside the layer's range (so sums over the map stay finite), naming
// the file, the cell and its value.
void check_layer_values(const YamlValue& file_value, const LayerRead& layer) {
  if (auto message = missions_detail::first_cell_outside_range(layer.source.layer, layer.grid))
    file_value.fail_file("layer file '" + file_value.text() + "': " + *message);
}

// What every layer entry needs to know about the others.
struct LayerContext {
  const fs::path& base_dir;
  const GeoFrame& frame;
  bool crs_local = true;                 // layers.crs: local
  std::optional<YamlValue> grid;         // layers.grid, for a reprojected population
  const GridGeometry* target = nullptr;  // the population grid; null while reading it
  std::vector<std::string>* warnings = nullptr;
  bool by_window = false;  // LayerLoading::by_window
};

// Runs `action`; a riskplan::Error it throws is re-thrown as a FileError at the file entry.
template <typename Action>
auto on_file(const YamlValue& file_value, Action&& action) {
  try {
    return action();
  } catch (const Error& e) {
    file_value.fail_file("cannot read layer file '" + file_value.text() + "': " + e.what());
  }
}

// True when the raster is read in the mission frame as it is, false when it must be
// reprojected; refuses a file without a CRS unless layers.crs is local, and a file in another
// CRS when it is.
bool raster_is_local(const YamlValue& file_value, const fs::path& path, const LayerContext& ctx) {
  const auto declared = on_file(file_value, [&] { return raster_crs_wkt(path); });
  if (declared && same_crs(*declared, ctx.frame.proj_definition()))
    return true;
  if (declared && ctx.crs_local) {
    file_value.fail_file("layer file '" + file_value.text() +
                         "' declares a CRS other than the mission frame, but layers.crs is "
                         "local; remove 'crs: local' to reproject it onto the mission grid");
  }
  if (!declared && !ctx.crs_local) {
    file_value.fail_file("layer file '" + file_value.text() +
                         "' declares no CRS; give the file its CRS (GeoTIFF, or a .prj beside "
                         "an .asc), or set layers.crs: local if its coordinates are metres "
                         "east/north of the reference point");
  }
  return !declared;
}

// The mission grid of a reprojected population: layers.grid's bounds, or the largest grid
// inside the raster's footprint; cells of grid.cell_m, else the raster's own cell size.
GridGeometry population_grid(const YamlValue& file_value, const fs::path& path,
                             const LayerContext& ctx) {
  double cell_m = 0.0;
  if (ctx.grid) {
    const YamlValue& g = *ctx.grid;
    g.expect_map({"cell_m", "west_m", "south_m", "east_m", "north_m"});
    cell_m = g.positive_or("cell_m", 0.0);
    const bool bounds = g.has("west_m") || g.has("south_m") || g.has("east_m") || g.has("north_m");
    if (bounds) {
      GridGeometry geometry;
      geometry.cell_m = g.positive("cell_m");
      geometry.west_m = g.number("west_m");
      geometry.north_m = g.number("north_m");
      const auto count = [&](double lo, double hi, const char* key) {
        const double n = (hi - lo) / geometry.cell_m;
        // Bounds a millionth of a cell off a whole number of cells are rounding in the file.
        if (!(n >= 1.0) || std::abs(n - std::round(n)) > 1e-6) {
          g.at(key).fail("the grid must span a whole number (>= 1) of cells of " +
                         num(geometry.cell_m) + " m, got " + num(n));
        }
        return static_cast<std::size_t>(std::round(n));
      };
      geometry.cols = count(geometry.west_m, g.number("east_m"), "east_m");
      geometry.rows = count(g.number("south_m"), geometry.north_m, "north_m");
      return geometry;
    }
  }
  return on_file(file_value, [&] { return footprint_grid(path, ctx.frame, cell_m); });
}

ReprojectOptions reproject_options(const std::string& layer, const LayerSource& source) {
  ReprojectOptions options;
  options.nodata_fill = source.nodata_fill;
  if (layer == "population") {
    options.quantity = source.units == "people_per_cell" ? RasterQuantity::people_per_cell
                                                         : RasterQuantity::people_density;
    options.density_scale = source.units == "people_per_hectare" ? 1e-4 : 1.0;
  } else if (layer == "obstacles" || layer == "no_fly") {
    options.quantity = RasterQuantity::maximum;  // any part of a mission cell counts
  } else {
    options.quantity = RasterQuantity::average;
  }
  return options;
}

// A raster in another CRS warped onto the mission grid; the population comes back as density.
void read_reprojected(const YamlValue& file_value, const std::string& layer,
                      const LayerContext& ctx, LayerRead& out) {
  const fs::path& path = out.source.file;
  const GridGeometry target = ctx.target ? *ctx.target : population_grid(file_value, path, ctx);
  const ReprojectedRaster r = on_file(file_value, [&] {
    return read_raster_onto(path, ctx.frame, target, reproject_options(layer, out.source));
  });
  out.source.reprojected = true;
  out.grid = r.grid;
  out.geometry = r.grid.geometry();
  if (layer == "population") {
    out.grid = wrapped(file_value, "", [&] { return people_per_cell_to_density(r.grid); });
    out.source.source_people = r.source_people;
    out.source.people_outside_map = r.people_outside_map;
  }
}

// A no-fly or obstacle feature that covers no cell of the map, or all of it, is most likely a
// mistake (wrong CRS, wrong file, a whole-world polygon): say so, feature by feature.
void warn_about_coverage(const std::string& layer, const std::string& file,
                         const std::vector<LocalPolygon>& polygons, const GridGeometry& map,
                         std::vector<std::string>& warnings) {
  std::vector<std::pair<std::string, std::size_t>> cells;  // feature -> cells, in file order
  for (const LocalPolygon& polygon : polygons) {
    const std::size_t n = touched_cell_count(polygon, map);
    if (!cells.empty() && cells.back().first == polygon.feature)
      cells.back().second += n;  // another part of the same multipolygon
    else
      cells.emplace_back(polygon.feature, n);
  }
  for (const auto& [feature, n] : cells) {
    if (n == 0 || n >= map.size()) {
      warnings.push_back("layers." + layer + ": '" + file + "' " + feature + " covers " +
                         (n == 0 ? "no cell" : "every cell") + " of the map (" + map.describe() +
                         ")");
    }
  }
}

// layers.terrain's vertical_datum and geoid_file (LayerSource::vertical_datum).
void read_vertical_datum(const YamlValue& v, const fs::path& base_dir, LayerSource& source) {
  if (auto datum = v.find("vertical_datum")) {
    source.vertical_datum = datum->text();
    const auto& known = missions_detail::kVerticalDatums;
    if (std::find(known.begin(), known.end(), source.vertical_datum) == known.end()) {
      datum->fail("unknown vertical_datum '" + source.vertical_datum +
                  "'; allowed: reference (heights above the reference point), ellipsoid "
                  "(above WGS84), egm96 (above mean sea level, as most DEMs)");
    }
  }
  if (auto geoid = v.find("geoid_file")) {
    if (source.vertical_datum != "egm96")
      geoid->fail("applies only with vertical_datum: egm96");
    source.geoid_file = resolve(base_dir, geoid->text());
  }
}

// A terrain raster whose CRS names its heights' vertical CRS must agree with vertical_datum: a
// DEM declaring EGM96 heights read as heights above the reference point would sit tens of metres
// off. Other geoids (EGM2008, national datums) are read as EGM96 only when the entry says so.
void check_declared_height_datum(const YamlValue& v, const fs::path& path,
                                 const LayerSource& source) {
  const YamlValue file_value = v.at("file");
  const auto declared = on_file(file_value, [&] { return raster_crs_wkt(path); });
  if (!declared)
    return;
  const auto vertical = on_file(file_value, [&] { return vertical_crs_name(*declared); });
  if (!vertical || source.vertical_datum == "egm96")
    return;
  std::string lower = *vertical;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string where =
      v.has("vertical_datum") ? "vertical_datum " : "the default vertical_datum ";
  if (lower.find("egm96") != std::string::npos) {
    file_value.fail("'" + file_value.text() + "' declares heights above the EGM96 geoid ('" +
                    *vertical + "'), but " + where + "'" + source.vertical_datum +
                    "' reads them as another datum; set vertical_datum: egm96");
  }
  file_value.fail("'" + file_value.text() + "' declares heights in the vertical CRS '" + *vertical +
                  "', but " + where + "'" + source.vertical_datum +
                  "' reads them as another datum; riskplan converts heights above the EGM96 geoid "
                  "(vertical_datum: egm96; EGM2008 and most national datums differ from it by up "
                  "to a few metres) or the WGS84 ellipsoid");
}

// A terrain raster read whole: its heights as heights above the reference point.
void terrain_from_datum(const YamlValue& v, const GeoFrame& frame, LayerRead& layer) {
  if (layer.source.layer != "terrain" || layer.source.vertical_datum == "reference")
    return;
  std::optional<Geoid> geoid;
  try {
    geoid = missions_detail::terrain_geoid(layer.source);
  } catch (const Error& e) {
    (layer.source.geoid_file ? v.at("geoid_file") : v.at("vertical_datum")).fail_file(e.what());
  }
  wrapped(v.at("vertical_datum"), "", [&] {
    missions_detail::terrain_above_reference(layer.grid, layer.source, frame,
                                             geoid ? &*geoid : nullptr, layer.grid.geometry());
  });
}

// One layer entry: {file, units?, value_field?, nodata_fill?}. Rasters are read as they are or
// reprojected; vectors (obstacles, no_fly only) are rasterised onto the population grid.
LayerRead read_layer(const YamlValue& v, const std::string& layer, const LayerContext& ctx) {
  const bool population = layer == "population";
  const bool obstacles = layer == "obstacles";
  if (population) {
    v.expect_map({"file", "units", "nodata_fill"});
  } else if (obstacles) {
    v.expect_map({"file", "value_field", "nodata_fill"});
  } else if (layer == "terrain") {
    v.expect_map({"file", "nodata_fill", "vertical_datum", "geoid_file"});
  } else {
    v.expect_map({"file", "nodata_fill"});
  }
  const YamlValue file_value = v.at("file");
  LayerRead out;
  out.source.layer = layer;
  out.source.file = resolve(ctx.base_dir, file_value.text());
  if (auto fill = v.find("nodata_fill"))
    out.source.nodata_fill = fill->number();
  if (auto field = v.find("value_field"))
    out.source.value_field = field->text();
  if (layer == "terrain")
    read_vertical_datum(v, ctx.base_dir, out.source);
  if (population) {
    const YamlValue units = v.at("units");
    out.source.units = units.text();
    const auto& known = missions_detail::kPopulationUnits;
    if (std::find(known.begin(), known.end(), out.source.units) == known.end()) {
      units.fail("unknown population units '" + out.source.units +
                 "'; allowed: people_per_m2, people_per_hectare, people_per_cell");
    }
  }
  const fs::path& path = out.source.file;
  const bool vector_allowed = obstacles || layer == "no_fly";
  if (vector_allowed && missions_detail::is_vector_file(path)) {
    if (out.source.nodata_fill)
      v.at("nodata_fill").fail("applies to raster files only");
    if (obstacles && !out.source.value_field) {
      v.fail("vector obstacles ('" + file_value.text() +
             "') need value_field: the attribute holding the height in metres");
    }
    const auto polygons =
        read_layer_vector(file_value, path, ctx.frame, out.source.value_field, *ctx.target);
    warn_about_coverage(layer, file_value.text(), polygons, *ctx.target, *ctx.warnings);
    out.geometry = *ctx.target;
    if (ctx.by_window) {
      out.source.by_window = true;  // rasterised window by window (LayerWindowReader)
      return out;
    }
    out.grid = obstacles ? rasterize_max_value(polygons, *ctx.target)
                         : rasterize_mask(polygons, *ctx.target);
    return out;
  }
  if (!missions_detail::is_raster_file(path)) {
    file_value.fail_file("'" + file_value.text() + "': unsupported file type '" +
                         path.extension().string() + "'; rasters: .asc, .tif, .tiff, .csv" +
                         (vector_allowed ? "; vectors: .geojson, .json, .kml, .shp, .gpkg" : ""));
  }
  if (out.source.value_field)
    v.at("value_field").fail("applies to vector obstacle files only");
  if (!fs::is_regular_file(path)) {
    file_value.fail_file("layer file '" + file_value.text() + "' not found (looked for " +
                         path.string() + ")");
  }
  if (layer == "terrain")
    check_declared_height_datum(v, path, out.source);
  if (!raster_is_local(file_value, path, ctx)) {
    read_reprojected(file_value, layer, ctx, out);
    check_layer_values(file_value, out);
    terrain_from_datum(v, ctx.frame, out);
    return out;
  }
  if (ctx.by_window && missions_detail::readable_by_window(path)) {
    out.geometry = on_file(file_value, [&] { return read_raster_geometry(path); });
    out.source.by_window = true;  // cells read and checked window by window (LayerWindowReader)
    return out;
  }
  out.grid = read_layer_raster(file_value, path, out.source.nodata_fill);
  if (population)
    out.grid = missions_detail::to_density(out.grid, out.source.units);
  out.geometry = out.grid.geometry();
  check_layer_values(file_value, out);
  terrain_from_datum(v, ctx.frame, out);
  return out;
}

void check_same_grid(const YamlValue& v, const LayerRead& layer, const LayerRead& population) {
  if (layer.geometry.same_as(population.geometry))
    return;
  v.fail("the grid of layers." + layer.source.layer + " (" + layer.source.file.string() + ": " +
         layer.geometry.describe() + ") does not match the grid of layers.population (" +
         population.source.file.string() + ": " + population.geometry.describe() +
         "); every raster layer must be on the population grid");
}

void read_layers(const YamlValue& v, const fs::path& base_dir, LayerLoading loading, Mission& m) {
  v.expect_map({"crs", "grid", "population", "sheltering", "obstacles", "terrain", "no_fly"});
  LayerContext ctx{base_dir,
                   m.frame,
                   false,
                   std::nullopt,
                   nullptr,
                   &m.warnings,
                   loading == LayerLoading::by_window};
  ctx.crs_local = false;
  if (auto crs = v.find("crs")) {
    if (crs->text() != "local") {
      crs->fail("unsupported crs '" + crs->text() +
                "'; 'local' reads rasters without a CRS as metres east/north of the reference "
                "point; leave crs out to read every raster in the CRS its file declares");
    }
    ctx.crs_local = true;
  }
  m.layers_crs_local = ctx.crs_local;
  ctx.grid = v.find("grid");
  const LayerRead population = read_layer(v.at("population"), "population", ctx);
  if (ctx.grid && !population.source.reprojected) {
    ctx.grid->fail(
        "applies only when the population raster is reprojected (it declares a CRS "
        "other than the mission frame); a local population raster is the grid");
  }
  m.layers.population_ppm2 = population.grid;
  if (population.source.by_window)
    m.unread_map_geometry = population.geometry;
  m.layer_sources = {population.source};
  const GridGeometry& geometry = population.geometry;
  ctx.target = &geometry;
  for (const std::string_view name : missions_detail::kLayerNames) {
    const auto entry = v.find(name);
    if (name == "population" || !entry)
      continue;
    LayerRead layer = read_layer(*entry, std::string(name), ctx);
    check_same_grid(*entry, layer, population);
    if (!layer.source.by_window)  // unread layers are read by LayerWindowReader
      missions_detail::layer_slot(m.layers, layer.source.layer) = std::move(layer.grid);
    m.layer_sources.push_back(std::move(layer.source));
  }
  // Unread layers are validated window by window (LayerWindowReader::read).
  if (!m.has_unread_layers())
    wrapped(v, "", [&] { m.layers.validate(); });
}

// ---- wind, rates, poses, limits --------------------------------------------------------------

Wind read_wind(const YamlValue& v) {
  v.expect_map({"from_deg", "from_std_deg", "speed_mps", "speed_std_mps"});
  Wind w;
  w.from_rad = deg_to_rad(v.at("from_deg").number_in(0.0, 360.0));
  if (auto s = v.find("from_std_deg"))
    w.from_std_rad = deg_to_rad(s->number_in(0.0, 180.0));
  w.speed_mps = v.at("speed_mps").in(ranges::wind_speed_mps);
  w.speed_std_mps = v.in_or("speed_std_mps", ranges::wind_speed_std_mps, 0.0);
  wrapped(v, "", [&] { w.validate(); });
  return w;
}

FailureRates read_failure_rates(const YamlValue& v) {
  v.expect_map({"ballistic", "glide", "parachute", "flyaway"});
  FailureRates r;
  r.ballistic_per_h = v.at("ballistic").in(ranges::failure_rate_per_h);
  r.glide_per_h = v.at("glide").in(ranges::failure_rate_per_h);
  r.parachute_per_h = v.at("parachute").in(ranges::failure_rate_per_h);
  r.flyaway_per_h = v.at("flyaway").in(ranges::failure_rate_per_h);
  return r;
}

// A position given as north_m/east_m or lat_deg/lon_deg, plus altitude_m (height above the
// reference point, h = -z). Latitude/longitude give the horizontal position only.
Vec3 read_position(const YamlValue& v, const GeoFrame& frame) {
  const bool local = v.has("north_m") || v.has("east_m");
  const bool geo = v.has("lat_deg") || v.has("lon_deg");
  if (local && geo)
    v.fail("give north_m/east_m or lat_deg/lon_deg, not both");
  if (!local && !geo)
    v.fail("missing the position: give north_m and east_m, or lat_deg and lon_deg");
  const double altitude_m = v.at("altitude_m").in(ranges::altitude_m);
  if (local)
    return Vec3(v.at("north_m").in(ranges::position_m), v.at("east_m").in(ranges::position_m),
                -altitude_m);
  const double lat = v.at("lat_deg").number_in(-90.0, 90.0);
  const double lon = v.at("lon_deg").number_in(-180.0, 180.0);
  const Vec3 ned = frame.to_ned({lat, lon, frame.reference().alt_m + altitude_m});
  return Vec3(ned.x(), ned.y(), -altitude_m);
}

Pose read_pose(const YamlValue& v, const GeoFrame& frame) {
  v.expect_map({"north_m", "east_m", "lat_deg", "lon_deg", "altitude_m", "heading_deg"});
  Pose pose;
  pose.position_ned_m = read_position(v, frame);
  pose.heading_rad = deg_to_rad(v.at("heading_deg").number_in(-360.0, 360.0));
  return pose;
}

GoalSpec read_goal(const YamlValue& v, const GeoFrame& frame) {
  v.expect_map({"north_m", "east_m", "lat_deg", "lon_deg", "altitude_m", "heading_deg",
                "position_tolerance_m", "heading_tolerance_deg", "altitude_tolerance_m"});
  GoalSpec goal;
  goal.pose.position_ned_m = read_position(v, frame);
  if (v.has("heading_deg") != v.has("heading_tolerance_deg")) {
    v.fail("give heading_deg and heading_tolerance_deg together, or neither for any heading");
  }
  if (v.has("heading_deg")) {
    goal.pose.heading_rad = deg_to_rad(v.at("heading_deg").number_in(-360.0, 360.0));
    goal.heading_tolerance_rad =
        deg_to_rad(v.at("heading_tolerance_deg").in(ranges::heading_tolerance_deg));
  }
  goal.position_tolerance_m =
      v.in_or("position_tolerance_m", ranges::tolerance_m, goal.position_tolerance_m);
  goal.altitude_tolerance_m =
      v.in_or("altitude_tolerance_m", ranges::tolerance_m, goal.altitude_tolerance_m);
  return goal;
}

AltitudeLimits read_altitude_limits(const YamlValue& v) {
  v.expect_map({"min_agl_m", "max_agl_m"});
  AltitudeLimits limits;
  limits.min_agl_m = v.in_or("min_agl_m", ranges::agl_m, limits.min_agl_m);
  limits.max_agl_m = v.in_or("max_agl_m", ranges::agl_m, limits.max_agl_m);
  if (limits.max_agl_m <= limits.min_agl_m) {
    v.fail("max_agl_m (" + num(limits.max_agl_m) + ") must be above min_agl_m (" +
           num(limits.min_agl_m) + ")");
  }
  return limits;
}

// ---- checks of positions and trajectories against the map ------------------------------------

std::string map_text(const Mission& m) {
  const GridGeometry& g = m.map_geometry();
  return "the map covers north " + num(g.south_m()) + ".." + num(g.north_m) + " m, east " +
         num(g.west_m) + ".." + num(g.east_m()) + " m";
}

// Terrain heights for the checks of positions against the altitude limits: the terrain layer's
// cells as loaded, or, when they were left unread (LayerLoading::by_window), blocks of
// kBlockCells x kBlockCells cells read as the checks reach them, so that a route across a region
// reads the blocks along it rather than the whole layer.
class TerrainLookup {
 public:
  explicit TerrainLookup(const Mission& m) : m_(m) {
    for (const LayerSource& s : m.layer_sources) {
      if (s.layer == "terrain" && s.by_window)
        unread_ = &s;
    }
  }

  // As Layers::terrain_at: std::nullopt outside the map, 0 without a terrain layer.
  std::optional<double> at(const Vec2& ne) {
    if (!unread_)
      return m_.layers.terrain_at(ne);
    const GridGeometry& g = m_.map_geometry();
    const auto cell = g.cell_of(ne);
    if (!cell)
      return std::nullopt;
    const std::pair key{cell->row / kBlockCells, cell->col / kBlockCells};
    auto it = blocks_.find(key);
    if (it == blocks_.end()) {
      const RasterWindow w{key.first * kBlockCells, key.second * kBlockCells,
                           std::min(kBlockCells, g.rows - key.first * kBlockCells),
                           std::min(kBlockCells, g.cols - key.second * kBlockCells)};
      Grid<double> block = missions_detail::read_layer_window(*unread_, w);
      if (unread_->vertical_datum == "egm96" && !geoid_)
        geoid_ = missions_detail::terrain_geoid(*unread_);
      missions_detail::terrain_above_reference(block, *unread_, m_.frame,
                                               geoid_ ? &*geoid_ : nullptr, g, w.row, w.col);
      it = blocks_.emplace(key, std::move(block)).first;
    }
    return it->second(cell->row % kBlockCells, cell->col % kBlockCells);
  }

 private:
  static constexpr std::size_t kBlockCells = 256;
  const Mission& m_;
  const LayerSource* unread_ = nullptr;
  std::optional<Geoid> geoid_;  // read with the first block of terrain above the geoid
  std::map<std::pair<std::size_t, std::size_t>, Grid<double>> blocks_;
};

// Refuses a point outside the map or outside the altitude limits above its terrain.
void check_point(const YamlValue& v, const Mission& m, const Vec3& ned, const std::string& what) {
  const Vec2 ne = ned.head<2>();
  if (!m.map_geometry().contains(ne)) {
    v.fail(what + " (" + point_text(ne) + ") is outside the map; " + map_text(m));
  }
  const double agl = -ned.z() - TerrainLookup(m).at(ne).value_or(0.0);
  if (agl < m.altitude_limits.min_agl_m || agl > m.altitude_limits.max_agl_m) {
    v.fail(what + " is " + num(agl) + " m above ground (" + point_text(ne) +
           "), outside altitude_limits [" + num(m.altitude_limits.min_agl_m) + ", " +
           num(m.altitude_limits.max_agl_m) + "] m");
  }
}

// The first time in (ok_s, bad_s] at which `ok` turns false, to a microsecond, given that it
// holds at ok_s and not at bad_s.
template <typename Predicate>
double crossing_time(const Trajectory& t, double ok_s, double bad_s, Predicate&& ok) {
  for (int i = 0; i < 60 && bad_s - ok_s > 1e-6; ++i) {
    const double mid = 0.5 * (ok_s + bad_s);
    (ok(t.state_at(mid)) ? ok_s : bad_s) = mid;
  }
  return bad_s;
}

// The states checked: every primitive start and end, and points a quarter cell apart on the
// ground track, so no excursion longer than a quarter cell can be missed.
std::vector<State> check_states(const Trajectory& t, double cell_m) {
  std::vector<State> states = t.sample_by_distance(cell_m / 4.0);
  for (std::size_t k = 0; k <= t.size(); ++k)
    states.push_back(t.primitive_start(k));
  std::sort(states.begin(), states.end(),
            [](const State& a, const State& b) { return a.time_s < b.time_s; });
  return states;
}

const YamlValue& primitive_node(const YamlValue& trajectory_node,
                                const std::vector<YamlValue>& primitive_nodes, std::size_t k) {
  return k < primitive_nodes.size() ? primitive_nodes[k] : trajectory_node;
}

void check_trajectory(const YamlValue& v, const std::vector<YamlValue>& primitive_nodes,
                      const Mission& m, const NamedTrajectory& named, bool require_feasible) {
  const Trajectory& t = named.trajectory;
  const GridGeometry& g = m.map_geometry();
  const AltitudeLimits& limits = m.altitude_limits;
  TerrainLookup terrain(m);
  const std::string label = "trajectory '" + named.name + "'";
  const auto on_map = [&](const State& s) { return g.contains(s.position_ne()); };
  const auto agl = [&](const State& s) {
    return s.altitude_m() - terrain.at(s.position_ne()).value_or(0.0);
  };
  const auto in_limits = [&](const State& s) {
    return on_map(s) && agl(s) >= limits.min_agl_m && agl(s) <= limits.max_agl_m;
  };
  const auto where = [&](const State& s) {
    return " at t = " + num(s.time_s) + " s (" + point_text(s.position_ne()) + ", primitive " +
           std::to_string(s.primitive_index) + ")";
  };
  double last_ok_s = 0.0;
  // A route too long for a check every quarter cell is refused naming it, the cell and length.
  const std::vector<State> states = wrapped(v, "", [&] {
    try {
      return check_states(t, g.cell_m);
    } catch (const InputError& e) {
      throw InputError(label + " (" + num(t.primitive_start(t.size()).distance_m) +
                       " m long) is too long to check every quarter cell of the " + num(g.cell_m) +
                       " m map: " + e.what());
    }
  });
  for (const State& s : states) {
    if (!on_map(s) && s.time_s == 0.0) {
      v.fail(label + " starts outside the map (" + point_text(s.position_ne()) + "); " +
             map_text(m));
    }
    if (!on_map(s)) {
      const State at = t.state_at(crossing_time(t, last_ok_s, s.time_s, on_map));
      primitive_node(v, primitive_nodes, at.primitive_index)
          .fail(label + " leaves the map" + where(at) + "; " + map_text(m));
    }
    if (require_feasible && !in_limits(s)) {
      const State at =
          s.time_s == 0.0 ? s : t.state_at(crossing_time(t, last_ok_s, s.time_s, in_limits));
      primitive_node(v, primitive_nodes, at.primitive_index)
          .fail(label + " leaves altitude_limits [" + num(limits.min_agl_m) + ", " +
                num(limits.max_agl_m) + "] m above ground" + where(at) + ", where it is " +
                num(agl(at)) + " m above ground");
    }
    last_ok_s = s.time_s;
  }
  if (!require_feasible)
    return;
  const auto feasibility = check_feasibility(t, m.vehicle, m.reference.alt_m);
  for (std::size_t k = 0; k < feasibility.size(); ++k) {
    if (feasibility[k].feasible)
      continue;
    const Primitive& p = t.primitives()[k];
    primitive_node(v, primitive_nodes, k)
        .fail(label + " primitive " + std::to_string(k) + " (airspeed " + num(p.airspeed_mps) +
              " m/s, climb " + num(p.climb_rate_mps) + " m/s, turn " +
              num(rad_to_deg(p.turn_rate_radps)) + " deg/s, " + num(p.duration_s) +
              " s) cannot be flown by '" + m.vehicle.name + "': " + feasibility[k].reason);
  }
}

// ---- trajectories ----------------------------------------------------------------------------

Primitive read_primitive(const YamlValue& v) {
  v.expect_map({"airspeed_mps", "climb_rate_mps", "turn_rate_deg_s", "duration_s"});
  Primitive p;
  p.airspeed_mps = v.at("airspeed_mps").in(ranges::speed_or_zero_mps);
  if (auto climb = v.find("climb_rate_mps"))
    p.climb_rate_mps = climb->in(ranges::vertical_speed_mps);
  if (auto turn = v.find("turn_rate_deg_s"))
    p.turn_rate_radps = deg_to_rad(turn->in(ranges::turn_rate_deg_s));
  p.duration_s = v.at("duration_s").in(ranges::duration_s);
  wrapped(v, "", [&] { p.validate("primitive"); });
  return p;
}

void read_primitive_route(const YamlValue& v, const Mission& m, NamedTrajectory& t,
                          std::vector<YamlValue>& nodes) {
  for (const char* key : {"airspeed_mps", "turn_rate_deg_s"}) {
    if (auto extra = v.find(key)) {
      extra->fail("applies to waypoint routes only; each primitive has its own");
    }
  }
  const Pose start = v.has("start") ? read_pose(v.at("start"), m.frame) : m.start;
  nodes = v.at("primitives").items(true);
  std::vector<Primitive> primitives;
  for (const YamlValue& node : nodes)
    primitives.push_back(read_primitive(node));
  t.trajectory = wrapped(v, "", [&] { return Trajectory(start, std::move(primitives)); });
  t.source = "primitives";
}

void read_waypoint_route(const YamlValue& v, const Mission& m, NamedTrajectory& t) {
  if (auto start = v.find("start")) {
    start->fail("a waypoint route starts at its first waypoint; remove 'start'");
  }
  const YamlValue list = v.at("waypoints");
  for (const YamlValue& node : list.items(true)) {
    node.expect_map({"north_m", "east_m", "lat_deg", "lon_deg", "altitude_m"});
    t.waypoints_ned_m.push_back(read_position(node, m.frame));
  }
  t.waypoint_options.airspeed_mps = v.at("airspeed_mps").in(ranges::speed_mps);
  if (auto turn = v.find("turn_rate_deg_s")) {
    t.waypoint_options.turn_rate_radps =
        deg_to_rad(turn->in({0.0, ranges::turn_rate_deg_s.hi, "deg/s", true}));
  }
  t.trajectory = wrapped(
      list, "", [&] { return trajectory_from_waypoints(t.waypoints_ned_m, t.waypoint_options); });
  t.source = "waypoints";
}

NamedTrajectory read_trajectory(const YamlValue& v, const Mission& m,
                                const MissionLoadOptions& options) {
  v.expect_map({"name", "start", "primitives", "waypoints", "airspeed_mps", "turn_rate_deg_s"});
  NamedTrajectory t;
  t.name = v.text("name");
  if (t.name.empty())
    v.at("name").fail("the trajectory name must not be empty");
  if (v.has("primitives") == v.has("waypoints")) {
    v.fail("trajectory '" + t.name + "' needs exactly one of 'primitives' or 'waypoints'");
  }
  std::vector<YamlValue> primitive_nodes;
  if (v.has("primitives")) {
    read_primitive_route(v, m, t, primitive_nodes);
  } else {
    read_waypoint_route(v, m, t);
  }
  check_trajectory(v, primitive_nodes, m, t, options.require_feasible);
  return t;
}

void read_trajectories(const YamlValue& v, Mission& m, const MissionLoadOptions& options) {
  for (const YamlValue& node : v.items(false)) {
    NamedTrajectory t = read_trajectory(node, m, options);
    if (m.find_trajectory(t.name) != nullptr) {
      node.at("name").fail("duplicate trajectory name '" + t.name + "'");
    }
    m.trajectories.push_back(std::move(t));
  }
}

// The flight before the start: a primitive route of its own start that ends at the mission's
// start. The save writes exact numbers, but the end is integrated from the primitives while the
// start was the state at the re-plan's time: they differ by rounding (1e-9 m), far under 1 mm.
Trajectory read_flown_before(const YamlValue& v, const Mission& m) {
  v.expect_map({"start", "primitives"});
  (void)v.at("start");  // the flown part began elsewhere: its start is required
  NamedTrajectory t;
  t.name = "flown_before";
  std::vector<YamlValue> nodes;
  read_primitive_route(v, m, t, nodes);
  check_trajectory(v, nodes, m, t, false);  // it was flown: only its place on the map matters
  const State end = t.trajectory.end();
  constexpr double kSamePlace_m = 1e-3;
  constexpr double kSameHeading_rad = 1e-6;
  const double gap_m = (end.position_ned_m - m.start.position_ned_m).norm();
  const double turn_rad = std::abs(wrap_pi(end.heading_rad - m.start.heading_rad));
  if (!(gap_m <= kSamePlace_m && turn_rad <= kSameHeading_rad)) {
    v.fail("must end where the mission starts: it ends " + num(gap_m) +
           " m from the start, heading " + num(rad_to_deg(end.heading_rad)) +
           " deg against the start's " + num(rad_to_deg(m.start.heading_rad)) + " deg");
  }
  return std::move(t.trajectory);
}

// ---- the document ----------------------------------------------------------------------------

void read_document(const YamlValue& doc, const fs::path& base_dir,
                   const MissionLoadOptions& options, Mission& m) {
  check_format(doc);
  doc.expect_map({"format", "name", "reference", "vehicle", "layers", "wind", "failure_rates_per_h",
                  "start", "goal", "altitude_limits", "seed", "trajectories", "risk_map",
                  "planning", "memory", "flown_before"});
  m.name = doc.text("name");
  m.reference = read_reference(doc.at("reference"));
  m.frame = GeoFrame(m.reference);
  read_vehicle_spec(doc.at("vehicle"), m);
  read_layers(doc.at("layers"), base_dir, options.layers, m);
  m.wind = read_wind(doc.at("wind"));
  m.failure_rates = read_failure_rates(doc.at("failure_rates_per_h"));
  if (auto limits = doc.find("altitude_limits"))
    m.altitude_limits = read_altitude_limits(*limits);
  if (auto seed = doc.find("seed"))
    m.seed = seed->unsigned_integer();
  if (auto memory = doc.find("memory")) {
    memory->expect_map({"max_gb"});
    m.max_memory_gb = memory->at("max_gb").in(ranges::memory_gb);
  }
  if (auto risk_map = doc.find("risk_map"))
    m.risk_map = missions_detail::read_risk_map(*risk_map);
  if (auto planning = doc.find("planning"))
    m.planning = missions_detail::read_planning(*planning);
  const YamlValue start = doc.at("start");
  m.start = read_pose(start, m.frame);
  check_point(start, m, m.start.position_ned_m, "start");
  if (auto goal = doc.find("goal")) {
    m.goal = read_goal(*goal, m.frame);
    check_point(*goal, m, m.goal->pose.position_ned_m, "goal");
  }
  if (auto trajectories = doc.find("trajectories"))
    read_trajectories(*trajectories, m, options);
  if (auto flown = doc.find("flown_before"))
    m.flown_before = read_flown_before(*flown, m);
}

}  // namespace

Mission parse_mission(const std::string& yaml_text, const fs::path& base_dir,
                      const std::string& display_name, const MissionLoadOptions& options) {
  const YamlValue doc(missions_detail::parse_yaml_text(yaml_text, display_name), display_name);
  Mission mission;
  read_document(doc, fs::absolute(base_dir).lexically_normal(), options, mission);
  return mission;
}

Mission load_mission(const fs::path& file, const MissionLoadOptions& options) {
  std::string text;
  try {
    text = read_regular_file(file, kMaxMissionFileBytes);
  } catch (const FileError& e) {
    throw FileError(std::string("the mission file: ") + e.what());
  }
  const fs::path absolute = fs::absolute(file).lexically_normal();
  Mission mission = parse_mission(text, absolute.parent_path(), file.string(), options);
  mission.file = absolute;
  return mission;
}

}  // namespace riskplan
