// KML 2.2 export for viewing a trajectory in common GIS tools (Google Earth, QGIS): the track,
// the waypoints, no-fly and corridor polygons, with typed attributes (Schema / SchemaData).

#include <sstream>

#include "exchange_support.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace {

// KML's altitudeMode absolute is above mean sea level: the ellipsoidal height minus N.
std::string coordinates(const GeoPoint& p, const Geoid& geoid) {
  return format_exact(p.lon_deg) + "," + format_exact(p.lat_deg) + "," +
         format_exact(geoid.amsl_m(p.lat_deg, p.lon_deg, p.alt_m));
}

struct Field {
  const char* name;
  const char* type;  // KML SimpleField types: string, int, double
};

constexpr Field kTrackFields[] = {{"mission", "string"},
                                  {"duration_s", "double"},
                                  {"tolerance_m", "double"},
                                  {"max_deviation_m", "double"},
                                  {"method", "string"},
                                  {"fatalities_per_mission", "double"},
                                  {"fatalities_per_flight_hour", "double"}};
constexpr Field kWaypointFields[] = {{"index", "int"},
                                     {"time_s", "double"},
                                     {"altitude_m", "double"},
                                     {"alt_ellipsoid_m", "double"},
                                     {"airspeed_mps", "double"},
                                     {"primitive", "int"},
                                     {"primitive_end", "int"},
                                     {"method", "string"},
                                     {"fatalities_per_mission", "double"},
                                     {"fatalities_per_flight_hour", "double"}};
constexpr Field kCorridorFields[] = {
    {"primitive", "int"}, {"level", "int"}, {"fatalities_per_density_area", "double"}};
constexpr Field kNoFlyFields[] = {{"index", "int"}};

template <std::size_t N>
void schema(std::ostringstream& out, const char* id, const Field (&fields)[N]) {
  out << "    <Schema name=\"" << id << "\" id=\"" << id << "\">\n";
  for (const Field& f : fields)
    out << "      <SimpleField type=\"" << f.type << "\" name=\"" << f.name << "\"/>\n";
  out << "    </Schema>\n";
}

using Values = std::vector<std::pair<std::string, std::string>>;

void schema_data(std::ostringstream& out, const char* id, const Values& values) {
  out << "      <ExtendedData><SchemaData schemaUrl=\"#" << id << "\">\n";
  for (const auto& [name, value] : values)
    out << "        <SimpleData name=\"" << name << "\">" << escape_markup(value)
        << "</SimpleData>\n";
  out << "      </SchemaData></ExtendedData>\n";
}

void point_placemark(std::ostringstream& out, const TrackExport& t, const RoutePoint& p,
                     std::size_t i) {
  out << "    <Placemark>\n      <name>WP " << i
      << "</name>\n      <styleUrl>#waypoint</styleUrl>\n";
  Values v{{"index", std::to_string(i)},
           {"time_s", format_exact(p.time_s)},
           {"altitude_m", format_exact(p.altitude_m)},
           {"alt_ellipsoid_m", format_exact(p.position.alt_m)},
           {"airspeed_mps", format_exact(p.airspeed_mps)},
           {"primitive", std::to_string(p.primitive)},
           {"primitive_end", p.primitive_end ? "1" : "0"}};
  if (t.risk && i > 0) {
    const PrimitiveRisk& r = t.risk->primitives[p.primitive];
    v.emplace_back("method", t.risk->method);
    v.emplace_back("fatalities_per_mission", format_exact(r.fatalities_per_mission));
    v.emplace_back("fatalities_per_flight_hour", format_exact(r.fatalities_per_flight_hour));
  }
  schema_data(out, "waypoint", v);
  out << "      <Point><altitudeMode>absolute</altitudeMode><coordinates>"
      << coordinates(p.position, *t.geoid) << "</coordinates></Point>\n    </Placemark>\n";
}

// A polygon on the ground (clampToGround: the terrain of the viewer, not a height we know).
void polygon_placemark(std::ostringstream& out, const std::string& name, const char* style,
                       const std::vector<Vec2>& ring, const GeoFrame& frame, const char* id,
                       const Values& values) {
  out << "    <Placemark>\n      <name>" << escape_markup(name) << "</name>\n      <styleUrl>#"
      << style << "</styleUrl>\n";
  schema_data(out, id, values);
  out << "      <Polygon><altitudeMode>clampToGround</altitudeMode><outerBoundaryIs><LinearRing>"
         "<coordinates>";
  for (const GeoPoint& g : detail::exterior_ring(ring, frame))
    out << format_exact(g.lon_deg) << "," << format_exact(g.lat_deg) << " ";
  out << "</coordinates></LinearRing></outerBoundaryIs></Polygon>\n    </Placemark>\n";
}

void area_placemarks(std::ostringstream& out, const TrackExport& t) {
  if (t.no_fly) {
    const auto outlines = no_fly_outlines(*t.no_fly, t.geofence).polygons;
    for (std::size_t i = 0; i < outlines.size(); ++i)
      polygon_placemark(out, "no-fly " + std::to_string(i), "no_fly", outlines[i], t.frame,
                        "no_fly", {{"index", std::to_string(i)}});
  }
  for (const CorridorPiece& piece : t.corridors) {
    polygon_placemark(
        out, "corridor " + std::to_string(piece.primitive), "corridor",
        {piece.polygon.begin(), piece.polygon.end()}, t.frame, "corridor",
        {{"primitive", std::to_string(piece.primitive)},
         {"level", std::to_string(piece.level)},
         {"fatalities_per_density_area", format_exact(piece.fatalities_per_density_area)}});
  }
}

void header(std::ostringstream& out, const TrackExport& track) {
  const std::string title = track.mission_name.empty()
                                ? track.trajectory_name
                                : track.mission_name + ": " + track.trajectory_name;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n  <Document>\n    <name>"
      << escape_markup(title) << "</name>\n"
      << "    <Style id=\"track\"><LineStyle><color>ffb04600</color><width>3</width></LineStyle>"
         "</Style>\n"
      << "    <Style id=\"waypoint\"><IconStyle><scale>0.6</scale></IconStyle></Style>\n"
      << "    <Style id=\"no_fly\"><LineStyle><color>ff0000ff</color></LineStyle><PolyStyle>"
         "<color>400000ff</color></PolyStyle></Style>\n"
      << "    <Style id=\"corridor\"><LineStyle><color>ff00a5ff</color></LineStyle><PolyStyle>"
         "<color>3000a5ff</color></PolyStyle></Style>\n";
  schema(out, "track", kTrackFields);
  schema(out, "waypoint", kWaypointFields);
  schema(out, "corridor", kCorridorFields);
  schema(out, "no_fly", kNoFlyFields);
}

}  // namespace

std::string to_kml(const TrackExport& track) {
  track.validate();
  const Geoid& geoid = detail::require_geoid(track, "KML");
  const ExportRoute route = route_of(track);
  std::ostringstream out;
  header(out, track);
  out << "    <Placemark>\n      <name>" << escape_markup(track.trajectory_name) << "</name>\n";
  Values v{{"mission", track.mission_name},
           {"duration_s", format_exact(track.trajectory.duration_s())},
           {"tolerance_m", format_exact(track.tolerance_m)},
           {"max_deviation_m", format_exact(route.max_deviation_m)}};
  if (track.risk) {
    out << "      <description>" << escape_markup(track.risk->method) << ": "
        << format_exact(track.risk->fatalities_per_flight_hour) << " fatalities per flight hour, "
        << format_exact(track.risk->fatalities_per_mission) << " per mission</description>\n";
    v.emplace_back("method", track.risk->method);
    v.emplace_back("fatalities_per_mission", format_exact(track.risk->fatalities_per_mission));
    v.emplace_back("fatalities_per_flight_hour",
                   format_exact(track.risk->fatalities_per_flight_hour));
  }
  out << "      <styleUrl>#track</styleUrl>\n";
  schema_data(out, "track", v);
  out << "      <LineString>\n        <altitudeMode>absolute</altitudeMode>\n"
      << "        <coordinates>\n";
  for (const RoutePoint& p : route.points)
    out << "          " << coordinates(p.position, geoid) << "\n";
  out << "        </coordinates>\n      </LineString>\n    </Placemark>\n";
  for (std::size_t i = 0; i < route.points.size(); ++i)
    point_placemark(out, track, route.points[i], i);
  area_placemarks(out, track);
  out << "  </Document>\n</kml>\n";
  return out.str();
}

}  // namespace riskplan::exchange
