#pragma once
// Importers of waypoint routes: QGroundControl .plan, MAVLink `QGC WPL 110` and a GeoJSON
// LineString, each giving WGS84 waypoints that become a mission's `waypoints` trajectory.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/geo_frame.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan::exchange {

/// A route read from a file.
struct ImportedRoute {
  /// Waypoints in order: latitude, longitude [deg] and altitude [m] on the files' datum (see
  /// export.hpp: relative heights are added to the home altitude).
  std::vector<GeoPoint> waypoints;
  /// The first speed the file sets (MAV_CMD_DO_CHANGE_SPEED, else .plan cruiseSpeed) [m/s].
  std::optional<double> airspeed_mps;
  /// Items that carry no waypoint and were not used (e.g. camera or jump commands), so that
  /// callers can say so; speed changes after the first are counted here too.
  std::size_t ignored_items = 0;
};

/// Parses a QGroundControl .plan text. Mission items MAV_CMD_NAV_WAYPOINT (16), NAV_TAKEOFF (22,
/// when it has a position) and NAV_LAND (21) become waypoints, in frames GLOBAL (0, 5) or
/// GLOBAL_RELATIVE_ALT (3, 6, over plannedHomePosition's altitude). Throws FileError naming
/// `display_name`, the line for invalid JSON and the key (e.g. "mission.items[2].params[4]") for
/// a missing key, wrong type, wrong fileType, a ComplexItem, another frame, a coordinate out of
/// range or fewer than two waypoints.
ImportedRoute parse_qgc_plan(const std::string& text, const std::string& display_name);

/// Parses a `QGC WPL 110` text (line 1 the header, line 2 item 0 = home, tab or space
/// separated). Same items and frames as parse_qgc_plan. Throws FileError naming `display_name`
/// and the line for a wrong header, a wrong field count, a field that is not a number, another
/// frame or a coordinate out of range, or fewer than two waypoints.
ImportedRoute parse_qgc_wpl(const std::string& text, const std::string& display_name);

/// Parses GeoJSON holding a LineString: a bare geometry, a Feature, or a FeatureCollection whose
/// feature with properties.kind "route" (as to_geojson writes) or else whose only LineString is
/// used. Positions are [lon, lat, alt]. Throws FileError naming `display_name` and the key for
/// invalid JSON (with the line), no or several candidate LineStrings, a position without
/// altitude, a non-number or out-of-range coordinate, or fewer than two positions.
ImportedRoute parse_geojson_route(const std::string& text, const std::string& display_name);

/// Reads a route file, choosing the parser by content: a JSON object with "fileType" is a .plan,
/// another JSON value GeoJSON, a first line starting "QGC WPL" the text format. Throws FileError
/// naming the file when it cannot be read or is none of these, and as the parsers.
ImportedRoute read_route(const std::filesystem::path& file);

/// A mission trajectory of source "waypoints" through the route (converted with `frame`:
/// altitude_m = -z of the local position), flown with `options`. Throws InputError naming the
/// trajectory and the waypoint when trajectory_from_waypoints refuses the route (coinciding
/// points, a reversal, a leg too short for its arcs).
NamedTrajectory route_to_trajectory(const ImportedRoute& route, const GeoFrame& frame,
                                    const std::string& name, const WaypointOptions& options);

}  // namespace riskplan::exchange
