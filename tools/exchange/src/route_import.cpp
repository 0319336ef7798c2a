// Choosing a route reader by content, the item rules shared by the QGroundControl readers, and
// the conversion of a route into a mission trajectory.

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "exchange_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace detail {

namespace {

GeoPoint item_position(int frame, const std::array<double, 7>& p, double home_alt_m,
                       const std::string& where) {
  double alt = p[6];
  if (frame == kFrameRelative || frame == kFrameRelativeInt) {
    alt += home_alt_m;
  } else if (frame != kFrameGlobal && frame != kFrameGlobalInt) {
    throw FileError(where + ": frame " + std::to_string(frame) +
                    " is not supported (expected 0 or 5: global, 3 or 6: relative to home)");
  }
  if (!std::isfinite(p[4]) || std::abs(p[4]) > 90.0)
    throw FileError(where + ": latitude (param 5) must be in [-90, 90], got " + format_exact(p[4]));
  if (!std::isfinite(p[5]) || p[5] < -180.0 || p[5] >= 360.0)
    throw FileError(where + ": longitude (param 6) must be in [-180, 360), got " +
                    format_exact(p[5]));
  if (!std::isfinite(alt))
    throw FileError(where + ": altitude (param 7) must be finite, got " + format_exact(p[6]));
  return {p[4], p[5], alt};
}

}  // namespace

void import_item(ImportedRoute& route, int command, int frame, const std::array<double, 7>& params,
                 double home_alt_m, const std::string& where) {
  const bool positional = command == kCmdWaypoint || command == kCmdLand || command == kCmdTakeoff;
  // A takeoff without a position (multirotors take off where they stand) adds no waypoint.
  const bool no_position =
      std::isnan(params[4]) || std::isnan(params[5]) || (params[4] == 0.0 && params[5] == 0.0);
  if (positional && !(command == kCmdTakeoff && no_position)) {
    route.waypoints.push_back(item_position(frame, params, home_alt_m, where));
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
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw FileError(file.string() + ": cannot open the route file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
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

NamedTrajectory route_to_trajectory(const ImportedRoute& route, const GeoFrame& frame,
                                    const std::string& name, const WaypointOptions& options) {
  NamedTrajectory out;
  out.name = name;
  out.source = "waypoints";
  out.waypoint_options = options;
  for (const GeoPoint& p : route.waypoints)
    out.waypoints_ned_m.push_back(frame.to_ned(p));
  try {
    out.trajectory = trajectory_from_waypoints(out.waypoints_ned_m, options);
  } catch (const InputError& e) {
    throw InputError("trajectory '" + name + "': " + e.what());
  }
  return out;
}

}  // namespace riskplan::exchange
