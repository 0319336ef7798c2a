// Choosing a route reader by content, the item rules shared by the QGroundControl readers, and
// the conversion of a route into a mission trajectory.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "exchange_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace detail {

namespace {

AltitudeDatum datum_of_frame(int frame, const std::string& where) {
  switch (frame) {
    case kFrameGlobal:
    case kFrameGlobalInt:
      return AltitudeDatum::amsl;
    case kFrameRelative:
    case kFrameRelativeInt:
      return AltitudeDatum::home;
    case kFrameTerrain:
    case kFrameTerrainInt:
      return AltitudeDatum::terrain;
    default:
      throw FileError(where + ": frame " + std::to_string(frame) +
                      " is not supported (expected 0 or 5: AMSL, 3 or 6: relative to home, 10 or "
                      "11: above terrain)");
  }
}

ImportedWaypoint item_position(int frame, const std::array<double, 7>& p,
                               const std::string& where) {
  const AltitudeDatum datum = datum_of_frame(frame, where);
  if (!std::isfinite(p[4]) || std::abs(p[4]) > 90.0)
    throw FileError(where + ": latitude (param 5) must be in [-90, 90], got " + format_exact(p[4]));
  if (!std::isfinite(p[5]) || p[5] < -180.0 || p[5] >= 360.0)
    throw FileError(where + ": longitude (param 6) must be in [-180, 360), got " +
                    format_exact(p[5]));
  if (!std::isfinite(p[6]))
    throw FileError(where + ": altitude (param 7) must be finite, got " + format_exact(p[6]));
  return {p[4], p[5], p[6], datum, where};
}

}  // namespace

void import_item(ImportedRoute& route, int command, int frame, const std::array<double, 7>& params,
                 const std::string& where) {
  const bool positional = command == kCmdWaypoint || command == kCmdLand || command == kCmdTakeoff;
  // A takeoff without a position (multirotors take off where they stand) adds no waypoint.
  const bool no_position =
      std::isnan(params[4]) || std::isnan(params[5]) || (params[4] == 0.0 && params[5] == 0.0);
  if (positional && !(command == kCmdTakeoff && no_position)) {
    route.waypoints.push_back(item_position(frame, params, where));
    return;
  }
  if (command == kCmdChangeSpeed && !route.airspeed_mps) {
    if (!std::isfinite(params[1]) || params[1] <= 0.0)
      throw FileError(where + ": speed (param 2) must be > 0, got " + format_exact(params[1]));
    route.airspeed_mps = params[1];
    return;
  }
  ++route.ignored_items;
}

void require_route(const ImportedRoute& route, const std::string& display_name) {
  if (route.waypoints.size() < 2) {
    throw FileError(display_name + ": a route needs at least two waypoints, found " +
                    std::to_string(route.waypoints.size()));
  }
}

}  // namespace detail

ImportedRoute read_route(const std::filesystem::path& file) {
  // 64 MiB is far more than any waypoint mission (a .plan item is about 300 bytes).
  const std::string text = read_regular_file(file, std::uint64_t{64} << 20);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const std::string name = file.string();
  if (first != std::string::npos && (text[first] == '{' || text[first] == '[')) {
    const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
    if (!doc.is_discarded() && doc.is_object() && doc.contains("fileType"))
      return parse_qgc_plan(text, name);
    return parse_geojson_route(text, name);
  }
  if (text.compare(first == std::string::npos ? 0 : first, 7, "QGC WPL") == 0)
    return parse_qgc_wpl(text, name);
  throw FileError(name +
                  ":1: not a route file (expected a QGroundControl .plan, GeoJSON or a "
                  "'QGC WPL 110' text mission)");
}

bool needs_geoid(const ImportedRoute& route) {
  return std::any_of(route.waypoints.begin(), route.waypoints.end(), [](const auto& w) {
    return w.datum == AltitudeDatum::amsl || w.datum == AltitudeDatum::home;
  });
}

namespace {

double ellipsoidal_height(const ImportedWaypoint& w, const ImportedRoute& route,
                          const RouteDatum& datum) {
  if ((w.datum == AltitudeDatum::amsl || w.datum == AltitudeDatum::home) && !datum.geoid)
    throw InputError(w.where + ": an altitude above mean sea level needs the EGM96 geoid");
  switch (w.datum) {
    case AltitudeDatum::ellipsoid:
      return w.alt_m;
    case AltitudeDatum::amsl:
      return datum.geoid->ellipsoidal_m(w.lat_deg, w.lon_deg, w.alt_m);
    case AltitudeDatum::home: {
      if (!route.home_amsl)
        throw InputError(w.where +
                         ": a height relative to home needs the file's home altitude "
                         "(AMSL), which it does not give");
      const GeoPoint& h = *route.home_amsl;
      return datum.geoid->ellipsoidal_m(h.lat_deg, h.lon_deg, h.alt_m) + w.alt_m;
    }
    case AltitudeDatum::terrain: {
      double ground = 0.0;
      if (datum.terrain_height_m) {
        const Vec3 ne = datum.frame.to_ned({w.lat_deg, w.lon_deg, 0.0});
        const auto cell = datum.terrain_height_m->geometry().cell_of(ne.head<2>());
        if (!cell)
          throw InputError(w.where + ": the terrain-relative waypoint is off the terrain layer");
        ground = (*datum.terrain_height_m)(cell->row, cell->col);
      }
      return datum.frame.reference().alt_m + ground + w.alt_m;
    }
  }
  return w.alt_m;
}

}  // namespace

std::vector<Vec3> route_ned(const ImportedRoute& route, const RouteDatum& datum) {
  std::vector<Vec3> out;
  for (const ImportedWaypoint& w : route.waypoints)
    out.push_back(datum.frame.to_ned({w.lat_deg, w.lon_deg, ellipsoidal_height(w, route, datum)}));
  return out;
}

NamedTrajectory route_to_trajectory(const ImportedRoute& route, const RouteDatum& datum,
                                    const std::string& name, const WaypointOptions& options) {
  NamedTrajectory out;
  out.name = name;
  out.source = "waypoints";
  out.waypoint_options = options;
  out.waypoints_ned_m = route_ned(route, datum);
  try {
    out.trajectory = trajectory_from_waypoints(out.waypoints_ned_m, options);
  } catch (const InputError& e) {
    throw InputError("trajectory '" + name + "': " + e.what());
  }
  return out;
}

}  // namespace riskplan::exchange
