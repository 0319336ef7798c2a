// KML 2.2 export for viewing a trajectory in common GIS tools (Google Earth, QGIS).

#include <sstream>

#include "exchange_support.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace {

std::string escape_xml(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string coordinates(const GeoPoint& p) {
  return format_exact(p.lon_deg) + "," + format_exact(p.lat_deg) + "," + format_exact(p.alt_m);
}

void data(std::ostringstream& out, const std::string& name, const std::string& value) {
  out << "      <Data name=\"" << name << "\"><value>" << escape_xml(value) << "</value></Data>\n";
}

void point_placemark(std::ostringstream& out, const TrackExport& t, const RoutePoint& p,
                     std::size_t i) {
  out << "    <Placemark>\n      <name>WP " << i
      << "</name>\n      <styleUrl>#waypoint</styleUrl>\n"
      << "      <ExtendedData>\n";
  data(out, "time_s", format_exact(p.time_s));
  data(out, "altitude_m", format_exact(p.altitude_m));
  data(out, "airspeed_mps", format_exact(p.airspeed_mps));
  if (t.risk && i > 0) {
    const PrimitiveRisk& r = t.risk->primitives[p.primitive];
    data(out, "primitive", std::to_string(p.primitive));
    data(out, "method", t.risk->method);
    data(out, "fatalities_per_mission", format_exact(r.fatalities_per_mission));
    data(out, "fatalities_per_flight_hour", format_exact(r.fatalities_per_flight_hour));
  }
  out << "      </ExtendedData>\n      <Point><altitudeMode>absolute</altitudeMode><coordinates>"
      << coordinates(p.position) << "</coordinates></Point>\n    </Placemark>\n";
}

}  // namespace

std::string to_kml(const TrackExport& track) {
  track.validate();
  std::ostringstream out;
  const std::string title = track.mission_name.empty()
                                ? track.trajectory_name
                                : track.mission_name + ": " + track.trajectory_name;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n  <Document>\n    <name>"
      << escape_xml(title) << "</name>\n"
      << "    <Style id=\"track\"><LineStyle><color>ffb04600</color><width>3</width></LineStyle>"
         "</Style>\n"
      << "    <Style id=\"waypoint\"><IconStyle><scale>0.6</scale></IconStyle></Style>\n"
      << "    <Placemark>\n      <name>" << escape_xml(track.trajectory_name) << "</name>\n";
  if (track.risk) {
    out << "      <description>" << escape_xml(track.risk->method) << ": "
        << format_exact(track.risk->fatalities_per_flight_hour) << " fatalities per flight hour, "
        << format_exact(track.risk->fatalities_per_mission) << " per mission</description>\n";
  }
  out << "      <styleUrl>#track</styleUrl>\n      <LineString>\n"
      << "        <altitudeMode>absolute</altitudeMode>\n        <coordinates>\n";
  for (const State& s : track_samples(track))
    out << "          " << coordinates(track.frame.to_geo(s.position_ned_m)) << "\n";
  out << "        </coordinates>\n      </LineString>\n    </Placemark>\n";
  const auto points = route_points(track);
  for (std::size_t i = 0; i < points.size(); ++i)
    point_placemark(out, track, points[i], i);
  out << "  </Document>\n</kml>\n";
  return out.str();
}

}  // namespace riskplan::exchange
