// QGroundControl .plan files (JSON; https://docs.qgroundcontrol.com "Plan File Format"): the
// mission items shared with the text format, the writer and the reader.

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "exchange_support.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan::exchange {
namespace detail {

GeoPoint qgc_home(const TrackExport& track) {
  GeoPoint home = track.frame.to_geo(track.trajectory.start().position_ned_m);
  home.alt_m = track.frame.reference().alt_m;
  return home;
}

namespace {

QgcItem position_item(int command, const RoutePoint& p, double home_alt_m, double hold_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {command,
          kFrameRelative,
          {hold_s, 0.0, 0.0, nan, p.position.lat_deg, p.position.lon_deg,
           p.position.alt_m - home_alt_m}};
}

QgcItem speed_item(double airspeed_mps) {
  return {kCmdChangeSpeed, kFrameMission, {0.0, airspeed_mps, -1.0, 0.0, 0.0, 0.0, 0.0}};
}

}  // namespace

std::vector<QgcItem> qgc_items(const TrackExport& track, const QgcOptions& options) {
  options.validate();
  const auto points = route_points(track);
  const double home_alt = qgc_home(track).alt_m;
  const auto& prims = track.trajectory.primitives();
  std::vector<QgcItem> items{
      position_item(options.takeoff ? kCmdTakeoff : kCmdWaypoint, points[0], home_alt, 0.0)};
  for (std::size_t k = 0; k < prims.size(); ++k) {
    const double v = prims[k].airspeed_mps;
    if (v > 0.0 && (k == 0 || v != prims[k - 1].airspeed_mps))
      items.push_back(speed_item(v));
    // A hover primitive holds at its point for its duration (param 1 of NAV_WAYPOINT).
    const double hold = v > 0.0 ? 0.0 : prims[k].duration_s;
    items.push_back(position_item(kCmdWaypoint, points[k + 1], home_alt, hold));
  }
  return items;
}

}  // namespace detail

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
  if (item.frame == detail::kFrameRelative) {
    out["AMSLAltAboveTerrain"] = nullptr;
    out["Altitude"] = item.params[6];
    out["AltitudeMode"] = 1;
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

void import_plan_item(ImportedRoute& route, const json& item, double home_alt,
                      const std::string& where) {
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
  detail::import_item(route, command, frame, values, home_alt, where);
}

}  // namespace

std::string to_qgc_plan(const TrackExport& track, const QgcOptions& options) {
  track.validate();
  json items = json::array();
  const auto list = detail::qgc_items(track, options);
  for (std::size_t i = 0; i < list.size(); ++i)
    items.push_back(plan_item(list[i], i + 1));
  const GeoPoint home = detail::qgc_home(track);
  const double cruise = track.cruise_speed_mps > 0.0
                            ? track.cruise_speed_mps
                            : track.trajectory.primitives().front().airspeed_mps;
  json mission = {{"cruiseSpeed", cruise},
                  {"firmwareType", options.firmware_type},
                  {"globalPlanAltitudeMode", 1},
                  {"hoverSpeed", cruise},
                  {"items", items},
                  {"plannedHomePosition", json::array({home.lat_deg, home.lon_deg, home.alt_m})},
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
  const double home_alt = number(home[2], top + "mission.plannedHomePosition[2]");
  const json& items = member(mission, "items", top + "mission");
  if (!items.is_array())
    fail(top + "mission.items", "must be a list");
  ImportedRoute route;
  for (std::size_t i = 0; i < items.size(); ++i)
    import_plan_item(route, items[i], home_alt, top + "mission.items[" + std::to_string(i) + "]");
  if (!route.airspeed_mps && mission.contains("cruiseSpeed") &&
      mission["cruiseSpeed"].is_number() && mission["cruiseSpeed"].get<double>() > 0.0)
    route.airspeed_mps = mission["cruiseSpeed"].get<double>();
  detail::require_route(route, display_name);
  return route;
}

}  // namespace riskplan::exchange
