#pragma once
// Importers of waypoint routes: QGroundControl .plan, MAVLink `QGC WPL 110` and a GeoJSON
// LineString, each giving WGS84 waypoints that become a mission's `waypoints` trajectory.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/geoid.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan::exchange {

/// What an imported altitude is measured from, as the file declares it.
enum class AltitudeDatum {
  ellipsoid,  ///< above the WGS84 ellipsoid (GeoJSON, RFC 7946)
  amsl,       ///< above mean sea level (MAV_FRAME_GLOBAL 0 / GLOBAL_INT 5)
  home,       ///< above the file's home (MAV_FRAME_GLOBAL_RELATIVE_ALT 3 / _INT 6)
  terrain,    ///< above the terrain (MAV_FRAME_GLOBAL_TERRAIN_ALT 10 / _INT 11)
};

/// A waypoint as the file gives it.
struct ImportedWaypoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;  ///< above `datum` [m]
  AltitudeDatum datum = AltitudeDatum::ellipsoid;
  std::string where;  ///< the item in messages ("<file>: mission.items[3]")
};

/// A route read from a file.
struct ImportedRoute {
  std::vector<ImportedWaypoint> waypoints;  ///< in order
  /// The file's home (QGroundControl formats): latitude, longitude and altitude AMSL.
  std::optional<GeoPoint> home_amsl;
  /// The first speed the file sets (MAV_CMD_DO_CHANGE_SPEED, else .plan cruiseSpeed) [m/s].
  std::optional<double> airspeed_mps;
  /// Items that carry no waypoint and were not used (e.g. camera or jump commands), so that
  /// callers can say so; speed changes after the first are counted here too.
  std::size_t ignored_items = 0;
};

/// What turns a file's altitudes into the mission frame.
struct RouteDatum {
  GeoFrame frame;
  /// EGM96 for AMSL and home-relative altitudes (home is AMSL); may be null otherwise.
  std::shared_ptr<const Geoid> geoid;
  /// Terrain above the reference [m] for terrain-relative altitudes; absent: flat ground at the
  /// reference height.
  std::optional<Grid<double>> terrain_height_m;
};

/// True when some waypoint's datum needs the geoid (amsl or home).
bool needs_geoid(const ImportedRoute& route);

/// The waypoints in the mission frame: height above the ellipsoid from each waypoint's datum
/// (amsl: H + N; home: home AMSL + N(home) + h; terrain: reference + terrain layer + h), then
/// GeoFrame::to_ned. Throws InputError naming the waypoint's item for a missing geoid or home, or
/// a terrain-relative waypoint off the terrain layer.
std::vector<Vec3> route_ned(const ImportedRoute& route, const RouteDatum& datum);

/// Parses a QGroundControl .plan text. Mission items MAV_CMD_NAV_WAYPOINT (16), NAV_TAKEOFF (22,
/// when it has a position) and NAV_LAND (21) become waypoints, in frames GLOBAL (0, 5: AMSL),
/// GLOBAL_RELATIVE_ALT (3, 6: over plannedHomePosition, AMSL) or GLOBAL_TERRAIN_ALT (10, 11).
/// Throws FileError naming
/// `display_name`, the line for invalid JSON and the key (e.g. "mission.items[2].params[4]") for
/// a missing key, wrong type, wrong fileType, a ComplexItem, another frame (naming the item), a
/// coordinate out of range or fewer than two waypoints.
ImportedRoute parse_qgc_plan(const std::string& text, const std::string& display_name);

/// Parses a `QGC WPL 110` text (line 1 the header, line 2 item 0 = home, tab or space
/// separated; home's altitude is AMSL when its frame is 0 or 5). Same items and frames as
/// parse_qgc_plan. Throws FileError naming `display_name`
/// and the line for a wrong header, a wrong field count, a field that is not a number, another
/// frame or a coordinate out of range, or fewer than two waypoints.
ImportedRoute parse_qgc_wpl(const std::string& text, const std::string& display_name);

/// Parses GeoJSON holding a LineString: a bare geometry, a Feature, or a FeatureCollection whose
/// feature with properties.kind "route" (as to_geojson writes) or else whose only LineString is
/// used. Positions are [lon, lat, alt], alt above the ellipsoid (RFC 7946). Throws FileError naming
/// `display_name` and the key for invalid JSON (with the line), no or several candidate
/// LineStrings, a position without altitude, a non-number or out-of-range coordinate, or fewer than
/// two positions.
ImportedRoute parse_geojson_route(const std::string& text, const std::string& display_name);

/// Reads a route file, choosing the parser by content: a JSON object with "fileType" is a .plan,
/// another JSON value GeoJSON, a first line starting "QGC WPL" the text format. Throws FileError
/// naming the file when it cannot be read or is none of these, and as the parsers.
ImportedRoute read_route(const std::filesystem::path& file);

/// A mission trajectory of source "waypoints" through route_ned(route, datum), flown with
/// `options`. Throws InputError as route_ned, and naming the trajectory and the waypoint when
/// trajectory_from_waypoints refuses the route (coinciding points, a reversal, a leg too short
/// for its arcs).
NamedTrajectory route_to_trajectory(const ImportedRoute& route, const RouteDatum& datum,
                                    const std::string& name, const WaypointOptions& options);

}  // namespace riskplan::exchange
