// QGroundControl .plan files (JSON; https://docs.qgroundcontrol.com "Plan File Format"): the
// mission items shared with the text format, the writer and the reader.

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "exchange_support.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan::exchange {
namespace detail {

const Geoid& require_geoid(const TrackExport& track, const std::string& format) {
  if (!track.geoid) {
    throw InputError("export of '" + track.trajectory_name + "' as " + format +
                     ": heights above mean sea level need the EGM96 geoid (" + kDefaultGeoidFile +
                     ", Debian package proj-data)");
  }
  return *track.geoid;
}

namespace {

// The altitude of a waypoint in the chosen frame [m].
double item_altitude(const TrackExport& t, const RoutePoint& p, AltitudeFrame frame,
                     double home_ellipsoidal_m) {
  switch (frame) {
    case AltitudeFrame::relative:
      return p.position.alt_m - home_ellipsoidal_m;
    case AltitudeFrame::amsl:
      return t.geoid->amsl_m(p.position.lat_deg, p.position.lon_deg, p.position.alt_m);
    case AltitudeFrame::terrain:
      return p.altitude_m - terrain_at(t, t.frame.to_ned(p.position).head<2>());
  }
  return p.position.alt_m - home_ellipsoidal_m;
}

QgcItem position_item(int command, int frame, const RoutePoint& p, double altitude_m,
                      double hold_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
      command, frame, {hold_s, 0.0, 0.0, nan, p.position.lat_deg, p.position.lon_deg, altitude_m}};
}

QgcItem speed_item(double airspeed_mps) {
  return {kCmdChangeSpeed, kFrameMission, {0.0, airspeed_mps, -1.0, 0.0, 0.0, 0.0, 0.0}};
}

}  // namespace

std::vector<QgcItem> qgc_items(const TrackExport& track, const QgcOptions& options) {
  options.validate();
  require_geoid(track, "a QGroundControl mission");
  const auto points = route_points(track);
  const double home_alt = home_position(track).alt_m;
  const int frame = mav_frame(options.altitude_frame);
  auto item = [&](int command, const RoutePoint& p, double hold_s) {
    return position_item(command, frame, p,
                         item_altitude(track, p, options.altitude_frame, home_alt), hold_s);
  };
  const auto& prims = track.trajectory.primitives();
  // A route that continues a flight starts in the air: no takeoff there.
  const bool takeoff = options.takeoff && !track.take_off_ned_m;
  std::vector<QgcItem> items{item(takeoff ? kCmdTakeoff : kCmdWaypoint, points[0], 0.0)};
  for (std::size_t i = 1; i < points.size(); ++i) {
    const std::size_t k = points[i].primitive;
    const double v = prims[k].airspeed_mps;
    const bool first_of_primitive = points[i - 1].primitive_end;
    if (first_of_primitive && v > 0.0 && (k == 0 || v != prims[k - 1].airspeed_mps))
      items.push_back(speed_item(v));
    // A hover primitive holds at its point for its duration (param 1 of NAV_WAYPOINT).
    const double hold = v > 0.0 || !points[i].primitive_end ? 0.0 : prims[k].duration_s;
    items.push_back(item(kCmdWaypoint, points[i], hold));
  }
  return items;
}

}  // namespace detail

GeoPoint home_position(const TrackExport& track) {
  const Vec3 start = track.take_off_ned_m.value_or(track.trajectory.start().position_ned_m);
  GeoPoint home = track.frame.to_geo(start);
  home.alt_m = track.frame.reference().alt_m + terrain_at(track, start.head<2>());
  return home;
}

double home_amsl_m(const TrackExport& track) {
  const GeoPoint home = home_position(track);
  return detail::require_geoid(track, "a QGroundControl mission")
      .amsl_m(home.lat_deg, home.lon_deg, home.alt_m);
}

void QgcOptions::validate() const {
  if (firmware_type < 0)
    throw InputError("QGroundControl export: firmware_type must be >= 0, got " +
                     std::to_string(firmware_type));
}

namespace {

using nlohmann::json;

json param_value(double v) {
  return std::isnan(v) ? json(nullptr) : json(v);
}

json plan_item(const detail::QgcItem& item, std::size_t jump_id) {
  json params = json::array();
  for (double p : item.params)
    params.push_back(param_value(p));
  json out = {{"autoContinue", true}, {"command", item.command}, {"doJumpId", jump_id},
              {"frame", item.frame},  {"params", params},        {"type", "SimpleItem"}};
  // QGroundControl's own altitude mode beside the MAVLink frame: 1 relative, 2 AMSL, 4 terrain
  // frame (QGroundControlQmlGlobal::AltMode).
  const int mode = item.frame == detail::kFrameRelative  ? 1
                   : item.frame == detail::kFrameGlobal  ? 2
                   : item.frame == detail::kFrameTerrain ? 4
                                                         : 0;
  if (mode != 0) {
    out["AMSLAltAboveTerrain"] = nullptr;
    out["Altitude"] = item.params[6];
    out["AltitudeMode"] = mode;
  }
  return out;
}

json geofence(const TrackExport& t) {
  json polygons = json::array();
  if (t.no_fly) {
    for (const auto& ring : no_fly_outlines(*t.no_fly, t.geofence).polygons) {
      json polygon = json::array();
      for (const Vec2& p : ring) {
        const GeoPoint g = t.frame.to_geo(Vec3(p.x(), p.y(), 0.0));
        polygon.push_back(json::array({g.lat_deg, g.lon_deg}));
      }
      polygons.push_back({{"inclusion", false}, {"polygon", polygon}, {"version", 1}});
    }
  }
  return {{"circles", json::array()}, {"polygons", polygons}, {"version", 2}};
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw FileError(where + ": " + what);
}

const json& member(const json& object, const std::string& key, const std::string& where) {
  if (!object.is_object() || !object.contains(key))
    fail(where, "missing key '" + key + "'");
  return object[key];
}

int integer(const json& v, const std::string& where) {
  if (!v.is_number_integer())
    fail(where, "must be an integer, got " + v.dump());
  return v.get<int>();
}

double number(const json& v, const std::string& where) {
  if (!v.is_number())
    fail(where, "must be a number, got " + v.dump());
  return v.get<double>();
}

void import_plan_item(ImportedRoute& route, const json& item, const std::string& where) {
  const json& type = member(item, "type", where);
  if (type != "SimpleItem") {
    fail(where + ".type", "only SimpleItem is supported, got " + type.dump() +
                              " (convert surveys and corridor scans to waypoints in "
                              "QGroundControl first)");
  }
  const int command = integer(member(item, "command", where), where + ".command");
  const int frame = integer(member(item, "frame", where), where + ".frame");
  const json& params = member(item, "params", where);
  if (!params.is_array() || params.size() != 7)
    fail(where + ".params", "must be a list of 7 values");
  std::array<double, 7> values{};
  for (std::size_t i = 0; i < 7; ++i) {
    values[i] = params[i].is_null()
                    ? std::numeric_limits<double>::quiet_NaN()
                    : number(params[i], where + ".params[" + std::to_string(i) + "]");
  }
  detail::import_item(route, command, frame, values, where);
}

}  // namespace

std::string to_qgc_plan(const TrackExport& track, const QgcOptions& options) {
  track.validate();
  json items = json::array();
  const auto list = detail::qgc_items(track, options);
  for (std::size_t i = 0; i < list.size(); ++i)
    items.push_back(plan_item(list[i], i + 1));
  const GeoPoint home = home_position(track);
  const double home_amsl = home_amsl_m(track);
  const double cruise = track.cruise_speed_mps > 0.0
                            ? track.cruise_speed_mps
                            : track.trajectory.primitives().front().airspeed_mps;
  json mission = {{"cruiseSpeed", cruise},
                  {"firmwareType", options.firmware_type},
                  {"globalPlanAltitudeMode", options.altitude_frame == AltitudeFrame::relative ? 1
                                             : options.altitude_frame == AltitudeFrame::amsl   ? 2
                                                                                               : 4},
                  {"hoverSpeed", cruise},
                  {"items", items},
                  {"plannedHomePosition", json::array({home.lat_deg, home.lon_deg, home_amsl})},
                  {"vehicleType", track.vehicle_type == VehicleType::fixed_wing ? 1 : 2},
                  {"version", 2}};
  json doc = {{"fileType", "Plan"},
              {"geoFence", geofence(track)},
              {"groundStation", "riskplan"},
              {"mission", mission},
              {"rallyPoints", {{"points", json::array()}, {"version", 2}}},
              {"version", 1}};
  return doc.dump(4) + "\n";
}

ImportedRoute parse_qgc_plan(const std::string& text, const std::string& display_name) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    fail(display_name + ":" + std::to_string(detail::line_of_offset(text, e.byte)),
         std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {  // e.g. out_of_range: a number such as 1e999
    fail(display_name, std::string("not valid JSON: ") + e.what());
  }
  const std::string top = display_name + ": ";
  if (!doc.is_object())
    fail(display_name, "a .plan file must hold a JSON object");
  const json& type = member(doc, "fileType", display_name);
  if (type != "Plan")
    fail(top + "fileType", "expected \"Plan\", got " + type.dump());
  number(member(doc, "version", display_name), top + "version");
  const json& mission = member(doc, "mission", display_name);
  const json& home = member(mission, "plannedHomePosition", top + "mission");
  if (!home.is_array() || home.size() != 3)
    fail(top + "mission.plannedHomePosition", "must be [lat, lon, alt]");
  ImportedRoute route;
  route.home_amsl = GeoPoint{number(home[0], top + "mission.plannedHomePosition[0]"),
                             number(home[1], top + "mission.plannedHomePosition[1]"),
                             number(home[2], top + "mission.plannedHomePosition[2]")};
  const json& items = member(mission, "items", top + "mission");
  if (!items.is_array())
    fail(top + "mission.items", "must be a list");
  for (std::size_t i = 0; i < items.size(); ++i)
    import_plan_item(route, items[i], top + "mission.items[" + std::to_string(i) + "]");
  if (!route.airspeed_mps && mission.contains("cruiseSpeed") &&
      mission["cruiseSpeed"].is_number() && mission["cruiseSpeed"].get<double>() > 0.0)
    route.airspeed_mps = mission["cruiseSpeed"].get<double>();
  detail::require_route(route, display_name);
  return route;
}

}  // namespace riskplan::exchange
