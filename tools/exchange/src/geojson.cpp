// GeoJSON (RFC 7946) export of a trajectory, and the LineString route reader.

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "exchange_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/exchange/geofence.hpp"

namespace riskplan::exchange {
namespace {

using nlohmann::json;

// RFC 7946 section 11.2: 7 decimals of a degree are about 1 cm; heights keep millimetres.
double rounded(double v, double scale) {
  return std::round(v * scale) / scale;
}

json position(const GeoPoint& p) {
  return json::array({rounded(p.lon_deg, 1e7), rounded(p.lat_deg, 1e7), rounded(p.alt_m, 1e3)});
}

json line_string(const std::vector<GeoPoint>& points) {
  json coords = json::array();
  for (const GeoPoint& p : points)
    coords.push_back(position(p));
  return {{"type", "LineString"}, {"coordinates", coords}};
}

// A closed counter-clockwise exterior ring (RFC 7946 section 3.1.6) from local points.
json polygon(const std::vector<Vec2>& ring, const GeoFrame& frame) {
  json coords = json::array();
  for (const GeoPoint& g : detail::exterior_ring(ring, frame))
    coords.push_back(json::array({rounded(g.lon_deg, 1e7), rounded(g.lat_deg, 1e7)}));
  return {{"type", "Polygon"}, {"coordinates", json::array({coords})}};
}

// The bounding box of every position in a geometry (RFC 7946 section 5): [west, south, east,
// north], with the heights' range as well when every position has a height.
struct Bounds {
  double west = 1e300, south = 1e300, low = 1e300, east = -1e300, north = -1e300, high = -1e300;
  bool all_3d = true;
  void add(const json& coordinates) {
    if (coordinates.is_array() && !coordinates.empty() && coordinates[0].is_number()) {
      west = std::min(west, coordinates[0].get<double>());
      east = std::max(east, coordinates[0].get<double>());
      south = std::min(south, coordinates[1].get<double>());
      north = std::max(north, coordinates[1].get<double>());
      if (coordinates.size() > 2) {
        low = std::min(low, coordinates[2].get<double>());
        high = std::max(high, coordinates[2].get<double>());
      } else {
        all_3d = false;
      }
      return;
    }
    for (const json& c : coordinates)
      add(c);
  }
  json box() const {
    return all_3d ? json::array({west, south, low, east, north, high})
                  : json::array({west, south, east, north});
  }
};

json feature(json geometry, json properties) {
  Bounds b;
  b.add(geometry["coordinates"]);
  return {{"type", "Feature"},
          {"bbox", b.box()},
          {"geometry", std::move(geometry)},
          {"properties", properties}};
}

json primitive_properties(const TrackExport& t, std::size_t k) {
  const Primitive& p = t.trajectory.primitives()[k];
  json props = {{"kind", "primitive"},
                {"index", k},
                {"start_time_s", t.trajectory.primitive_start_time_s(k)},
                {"duration_s", p.duration_s},
                {"airspeed_mps", p.airspeed_mps},
                {"climb_rate_mps", p.climb_rate_mps},
                {"turn_rate_deg_s", detail::degrees(p.turn_rate_radps)}};
  if (t.risk) {
    const PrimitiveRisk& r = t.risk->primitives[k];
    props["method"] = t.risk->method;
    props["fatalities_per_mission"] = r.fatalities_per_mission;
    props["fatalities_per_flight_hour"] = r.fatalities_per_flight_hour;
  }
  return props;
}

void add_track_features(const TrackExport& t, json& features) {
  std::vector<GeoPoint> route;
  const ExportRoute exported = route_of(t);
  for (const RoutePoint& p : exported.points)
    route.push_back(p.position);
  json route_props = {{"kind", "route"},
                      {"mission", t.mission_name},
                      {"name", t.trajectory_name},
                      {"duration_s", t.trajectory.duration_s()},
                      {"altitude_datum", "WGS84 ellipsoid"},
                      {"tolerance_m", t.tolerance_m},
                      {"max_deviation_m", exported.max_deviation_m}};
  if (t.risk) {
    route_props["method"] = t.risk->method;
    route_props["fatalities_per_mission"] = t.risk->fatalities_per_mission;
    route_props["fatalities_per_flight_hour"] = t.risk->fatalities_per_flight_hour;
  }
  features.push_back(feature(line_string(route), route_props));
  std::vector<std::vector<GeoPoint>> per_primitive(t.trajectory.size());
  std::vector<GeoPoint> track;
  const std::vector<State> samples = track_samples(t);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const GeoPoint g = t.frame.to_geo(samples[i].position_ned_m);
    track.push_back(g);
    if (i + 1 < samples.size())  // the last is the end, appended to its primitive below
      per_primitive[samples[i].primitive_index].push_back(g);
  }
  features.push_back(feature(line_string(track), {{"kind", "track"}, {"name", t.trajectory_name}}));
  for (std::size_t k = 0; k < t.trajectory.size(); ++k) {
    std::vector<GeoPoint>& pts = per_primitive[k];
    pts.push_back(t.frame.to_geo(t.trajectory.primitive_start(k + 1).position_ned_m));
    features.push_back(feature(line_string(pts), primitive_properties(t, k)));
  }
}

void add_area_features(const TrackExport& t, json& features) {
  for (const CorridorPiece& piece : t.corridors) {
    features.push_back(
        feature(polygon({piece.polygon.begin(), piece.polygon.end()}, t.frame),
                {{"kind", "corridor"},
                 {"primitive", piece.primitive},
                 {"level", piece.level},
                 {"fatalities_per_density_area", piece.fatalities_per_density_area}}));
  }
  if (t.risk_map_per_h) {
    const GridGeometry& g = t.risk_map_per_h->geometry();
    for (std::size_t r = 0; r < g.rows; ++r) {
      for (std::size_t c = 0; c < g.cols; ++c) {
        const double n = g.north_m - g.cell_m * static_cast<double>(r);
        const double w = g.west_m + g.cell_m * static_cast<double>(c);
        const std::vector<Vec2> ring{
            {n - g.cell_m, w}, {n - g.cell_m, w + g.cell_m}, {n, w + g.cell_m}, {n, w}};
        features.push_back(feature(polygon(ring, t.frame),
                                   {{"kind", "risk_map_cell"},
                                    {"row", r},
                                    {"col", c},
                                    {"fatalities_per_flight_hour", (*t.risk_map_per_h)(r, c)}}));
      }
    }
  }
  if (t.no_fly) {
    for (const auto& ring : no_fly_outlines(*t.no_fly, t.geofence).polygons)
      features.push_back(feature(polygon(ring, t.frame), {{"kind", "no_fly"}}));
  }
}

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw FileError(name + ": " + what);
}

// The LineString geometry to import, and the key path naming it.
std::pair<const json*, std::string> find_line(const json& doc, const std::string& name) {
  if (!doc.is_object() || !doc.contains("type") || !doc["type"].is_string())
    fail(name, "not a GeoJSON object (no \"type\")");
  const std::string type = doc["type"];
  if (type == "LineString")
    return {&doc, ""};
  if (type == "Feature") {
    if (!doc.contains("geometry") || !doc["geometry"].is_object())
      fail(name, "geometry: missing");
    return {&doc["geometry"], "geometry."};
  }
  if (type != "FeatureCollection")
    fail(name, "type: expected LineString, Feature or FeatureCollection, got " + type);
  if (!doc.contains("features") || !doc["features"].is_array())
    fail(name, "features: missing or not a list");
  std::vector<std::size_t> routes, lines;
  const json& features = doc["features"];
  for (std::size_t i = 0; i < features.size(); ++i) {
    const json& f = features[i];
    if (!f.is_object() || !f.contains("geometry") || !f["geometry"].is_object())
      continue;
    if (f["geometry"].value("type", "") != "LineString")
      continue;
    lines.push_back(i);
    if (f.contains("properties") && f["properties"].is_object() &&
        f["properties"].value("kind", "") == "route")
      routes.push_back(i);
  }
  const std::vector<std::size_t>& pick = routes.empty() ? lines : routes;
  if (pick.size() != 1) {
    fail(name, "features: expected one LineString (or one with properties.kind \"route\"), found " +
                   std::to_string(pick.size()));
  }
  return {&features[pick[0]]["geometry"], "features[" + std::to_string(pick[0]) + "].geometry."};
}

double coordinate(const json& pos, std::size_t i, double limit, const std::string& where) {
  if (!pos[i].is_number())
    fail(where, "must be a number");
  const double v = pos[i].get<double>();
  if (!std::isfinite(v) || std::abs(v) > limit)
    fail(where, "out of range: " + pos[i].dump());
  return v;
}

}  // namespace

std::string to_geojson(const TrackExport& track) {
  track.validate();
  json features = json::array();
  add_track_features(track, features);
  add_area_features(track, features);
  Bounds all;
  for (const json& f : features)
    all.add(f["geometry"]["coordinates"]);
  json doc = {{"type", "FeatureCollection"},
              {"name", track.trajectory_name},
              {"bbox", all.box()},
              {"features", features}};
  return doc.dump(1) + "\n";
}

ImportedRoute parse_geojson_route(const std::string& text, const std::string& display_name) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    fail(display_name + ":" + std::to_string(detail::line_of_offset(text, e.byte)),
         std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {  // e.g. out_of_range: a number such as 1e999
    fail(display_name, std::string("not valid JSON: ") + e.what());
  }
  const auto [line, path] = find_line(doc, display_name);
  const std::string key = display_name + ": " + path + "coordinates";
  if (!line->contains("coordinates") || !(*line)["coordinates"].is_array())
    fail(key, "missing or not a list");
  ImportedRoute route;
  const json& coords = (*line)["coordinates"];
  for (std::size_t i = 0; i < coords.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    const json& pos = coords[i];
    if (!pos.is_array() || pos.size() < 2)
      fail(where, "expected [lon, lat, alt]");
    if (pos.size() < 3)
      fail(where, "has no altitude (expected [lon, lat, alt]; the route needs heights)");
    const double lon = coordinate(pos, 0, 360.0, where + "[0]");
    const double lat = coordinate(pos, 1, 90.0, where + "[1]");
    const double alt = coordinate(pos, 2, 1e5, where + "[2]");
    route.waypoints.push_back({lat, lon, alt, AltitudeDatum::ellipsoid, where});
  }
  detail::require_route(route, display_name);
  return route;
}

}  // namespace riskplan::exchange
